#pragma once
/// \file memory.hpp
/// "Cannot fit" checks: before a stage allocates its large arrays it estimates their bytes
/// and compares them with what this process may still use, so that a request too large
/// for the machine fails with one clear line instead of being killed by the kernel.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace meshcolors {

/// The memory this process may still allocate: the tightest of the environment variable
/// MESHCOLORS_MEMORY_LIMIT (bytes, or a number with K, M, G or T: powers of 1024; a cap
/// for each stage, e.g. on a machine shared with others), the machine's
/// MemAvailable (/proc/meminfo), the address-space limit (RLIMIT_AS) less the address
/// space already mapped (VmSize), and the cgroup limits of the process's cgroup and each of
/// its parents, less their usage (v2: memory.max and memory.current; v1's memory
/// controller: memory.limit_in_bytes and memory.usage_in_bytes). `source` names the
/// tightest ("MESHCOLORS_MEMORY_LIMIT", "MemAvailable", "RLIMIT_AS", "cgroup memory
/// limit"); bytes is UINT64_MAX and source empty where none can be read (not Linux).
struct MemoryBudget {
    uint64_t bytes = ~uint64_t(0);
    std::string source;
};
MemoryBudget available_memory();

/// "3.21 GB" (powers of 1000, three significant digits), "512 bytes" under 1 kB.
std::string format_bytes(uint64_t bytes);

/// Asks the system to back the whole 2 MB pages within [data, data + bytes) with huge pages
/// (Linux's madvise(MADV_HUGEPAGE); nothing elsewhere, or where the kernel refuses), and
/// drops what those pages held (MADV_DONTNEED): call it on memory whose contents are not
/// needed, before its first write. A page is faulted in once, as a huge page or not, and
/// memory the allocator recycles (a block freed earlier in the process) may already be
/// faulted in as 4 KB pages: dropping them lets the next writes fault in huge ones. Random
/// reads of arrays far beyond the caches (colors of a large cage, its corner tables, an
/// unbake's image) then miss the TLB far less: with 4 KB pages nearly every such read
/// walks the page tables.
void advise_huge_pages(void* data, size_t bytes) noexcept;

/// `v` emptied, with room for n elements asked for in huge pages (advise_huge_pages) before
/// anything is written there: for large arrays read at random (colors, a cage's corner
/// tables) or written once and mostly by page faults (an unbake's image: one fault per
/// 4 KB page otherwise). Fill it with assign, insert or push_back up to n.
template <typename T>
void reserve_in_huge_pages(std::vector<T>& v, size_t n) {
    v.clear();
    v.reserve(n);
    advise_huge_pages(v.data(), n * sizeof(T));
}

/// `v` resized to n copies of `value` (zeros by default) in huge pages
/// (reserve_in_huge_pages).
template <typename T>
void assign_in_huge_pages(std::vector<T>& v, size_t n, const T& value = T(0)) {
    reserve_in_huge_pages(v, n);
    v.assign(n, value);
}

/// Throws Error(unsupported) with one line, "WHAT needs about N GB of memory, but this
/// process may use M GB (SOURCE)", when `needed` bytes exceed available_memory(). The
/// estimate should cover the stage's large arrays (colors, texels, vertices), not every
/// small allocation.
void check_memory(const std::string& what, uint64_t needed);

}  // namespace meshcolors
