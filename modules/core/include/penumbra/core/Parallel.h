#pragma once

#include <algorithm>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace penumbra {

// Number of worker threads to use when the caller does not say: all hardware threads.
inline int defaultThreadCount() {
    return std::max(1u, std::thread::hardware_concurrency());
}

// Runs body(i) for i in [begin, end) on up to `threads` threads, in contiguous chunks so that
// neighbouring indices (traces, rows) stay on one core. Rethrows the first exception.
template <typename Body>
void parallelFor(int64_t begin, int64_t end, Body&& body, int threads = 0) {
    const int64_t count = end - begin;
    if (count <= 0) return;
    int workers = threads > 0 ? threads : defaultThreadCount();
    workers = static_cast<int>(std::min<int64_t>(workers, count));
    if (workers == 1) {
        for (int64_t i = begin; i < end; ++i) body(i);
        return;
    }
    std::exception_ptr failure;
    std::mutex failureMutex;
    std::vector<std::thread> pool;
    pool.reserve(workers);
    for (int w = 0; w < workers; ++w) {
        const int64_t first = begin + count * w / workers;
        const int64_t last = begin + count * (w + 1) / workers;
        pool.emplace_back([&, first, last] {
            try {
                for (int64_t i = first; i < last; ++i) body(i);
            } catch (...) {
                std::lock_guard lock(failureMutex);
                if (!failure) failure = std::current_exception();
            }
        });
    }
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
}

}  // namespace penumbra
