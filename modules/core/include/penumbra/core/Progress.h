#pragma once

#include <functional>

namespace penumbra {

// Reports progress in [0, 1]. Returning false asks the operation to stop; it then throws
// penumbra::Cancelled after cleaning up anything half-written.
using ProgressCallback = std::function<bool(double fraction)>;

inline bool reportProgress(const ProgressCallback& progress, double fraction) {
    return !progress || progress(fraction);
}

}  // namespace penumbra
