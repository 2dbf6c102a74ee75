#pragma once

// Ray set-up: each pixel's ray, its clipped step range, its footprint for the level of detail,
// and the frame's run (the setup, then EA or DO).
#include "frame/FrameRenderer.h"

namespace penumbra::render::cpu {

template <typename Voxel, CpuRenderer::Weights Mode>
uint64_t FrameRenderer<Voxel, Mode>::run() {
    rays_.resize(static_cast<std::size_t>(f_.width) * f_.height);
    if (bricked_) {
        cursors_.assign(static_cast<std::size_t>(threads_), WorkerCursor{});
        cpu::BrickAccess access{};
        vectorBricks_ =
            vectorised_ && Mode == CpuRenderer::Weights::Exact && bricked_->describe(access);
        for (WorkerCursor& w : cursors_) {
            w.access = access;
            w.access.fallback = &brickedFallback;
            w.access.context = &w;
            w.access.coarserSamples = &w.cursor.coarser;
            w.frame = this;
        }
        footprintAt_.assign(static_cast<std::size_t>(f_.width) * f_.height, 0.0f);
        footprintPerStep_.assign(footprintAt_.size() + 8, 0.0f);  // vector loads: padded
        footprintAt_.resize(footprintPerStep_.size(), 0.0f);
        if (bricked_->levelOfDetail())
            for (WorkerCursor& w : cursors_) {
                w.access.footprintAt = footprintAt_.data();
                w.access.footprintPerStep = footprintPerStep_.data();
            }
    }
    samples_.assign(static_cast<std::size_t>(threads_), 0);
    if (f_.directionalOcclusion)
        runDirectionalOcclusion();
    else
        runEmissionAbsorption();
    uint64_t total = 0;
    for (uint64_t s : samples_) total += s;
    return total;
}

template <typename Voxel, CpuRenderer::Weights Mode>
void FrameRenderer<Voxel, Mode>::findClearBlocks(const cpu::BlockedVolume& blocked) {
    const cpu::TableAccess& was = storage_.clearBlocksFor;
    if (storage_.clearBlocksOf != blocked.serial || was.count != tableAccess_.count ||
        was.scale != tableAccess_.scale || was.offset != tableAccess_.offset ||
        was.clearFrom != tableAccess_.clearFrom || was.clearTo != tableAccess_.clearTo) {
        cpu::clearBlocks(blocked, tableAccess_, storage_.clearBlocks);
        storage_.clearBlocksOf = blocked.serial;
        storage_.clearBlocksFor = tableAccess_;
    }
    clearBlocked_ = &blocked;
}

template <typename Voxel, CpuRenderer::Weights Mode>
void FrameRenderer<Voxel, Mode>::trimClearEnds(RaySetup& ray) const {
    if (!clearBlocked_ || ray.kBegin > ray.kEnd) return;
    const cpu::BlockedVolume& blocked = *clearBlocked_;
    const float maxX = static_cast<float>(sampler_.nx - 1),
                maxY = static_cast<float>(sampler_.ny - 1),
                maxZ = static_cast<float>(sampler_.nz - 1);
    // The sample's cell as the vector march finds it (whose max takes 0 for a NaN, as
    // std::max(0, NaN) does).
    auto clearAt = [&](int k) {
        const Float3 u = samplePosition(ray, k);
        const int x0 = static_cast<int>(std::min(std::max(0.0f, u.x), maxX)),
                  y0 = static_cast<int>(std::min(std::max(0.0f, u.y), maxY)),
                  z0 = static_cast<int>(std::min(std::max(0.0f, u.z), maxZ));
        return storage_.clearBlocks[blocked.blockOf(x0, y0, z0)] != 0;
    };
    int first = ray.kBegin;
    while (first <= ray.kEnd && clearAt(first)) ++first;
    if (first > ray.kEnd) {
        ray.kBegin = ray.kEnd + 1;  // no sample left
        return;
    }
    int last = ray.kEnd;
    while (clearAt(last)) --last;  // stops at `first` at the latest
    ray.kBegin = first, ray.kEnd = last;
}

template <typename Voxel, CpuRenderer::Weights Mode>
void FrameRenderer<Voxel, Mode>::setUpRay(int x, int y) {
    const std::size_t i = static_cast<std::size_t>(y) * f_.width + x;
    if (surfaces_.count == 0) {
        RaySetup ray = onSampledVolume(setupRay(f_, x, y));
        trimClearEnds(ray);
        rays_.set(i, ray);
        if (bricked_) setUpFootprint(i, x, y, ray);
        return;
    }
    const SurfaceHit hit = intersectSurfaces(f_, surfaces_, x, y);
    RaySetup ray = onSampledVolume(setupRay(f_, x, y, hit.t));
    trimClearEnds(ray);
    rays_.set(i, ray);
    if (bricked_) setUpFootprint(i, x, y, ray);
    if (ray.hitSurface) {
        rays_.surfaceR[i] = hit.colour.x;
        rays_.surfaceG[i] = hit.colour.y;
        rays_.surfaceB[i] = hit.colour.z;
    }
}

template <typename Voxel, CpuRenderer::Weights Mode>
void FrameRenderer<Voxel, Mode>::setUpFootprint(std::size_t i, int x, int y, const RaySetup& ray) {
    if (!bricked_->levelOfDetail()) return;
    const FootprintLine line = rayFootprint(f_, x, y, ray);
    footprintPerStep_[i] = line.perStep;
    footprintAt_[i] = line.at;
}

template <typename Voxel, CpuRenderer::Weights Mode>
int FrameRenderer<Voxel, Mode>::levelAt(std::size_t i, float k) const {
    return bricked_->levelFor(footprintAt_[i] + footprintPerStep_[i] * k);
}

template <typename Voxel, CpuRenderer::Weights Mode>
RaySetup FrameRenderer<Voxel, Mode>::onSampledVolume(RaySetup ray) const {
    if (!coarse_) return ray;
    // Coarse voxel (x, j, k) is voxel (x, 2j, 2k).
    const Float3 o = ray.originVoxel, s = ray.stepVoxel;
    ray.originVoxel = {o.x, 0.5f * o.y, 0.5f * o.z};
    ray.stepVoxel = {s.x, 0.5f * s.y, 0.5f * s.z};
    return ray;
}

}  // namespace penumbra::render::cpu
