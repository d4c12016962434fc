#pragma once
// A deterministic parallel loop for the core layer on TBB (a private dependency of the
// core target): [0, count) is cut into chunks whose boundaries depend only on `count` and
// `grain`, never on the number of threads, so a loop whose chunks write disjoint results
// gives the same bytes for any thread count. Private to the core target.

#include <algorithm>
#include <cstdint>
#include <exception>
#include <mutex>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

namespace meshcolors::detail {

/// Calls body(begin, end) for the chunks [k * grain, min((k+1) * grain, count)) on TBB's
/// workers: on at most `threads` of them (0: as many as TBB allows, which honours a
/// caller's tbb::global_control). An exception thrown by a body is rethrown here after the
/// loop (the one of the lowest chunk, so the error is the same for any thread count).
template <typename Body>
void parallel_chunks(uint64_t count, uint64_t grain, uint32_t threads, const Body& body) {
    if (count == 0) return;
    grain = std::max<uint64_t>(grain, 1);
    const uint64_t chunks = (count + grain - 1) / grain;
    std::mutex error_mutex;
    std::exception_ptr error;
    uint64_t error_chunk = ~uint64_t(0);
    auto loop = [&] {
        tbb::parallel_for(
            tbb::blocked_range<uint64_t>(0, chunks, 1),
            [&](const tbb::blocked_range<uint64_t>& r) {
                for (uint64_t k = r.begin(); k != r.end(); ++k) {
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
            },
            tbb::simple_partitioner());
    };
    if (threads == 0 || chunks == 1) {
        loop();
    } else {
        tbb::task_arena arena(int(std::min<uint64_t>(threads, chunks)));
        arena.execute(loop);
    }
    if (error) std::rethrow_exception(error);
}

}  // namespace meshcolors::detail
