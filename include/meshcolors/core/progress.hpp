#pragma once
/// \file progress.hpp
/// Progress and cancellation of long operations (bake, unbake, Embree renders, the crack
/// test): one callback type for every layer.

#include <cstdint>
#include <functional>

namespace meshcolors {

/// Called now and then with the units of work done so far and the total (done <= total,
/// the same unit in one operation), from one thread at a time (never concurrently; the
/// thread may differ between calls). Returning false asks the operation to stop: it does
/// at its next check and throws Error(ErrorCode::cancelled), leaving no partial result.
/// An empty function reports nothing and never cancels.
using ProgressFunction = std::function<bool(uint64_t done, uint64_t total)>;

}  // namespace meshcolors
