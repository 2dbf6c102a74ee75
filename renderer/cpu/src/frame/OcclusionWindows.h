#pragma once

// The occlusion windows: for each pixel the first interval whose buffer entry may differ from 1
// and the last that reads it, so that the update touches only what can change.
#include "frame/FrameRenderer.h"

namespace penumbra::render::cpu {

template <typename Voxel, CpuRenderer::Weights Mode>
void FrameRenderer<Voxel, Mode>::computeWindows() {
    const int w = f_.width, h = f_.height;
    reach_ = render::tapReachPixels(f_);
    // The windows follow the occlusion's travel per side (a tilted light's goes mostly away
    // from the light); the interior and the row extents keep the largest reach.
    reachPerSide_ = render::tapReachPerSide(f_);
    metric_ = render::occlusionMetric(reachPerSide_);
    const int64_t unit = metric_.unit;
    std::vector<int64_t>& first = first_;
    first.resize(static_cast<std::size_t>(w) * h);
    lastActive_.assign(first.size(), kNoInterval);
    knownTerminated_.assign(first.size(), 0);
    blockLastRead_.assign(
        static_cast<std::size_t>(needBlocksX()) * ((h + kNeedBlock - 1) / kNeedBlock),
        kNoTileActivity);
    for (std::size_t i = 0; i < first.size(); ++i) {
        int begin = std::max(rays_.kBegin[i], f_.kFirst), end = std::min(rays_.kEnd[i], f_.kLast);
        if (rays_.kHit[i] != kNoHit) {  // the plane's step slot is activity too
            if (begin > end) begin = end = rays_.kHit[i];
            begin = std::min(begin, rays_.kHit[i]);
            end = std::max(end, rays_.kHit[i]);
        }
        if (begin <= end) {
            first[i] = int64_t((begin - f_.kFirst) / f_.occlusionInterval) * unit;
            lastActive_[i] = (end - f_.kFirst) / f_.occlusionInterval;
        } else {
            first[i] = kNone;
        }
    }
    windowSweep(first, true);
    windows_.resize(first.size());
    for (std::size_t i = 0; i < first.size(); ++i) {
        const int64_t lo =
            first[i] >= kNone / 2 ? std::numeric_limits<int>::max() : first[i] / unit;
        windows_[i].first =
            static_cast<int>(std::min<int64_t>(lo, std::numeric_limits<int>::max()));
    }
    computeNeeds();
    rowSpans_.assign(static_cast<std::size_t>(h),
                     {std::numeric_limits<int>::max(), std::numeric_limits<int>::min(), w, -1});
    for (int y = 0; y < h; ++y) {
        RowSpan& span = rowSpans_[static_cast<std::size_t>(y)];
        for (int x = 0; x < w; ++x) {
            const Window& wdw = windows_[static_cast<std::size_t>(y) * w + x];
            if (wdw.first > wdw.needed) continue;
            span.first = std::min(span.first, wdw.first - 1);
            span.xFrom = std::min(span.xFrom, x);
            span.xTo = std::max(span.xTo, x);
        }
    }
    summariseNeeds();
}

template <typename Voxel, CpuRenderer::Weights Mode>
void FrameRenderer<Voxel, Mode>::computeNeeds() {
    std::vector<int64_t>& last = needScratch_;
    const int64_t unit = metric_.unit;
    last.resize(lastActive_.size());
    for (std::size_t i = 0; i < last.size(); ++i)
        last[i] = lastActive_[i] == kNoInterval ? -kNone : int64_t(lastActive_[i]) * unit;
    windowSweep(last, false);
    for (std::size_t i = 0; i < last.size(); ++i) {
        const int64_t hi =
            last[i] <= -kNone / 2 ? std::numeric_limits<int>::min() : (last[i] + unit - 1) / unit;
        windows_[i].needed =
            static_cast<int>(std::max<int64_t>(hi, std::numeric_limits<int>::min()));
    }
}

template <typename Voxel, CpuRenderer::Weights Mode>
void FrameRenderer<Voxel, Mode>::summariseNeeds() {
    const int w = f_.width, h = f_.height;
    const int blocks = rowBlocks();
    blockWindows_.assign(static_cast<std::size_t>(h) * blocks,
                         {std::numeric_limits<int>::max(), std::numeric_limits<int>::min()});
    for (int y = 0; y < h; ++y) {
        RowSpan& span = rowSpans_[static_cast<std::size_t>(y)];
        span.last = std::numeric_limits<int>::min();
        for (int x = 0; x < w; ++x) {
            const Window& wdw = windows_[static_cast<std::size_t>(y) * w + x];
            Window& block = blockWindows_[static_cast<std::size_t>(y) * blocks + x / kRowBlock];
            block.first = std::min(block.first, wdw.first);
            block.needed = std::max(block.needed, wdw.needed);
            if (wdw.first <= wdw.needed) span.last = std::max(span.last, wdw.needed);
        }
    }
}

template <typename Voxel, CpuRenderer::Weights Mode>
bool FrameRenderer<Voxel, Mode>::scanForNeeds(int worker, int end) {
    const int w = f_.width, bw = needBlocksX();  // (blockLastRead_: sized by computeWindows)
    bool changed = false;
    forWorkerRows(worker, [&](int y) {
        int* blockRow = blockLastRead_.data() + static_cast<std::size_t>(y / kNeedBlock) * bw;
        if (y % kNeedBlock == 0) std::fill(blockRow, blockRow + bw, kNoTileActivity);
        // (Only a row's span can hold rays with steps, or entries anyone updates.)
        const RowSpan& span = rowSpans_[static_cast<std::size_t>(y)];
        for (int x = span.xFrom; x <= span.xTo; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * w + x;
            int last = lastActive_[i];
            if (last == kNoInterval) continue;
            if (rays_.terminated[i] && !knownTerminated_[i]) {
                knownTerminated_[i] = 1;
                const int before = last;
                last = std::min(last, end - 1);
                // A surface's slot mixes its colour in even behind a terminated ray
                // (surfaceReveal).
                if (rays_.kHit[i] != kNoHit)
                    last = std::max(last, (rays_.kHit[i] - f_.kFirst) / f_.occlusionInterval);
                if (last < before) lastActive_[i] = last, changed = true;
            }
            int& block = blockRow[x / kNeedBlock];
            block = std::max(block, last);
        }
    });
    return changed;
}

template <typename Voxel, CpuRenderer::Weights Mode>
void FrameRenderer<Voxel, Mode>::transformNeeds() {
    tileNeededIntervals(blockLastRead_, needBlocksX(), (f_.height + kNeedBlock - 1) / kNeedBlock,
                        kNeedBlock, kNeedBlock, reachPerSide_, blockNeeded_, transformScratch_);
}

template <typename Voxel, CpuRenderer::Weights Mode>
void FrameRenderer<Voxel, Mode>::applyNeeds(int worker) {
    const int w = f_.width, bw = needBlocksX();
    const int windowBlocks = rowBlocks();
    forWorkerRows(worker, [&](int y) {
        const int* neededRow = blockNeeded_.data() + static_cast<std::size_t>(y / kNeedBlock) * bw;
        Window* summary = blockWindows_.data() + static_cast<std::size_t>(y) * windowBlocks;
        for (int b = 0; b < windowBlocks; ++b) summary[b].needed = std::numeric_limits<int>::min();
        RowSpan& span = rowSpans_[static_cast<std::size_t>(y)];
        span.last = std::numeric_limits<int>::min();
        for (int x = span.xFrom; x <= span.xTo; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * w + x;
            Window& window = windows_[i];
            window.needed = std::min(window.needed, neededRow[x / kNeedBlock]);
            Window& block = summary[x / kRowBlock];
            block.needed = std::max(block.needed, window.needed);
            if (window.first <= window.needed) span.last = std::max(span.last, window.needed);
            if (!knownTerminated_[i]) continue;
            // Its samples of interval m serve B_{m+1} only.
            const int64_t lastStep =
                int64_t(f_.kFirst) + int64_t(window.needed) * f_.occlusionInterval - 1;
            if (lastStep < rays_.kEnd[i])
                rays_.kEnd[i] = static_cast<int>(
                    std::max<int64_t>(lastStep, std::numeric_limits<int>::min() / 2));
        }
    });
}

template <typename Voxel, CpuRenderer::Weights Mode>
void FrameRenderer<Voxel, Mode>::windowSweep(std::vector<int64_t>& v, bool minimum) const {
    occlusionDistanceTransform(v, f_.width, f_.height, metric_, minimum);
}

template <typename Voxel, CpuRenderer::Weights Mode>
bool FrameRenderer<Voxel, Mode>::updateRange(int m, int y, int& updateFrom, int& updateTo) const {
    const RowSpan& span = rowSpans_[static_cast<std::size_t>(y)];
    if (m < span.first || m > span.last) return false;
    const int w = f_.width;
    const std::size_t rowStart = static_cast<std::size_t>(y) * w;
    // The first and last pixel that needs its entry, scanned in from either end of the
    // span, skipping blocks whose windows' union leaves out the interval (a whole-span scan
    // was 7 % of a frame).
    const int j = m + 1;
    auto needsUpdate = [&](int x) {
        const Window window = windows_[rowStart + x];
        return j >= window.first && j <= window.needed;
    };
    const int blocks = rowBlocks();
    const Window* block = blockWindows_.data() + static_cast<std::size_t>(y) * blocks;
    auto blockMayNeed = [&](int x) {
        const Window& b = block[x / kRowBlock];
        return j >= b.first && j <= b.needed;
    };
    // (A block that leaves the interval out is passed over without reading its pixels.)
    int x = span.xFrom;
    for (;;) {
        if (x > span.xTo) return false;
        const int blockEnd = std::min(span.xTo, (x / kRowBlock + 1) * kRowBlock - 1);
        if (blockMayNeed(x)) {
            while (x <= blockEnd && !needsUpdate(x)) ++x;
            if (x <= blockEnd) break;
        }
        x = blockEnd + 1;
    }
    updateFrom = x;
    x = span.xTo;  // a needed pixel lies at updateFrom ≤ x, so this scan ends there at latest
    for (;;) {
        const int blockStart = x / kRowBlock * kRowBlock;
        if (blockMayNeed(x)) {
            while (x >= blockStart && !needsUpdate(x)) --x;
            if (x >= blockStart) break;
        }
        x = blockStart - 1;
    }
    updateTo = x;
    return true;
}

template <typename Voxel, CpuRenderer::Weights Mode>
cpu::PixelRange& FrameRenderer<Voxel, Mode>::writtenRange(int m, int y) {
    return bufferExtents_[static_cast<std::size_t>((m + 1) % 2) * f_.height + y];
}

template <typename Voxel, CpuRenderer::Weights Mode>
cpu::UpdateExtents FrameRenderer<Voxel, Mode>::updateExtents(int m, int y) {
    const int reach = std::max(1, reach_);
    const cpu::PixelRange* rows =
        bufferExtents_.data() + static_cast<std::size_t>(m % 2) * f_.height;
    cpu::PixelRange inputs;
    for (int r = std::max(0, y - reach); r <= std::min(f_.height - 1, y + reach); ++r)
        if (!rows[r].empty()) inputs.add(rows[r].from - reach, rows[r].to + reach);
    return {inputs, &writtenRange(m, y)};
}

}  // namespace penumbra::render::cpu
