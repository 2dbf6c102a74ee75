#pragma once

// The strip scheduler: DO's intervals over skewed strips of rows on the worker threads, with a
// barrier where a strip waits for the rows its taps read.
#include "frame/FrameRenderer.h"

namespace penumbra::render::cpu {

template <typename Voxel, CpuRenderer::Weights Mode>
void FrameRenderer<Voxel, Mode>::runDirectionalOcclusion() {
    const int w = f_.width, h = f_.height;
    // Padded by 8: vector loads of a row's last pixels may read past the end (never used).
    current_->assign(static_cast<std::size_t>(w) * h + 8, 1.0f);
    next_->assign(static_cast<std::size_t>(w) * h + 8, 1.0f);
    bufferExtents_.assign(2 * static_cast<std::size_t>(h), cpu::PixelRange{});
    std::vector<float>* buffers[2] = {current_, next_};  // B_m is buffers[m % 2]
    scratch_.resize(static_cast<std::size_t>(threads_));
    std::atomic<int> nextRow{0};
    const int intervals = f_.intervals, reach = std::max(1, render::tapReachPixels(f_));
    // Strips of about 4 MiB of ray state and buffers (~96 bytes a pixel), 2R rows at least:
    // at 1024² that is 40 rows, reused for 40 intervals. Measured (docs/performance.md):
    // 256 KiB strips (2 rows at 1024²) gained nothing over the interval-major order, 1.5 MiB
    // and 4 MiB about 1.5× at 1024².
    // A small image fits the cache whole: there the strips are cut so that every thread has
    // about four in the pipeline (a 131-row frame once had 3, and the threads waited on each
    // other a quarter of the time).
    const int rowBytes = w * 96;
    const int forThreads = (h + 4 * threads_ - 1) / (4 * threads_);
    const int height = std::max(
        2 * reach, std::min(std::clamp((4096 << 10) / std::max(rowBytes, 1), 2, 64), forThreads));
    const int64_t strips = (int64_t(h) + int64_t(std::max(intervals - 1, 0)) * reach) / height + 1;
    auto firstInterval = [&](int64_t strip) {  // the first m at which its rows enter the image
        const int64_t below = strip * height - h + 1;
        return int(std::max<int64_t>(0, below <= 0 ? 0 : (below + reach - 1) / reach));
    };
    auto lastInterval = [&](int64_t strip) {  // the last m at which it still has rows
        return int(std::min<int64_t>(intervals - 1, ((strip + 1) * height - 1) / reach));
    };
    // finished[s]: strip s is done with every interval before this one.
    std::vector<std::atomic<int>> finished(static_cast<std::size_t>(strips));
    std::atomic<int64_t> nextStrip{0};
    // The intervals run in about kEpochs epochs [epochStart, epochEnd). Between two, the
    // workers refresh the needs (scanForNeeds, transformNeeds, applyNeeds), so that the rays
    // that have terminated stop shading entries nobody will read again.
    const int epochLength = std::max(kMinEpochIntervals, (intervals + kEpochs - 1) / kEpochs);
    int epochStart = 0, epochEnd = 0;
    bool windowsReady = false;
    // Whether the workers leave the epoch loop: decided here only, while none of them runs
    // (a worker reading wasCancelled_ after the barrier could see another one's cancellation
    // of the epoch already begun, leave, and strand the others at the next barrier).
    bool stop = false;
    // Each epoch boundary is three barrier phases: the first waits for every strip of the
    // epoch (and computes the windows before the first epoch); the workers then scan their
    // rows for new terminations (scanForNeeds); the second's completion transforms the
    // blocks; the workers apply the result to their rows (applyNeeds); the third's sets up
    // the epoch. On one thread a refresh took a tenth of a 1024² frame.
    int phase = 0;
    bool refreshing = false, applying = false;
    std::vector<char> changedBy(static_cast<std::size_t>(threads_), 0);
    std::barrier sync(threads_, [&]() noexcept {
        if (phase == 0) {
            if (!windowsReady) {
                computeWindows();  // serial: two raster sweeps
                windowsReady = true;
            }
        } else if (phase == 1) {
            applying = refreshing && !wasCancelled_ &&
                       std::find(changedBy.begin(), changedBy.end(), 1) != changedBy.end();
            if (applying) transformNeeds();
        } else {
            epochStart = epochEnd;
            epochEnd = std::min(intervals, epochEnd + epochLength);
            for (int64_t s = 0; s < strips; ++s)
                finished[static_cast<std::size_t>(s)].store(
                    lastInterval(s) < epochStart ? intervals
                                                 : std::max(firstInterval(s), epochStart),
                    std::memory_order_relaxed);
            nextStrip.store(0, std::memory_order_relaxed);
            stop = epochStart >= intervals || wasCancelled_;
            // The end of the epoch about to run is refreshed if another one follows it.
            refreshing = !stop && epochEnd < intervals;
        }
        phase = (phase + 1) % 3;
    });
    blockSteps_.resize(static_cast<std::size_t>(h) * rowBlocks());
    onWorkers([&](int worker) {
        constexpr int kRowsPerClaim = 2;
        for (int y0; (y0 = nextRow.fetch_add(kRowsPerClaim)) < h;)
            for (int y = y0; y < std::min(h, y0 + kRowsPerClaim); ++y) {
                for (int x = 0; x < w; ++x) setUpRay(x, y);
                summariseSteps(y);
            }
        uint64_t samples = 0;
        for (;;) {
            // (None of the flags changes while any worker runs: only the completions write
            // them, and a worker that read wasCancelled_ itself could leave the loop alone
            // and strand the others at the next barrier.)
            sync.arrive_and_wait();  // every strip done; → computeWindows() at first
            if (refreshing)
                changedBy[static_cast<std::size_t>(worker)] = scanForNeeds(worker, epochEnd);
            sync.arrive_and_wait();  // → transformNeeds()
            if (applying) applyNeeds(worker);
            sync.arrive_and_wait();  // → the next epoch's bounds
            if (stop) break;
            const int start = epochStart, end = epochEnd;
            for (int64_t s; (s = nextStrip.fetch_add(1)) < strips;) {
                if (wasCancelled_) break;
                if (cancelled_ && cancelled_()) {
                    wasCancelled_ = true;  // a newer frame is wanted
                    break;
                }
                std::atomic<int>& mine = finished[static_cast<std::size_t>(s)];
                const std::atomic<int>* above =
                    s > 0 ? &finished[static_cast<std::size_t>(s - 1)] : nullptr;
                for (int m = std::max(firstInterval(s), start),
                         last = std::min(lastInterval(s), end - 1);
                     m <= last && !wasCancelled_;) {
                    const bool pair = m + 1 <= last;
                    // A pair (m, m + 1) reads B_{m+1} that strip s − 1 writes in interval m.
                    const int ready = pair ? m + 1 : m;
                    while (above && above->load(std::memory_order_acquire) < ready &&
                           !wasCancelled_)
                        std::this_thread::yield();
                    if (wasCancelled_) break;
                    const int64_t top = s * height - int64_t(m) * reach;
                    if (pair) {
                        samples += processIntervalPair(m, top, height, worker, buffers);
                        mine.store(m + 2, std::memory_order_release);
                        m += 2;
                        continue;
                    }
                    const int yFrom = int(std::max<int64_t>(0, top));
                    const int yTo = int(std::min<int64_t>(h, top + height));
                    const float* current = buffers[m % 2]->data();
                    float* next = buffers[(m + 1) % 2]->data();
                    for (int y = yFrom; y < yTo; ++y)
                        samples += processRow(m, y, worker, current, next);
                    mine.store(m + 1, std::memory_order_release);
                    ++m;
                }
                // Done for this epoch (or for good): nothing below may wait on it.
                mine.store(lastInterval(s) < end ? intervals : std::max(end, firstInterval(s)),
                           std::memory_order_release);
            }
        }
        samples_[static_cast<std::size_t>(worker)] = samples;
    });
    intervalsRun_ = wasCancelled_ ? 0 : intervals;
    current_ = buffers[intervals % 2];
    next_ = buffers[(intervals + 1) % 2];
    current_->resize(static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            writePixel(x, y, rays_.accumulator(static_cast<std::size_t>(y) * w + x));
}

}  // namespace penumbra::render::cpu
