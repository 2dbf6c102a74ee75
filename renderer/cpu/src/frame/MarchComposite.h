#pragma once

// The march and composite of a row over an interval: samples, the transfer table, slice planes
// and surfaces, and the transmittance the occlusion update takes.
#include "frame/FrameRenderer.h"

namespace penumbra::render::cpu {

template <typename Voxel, CpuRenderer::Weights Mode>
float FrameRenderer<Voxel, Mode>::compositePlaneOf(std::size_t i, float visibility, int worker) {
    const RaySetup ray = rays_.setup(i);
    RayAccumulator acc = rays_.accumulator(i);
    float factor;
    if (ray.hitSurface) {
        factor = compositeSurface(acc, {rays_.surfaceR[i], rays_.surfaceG[i], rays_.surfaceB[i]},
                                  f_.ambient, visibility, f_.surfaceReveal);
    } else {
        float value;
        if (bricked_) {
            value = (*bricked_)(positionAtStep(ray, ray.hitStep), levelAt(i, ray.hitStep),
                                cursors_[static_cast<std::size_t>(worker)].cursor);
        } else {
            value = sampler_(positionAtStep(ray, ray.hitStep));
        }
        factor = compositePlane(acc, table_.data() + f_.planeTableOffset, f_.tfCount,
                                tableCoordinate(value), f_.ambient, visibility);
    }
    rays_.setAccumulator(i, acc);
    return factor;
}

template <typename Voxel, CpuRenderer::Weights Mode>
void FrameRenderer<Voxel, Mode>::runEmissionAbsorption() {
    std::atomic<int> nextRow{0};
    onWorkers([&](int worker) {
        uint64_t samples = 0;
        for (int y; (y = nextRow.fetch_add(1)) < f_.height;) {
            if (cancelled_ && cancelled_()) {
                wasCancelled_ = true;
                break;
            }
            const std::size_t rowStart = static_cast<std::size_t>(y) * f_.width;
            for (int x = 0; x < f_.width; ++x) setUpRay(x, y);
            if (vectorMarch_) {
                samples += cpu::marchRangeAvx2<Voxel>(
                    volumeAccess_, tableAccess_, f_.ambient, f_.earlyTermination, true, rays_,
                    rowStart, f_.width, std::numeric_limits<int>::min(),
                    std::numeric_limits<int>::max(), nullptr, nullptr);
            } else if (vectorBricks_) {
                samples += cpu::marchBrickedRangeAvx2<Voxel>(
                    cursors_[static_cast<std::size_t>(worker)].access, tableAccess_, f_.ambient,
                    f_.earlyTermination, true, rays_, rowStart, f_.width,
                    std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), nullptr,
                    nullptr);
            } else {
                for (int x = 0; x < f_.width; ++x)
                    marchScalar(rowStart + x, rays_.kBegin[rowStart + x], rays_.kEnd[rowStart + x],
                                1.0f, true, samples, worker);
            }
            for (int x = 0; x < f_.width; ++x) {
                if (rays_.kHit[rowStart + x] != kNoHit)
                    compositePlaneOf(rowStart + x, 1.0f, worker);
                writePixel(x, y, rays_.accumulator(rowStart + x));
            }
        }
        samples_[static_cast<std::size_t>(worker)] = samples;
    });
}

template <typename Voxel, CpuRenderer::Weights Mode>
uint64_t FrameRenderer<Voxel, Mode>::processRow(int m, int y, int worker, const float* current,
                                                float* nextImage) {
    RowScratch& scratch = scratch_[static_cast<std::size_t>(worker)];
    float* transmittance = scratch.transmittanceRow(0, f_.width);
    const uint64_t samples = marchRow(m, y, worker, current, transmittance);
    updateRow(m, y, current, nextImage, transmittance);
    return samples;
}

template <typename Voxel, CpuRenderer::Weights Mode>
uint64_t FrameRenderer<Voxel, Mode>::marchRow(int m, int y, int worker, const float* current,
                                              float* transmittance) {
    const RowSpan& span = rowSpans_[static_cast<std::size_t>(y)];
    if (m < span.first || m > span.last) return 0;
    resetTransmittance(span, transmittance);
    // (Any ray with steps here lies in the span; rays without steps keep transmittance 1.)
    return marchPixels(m, y, worker, current, transmittance, span.xFrom, span.xTo + 1);
}

template <typename Voxel, CpuRenderer::Weights Mode>
void FrameRenderer<Voxel, Mode>::resetTransmittance(const cpu::RowSpan& span,
                                                    float* transmittance) const {
    const int end = std::min(span.xTo + 9, f_.width + 8);
    if (end > span.xFrom)
        std::memcpy(transmittance + span.xFrom, ones_.data(),
                    static_cast<std::size_t>(end - span.xFrom) * sizeof(float));
}

template <typename Voxel, CpuRenderer::Weights Mode>
void FrameRenderer<Voxel, Mode>::summariseSteps(int y) {
    const int w = f_.width, count = rowBlocks();
    const std::size_t rowStart = static_cast<std::size_t>(y) * w;
    IntervalRange* blocks = blockSteps_.data() + static_cast<std::size_t>(y) * count;
    for (int b = 0; b < count; ++b) {
        IntervalRange span{std::numeric_limits<int>::max(), std::numeric_limits<int>::min()};
        for (int x = b * kRowBlock; x < std::min(w, (b + 1) * kRowBlock); ++x) {
            const std::size_t i = rowStart + x;
            if (rays_.kBegin[i] <= rays_.kEnd[i]) {
                span.first = std::min(span.first, rays_.kBegin[i]);
                span.last = std::max(span.last, rays_.kEnd[i]);
            }
            if (rays_.kHit[i] != kNoHit) {
                span.first = std::min(span.first, rays_.kHit[i]);
                span.last = std::max(span.last, rays_.kHit[i]);
            }
        }
        blocks[b] = span;
    }
}

template <typename Voxel, CpuRenderer::Weights Mode>
void FrameRenderer<Voxel, Mode>::withSteps(int y, int kA, int kB, int& from, int& to) const {
    const IntervalRange* blocks = blockSteps_.data() + static_cast<std::size_t>(y) * rowBlocks();
    auto stepsIn = [&](int x) {
        const IntervalRange& b = blocks[x / kRowBlock];
        return b.first <= kB && b.last >= kA;
    };
    while (from < to && !stepsIn(from)) from = (from / kRowBlock + 1) * kRowBlock;
    while (to > from && !stepsIn(to - 1)) to = (to - 1) / kRowBlock * kRowBlock;
}

}  // namespace penumbra::render::cpu
