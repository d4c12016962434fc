#pragma once
// A deterministic parallel loop for the core layer, which links no threading library
// (STL only): [0, count) is cut into chunks whose boundaries depend only on `count` and
// `grain`, never on the number of threads, so a loop whose chunks write disjoint results
// gives the same bytes for any thread count. Private to the core target.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace meshcolors::detail {

/// Threads to use for `requested` (0: std::thread::hardware_concurrency(), at least 1).
inline uint32_t thread_count(uint32_t requested) {
    if (requested != 0) return requested;
    return std::max(1u, std::thread::hardware_concurrency());
}

/// Calls body(begin, end) for the chunks [k * grain, min((k+1) * grain, count)), on up to
/// `threads` threads (the calling one included). Chunks are handed out in order from an
/// atomic counter. An exception thrown by a body is rethrown here after every thread
/// stopped (the one of the lowest chunk, so the error is the same for any thread count).
template <typename Body>
void parallel_chunks(uint64_t count, uint64_t grain, uint32_t threads, const Body& body) {
    if (count == 0) return;
    grain = std::max<uint64_t>(grain, 1);
    const uint64_t chunks = (count + grain - 1) / grain;
    const uint32_t workers = uint32_t(std::min<uint64_t>(thread_count(threads), chunks));
    std::atomic<uint64_t> next{0};
    std::mutex error_mutex;
    std::exception_ptr error;
    uint64_t error_chunk = ~uint64_t(0);
    auto work = [&] {
        for (;;) {
            const uint64_t k = next.fetch_add(1, std::memory_order_relaxed);
            if (k >= chunks) return;
            try {
                body(k * grain, std::min(count, (k + 1) * grain));
            } catch (...) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (k < error_chunk) {
                    error_chunk = k;
                    error = std::current_exception();
                }
            }
        }
    };
    std::vector<std::thread> pool;
    pool.reserve(workers - 1);
    for (uint32_t t = 1; t < workers; ++t) pool.emplace_back(work);
    work();
    for (auto& thread : pool) thread.join();
    if (error) std::rethrow_exception(error);
}

}  // namespace meshcolors::detail
