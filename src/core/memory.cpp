// What this process may still allocate, the "cannot fit" check, and huge pages (memory.hpp).

#include "meshcolors/core/memory.hpp"

#include <sys/mman.h>
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "meshcolors/core/error.hpp"

namespace meshcolors {
namespace {

constexpr uint64_t kUnlimited = ~uint64_t(0);

/// The value in kB of the line `key` of a /proc file ("MemAvailable:  123 kB"), in bytes.
uint64_t proc_kib(const char* path, const std::string& key) {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        if (line.compare(0, key.size(), key) == 0 && line.size() > key.size() &&
            line[key.size()] == ':') {
            std::istringstream fields(line.substr(key.size() + 1));
            uint64_t kib = 0;
            if (fields >> kib) return kib * 1024;
        }
    }
    return kUnlimited;
}

/// A cgroup file holding one number ("max": unlimited).
uint64_t cgroup_number(const std::string& path) {
    std::ifstream in(path);
    std::string word;
    if (!(in >> word) || word == "max") return kUnlimited;
    try {
        return std::stoull(word);
    } catch (...) {
        return kUnlimited;
    }
}

/// The process's cgroup path in the hierarchy `controller` names in /proc/self/cgroup
/// ("" for cgroup v2's "0::/...", "memory" for v1's "4:memory:/..."); empty when absent.
std::string cgroup_path(const std::string& controller) {
    std::ifstream in("/proc/self/cgroup");
    std::string line;
    while (std::getline(in, line)) {
        const size_t a = line.find(':'), b = a == std::string::npos ? a : line.find(':', a + 1);
        if (b == std::string::npos) continue;
        const std::string names = line.substr(a + 1, b - a - 1);
        if (controller.empty() ? line.compare(0, 3, "0::") == 0 : names == controller)
            return line.substr(b + 1);
    }
    return std::string();
}

void tighten(MemoryBudget& budget, uint64_t bytes, const char* source) {
    if (bytes < budget.bytes) {
        budget.bytes = bytes;
        budget.source = source;
    }
}

/// MESHCOLORS_MEMORY_LIMIT: bytes, or a number with K, M, G or T (powers of 1024); unset,
/// empty or malformed: none.
uint64_t environment_limit() {
    const char* text = std::getenv("MESHCOLORS_MEMORY_LIMIT");
    if (text == nullptr || *text == '\0') return kUnlimited;
    char* end = nullptr;
    const double value = std::strtod(text, &end);
    if (end == text || !(value >= 0.0)) return kUnlimited;
    double scale = 1.0;
    switch (*end) {
        case 'K':
        case 'k':
            scale = 1024.0;
            ++end;
            break;
        case 'M':
        case 'm':
            scale = 1024.0 * 1024.0;
            ++end;
            break;
        case 'G':
        case 'g':
            scale = 1024.0 * 1024.0 * 1024.0;
            ++end;
            break;
        case 'T':
        case 't':
            scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
            ++end;
            break;
        default:
            break;
    }
    if (*end != '\0' || value * scale >= 1.8e19) return kUnlimited;
    return uint64_t(value * scale);
}

}  // namespace

MemoryBudget available_memory() {
    MemoryBudget budget;
    tighten(budget, environment_limit(), "MESHCOLORS_MEMORY_LIMIT");
    tighten(budget, proc_kib("/proc/meminfo", "MemAvailable"), "MemAvailable");
    rlimit limit{};
    if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
        const uint64_t mapped = proc_kib("/proc/self/status", "VmSize");
        const uint64_t cap = uint64_t(limit.rlim_cur);
        tighten(budget, mapped == kUnlimited ? cap : (cap > mapped ? cap - mapped : 0),
                "RLIMIT_AS");
    }
    // The process's own cgroup and every parent: the tightest limit less its usage, in
    // cgroup v2 (mounted at /sys/fs/cgroup, or /sys/fs/cgroup/unified beside v1) and in
    // v1's memory controller (limit_in_bytes, usage_in_bytes).
    struct Hierarchy {
        std::string group, root, max, current;
    };
    const std::string v2 = cgroup_path("");
    const Hierarchy hierarchies[] = {
        {v2, "/sys/fs/cgroup", "/memory.max", "/memory.current"},
        {v2, "/sys/fs/cgroup/unified", "/memory.max", "/memory.current"},
        {cgroup_path("memory"), "/sys/fs/cgroup/memory", "/memory.limit_in_bytes",
         "/memory.usage_in_bytes"},
    };
    for (const Hierarchy& h : hierarchies) {
        std::string group = h.group;
        while (!group.empty()) {
            const std::string dir = h.root + (group == "/" ? std::string() : group);
            const uint64_t max = cgroup_number(dir + h.max);
            // v1 writes "no limit" as a huge page-aligned number.
            if (max != kUnlimited && max < (uint64_t(1) << 62)) {
                const uint64_t current = cgroup_number(dir + h.current);
                const uint64_t used = current == kUnlimited ? 0 : current;
                tighten(budget, max > used ? max - used : 0, "cgroup memory limit");
            }
            if (group == "/") break;
            const size_t slash = group.find_last_of('/');
            group = slash == 0 || slash == std::string::npos ? "/" : group.substr(0, slash);
        }
    }
    return budget;
}

void advise_huge_pages(void* data, size_t bytes) noexcept {
#ifdef MADV_HUGEPAGE
    const uintptr_t huge = uintptr_t(2) << 20;
    const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + huge - 1) & ~(huge - 1);
    const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(huge - 1);
    if (end <= begin) return;
    // Whole pages inside the caller's block only: nothing of the allocator's is dropped.
    if (madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) == 0)
        madvise(reinterpret_cast<void*>(begin), end - begin, MADV_DONTNEED);
#else
    (void)data;
    (void)bytes;
#endif
}

std::string format_bytes(uint64_t bytes) {
    if (bytes < 1000) return std::to_string(bytes) + " bytes";
    const char* units[] = {"kB", "MB", "GB", "TB", "PB", "EB"};
    double value = double(bytes) / 1000.0;
    int unit = 0;
    while (value >= 999.5 && unit < 5) {
        value /= 1000.0;
        ++unit;
    }
    char text[32];
    std::snprintf(text, sizeof text,
                  value < 9.995   ? "%.2f %s"
                  : value < 99.95 ? "%.1f %s"
                                  : "%.0f %s",
                  value, units[unit]);
    return text;
}

void check_memory(const std::string& what, uint64_t needed) {
    const MemoryBudget budget = available_memory();
    if (needed <= budget.bytes) return;
    throw Error(ErrorCode::unsupported, what + " needs about " + format_bytes(needed) +
                                            " of memory, but this process may use " +
                                            format_bytes(budget.bytes) + " (" + budget.source +
                                            ")");
}

}  // namespace meshcolors
