#include "penumbra/render/CpuRenderer.h"

#include <algorithm>
#include <atomic>
#include <barrier>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <new>
#include <thread>

#include "BrickedSampler.h"
#include "OcclusionKernels.h"
#include "VolumeSampler.h"
#include "frame/FrameRenderer.h"
#include "penumbra/render/Downsample.h"
#include "penumbra/render/RayMath.h"

namespace penumbra::render {

// Instantiated in FrameRenderers.cpp, with the stages' definitions.
extern template class cpu::FrameRenderer<uint8_t, CpuRenderer::Weights::Exact>;
extern template class cpu::FrameRenderer<float, CpuRenderer::Weights::Exact>;

CpuRenderer::CpuRenderer(int threads)
    : threads_(threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency())) {}

std::vector<float>* CpuRenderer::renderFrame(const cpu::FrameJob& job, bool uint8) {
    return uint8 ? cpu::renderFrameWith<uint8_t, Weights::Exact>(job)
                 : cpu::renderFrameWith<float, Weights::Exact>(job);
}

// What a copy of a volume was made from: a new identity or revision means new voxels.
struct CpuRenderer::VolumeKey {
    const void* source = nullptr;
    uint64_t revision = 0;
    glm::ivec3 dims{0};
    VoxelFormat format = VoxelFormat::UInt8;
    static VolumeKey of(const VolumeView& v) { return {v.voxels, v.revision, v.dims, v.format}; }
    bool operator==(const VolumeKey&) const = default;
};

struct CpuRenderer::CoarseLevel {
    VolumeKey key;
    DownsampledVolume level;
};

const VolumeView* CpuRenderer::coarseLevelFor(const Scene& scene) {
    const VolumeView& v = scene.volume;
    if (!coarseLevelOn_ || scene.params.quality != Quality::Interactive || !v.voxels ||
        scene.bricks || std::min(v.dims.y, v.dims.z) < kCoarseLevelMinEdge ||
        v.voxelCount() > kCoarseLevelMaxVoxels)
        return nullptr;
    if (!coarse_ || !(coarse_->key == VolumeKey::of(v))) {
        coarse_.reset();  // the old level goes before the new one is built
        auto level = std::make_shared<CoarseLevel>();
        level->key = VolumeKey::of(v);
        level->level = everyOtherTrace(v);
        coarse_ = std::move(level);
    }
    return &coarse_->level.view;
}

struct CpuRenderer::BlockedCopy {
    VolumeKey key;
    cpu::BlockedVolume blocks;
};

const cpu::BlockedVolume* CpuRenderer::blockedCopyFor(const VolumeView& v, int slot) {
    std::shared_ptr<BlockedCopy>& copy = blocked_[slot];
    // Only the vector march reads it (exact weights, AVX2, 32-bit voxel indices).
    if (!blockedCopiesOn_ || !vectorised_ || !cpu::haveAvx2() || weights() != Weights::Exact ||
        !v.voxels || !cpu::vectorMarchReads(v.dims.x, v.voxelCount()) ||
        v.voxelCount() > kBlockedCopyMaxVoxels ||
        !cpu::blockedCopyFits(v.dims.x, v.dims.y, v.dims.z))
        return nullptr;
    if (!copy || !(copy->key == VolumeKey::of(v))) {
        copy.reset();  // the old copy goes before the new one is built
        auto made = std::make_shared<BlockedCopy>();
        made->key = VolumeKey::of(v);
        try {
            made->blocks = v.format == VoxelFormat::UInt8
                               ? cpu::blockVolume(static_cast<const uint8_t*>(v.voxels), v.dims.x,
                                                  v.dims.y, v.dims.z, threads_)
                               : cpu::blockVolume(static_cast<const float*>(v.voxels), v.dims.x,
                                                  v.dims.y, v.dims.z, threads_);
        } catch (const std::bad_alloc&) {
            return nullptr;  // a speed-up only: without the memory, sample the volume in place
        }
        copy = std::move(made);
    }
    return &copy->blocks;
}

cpu::FrameStorage& CpuRenderer::frameStorage() {
    if (!frameStorage_) frameStorage_ = std::make_shared<cpu::FrameStorage>();
    return *frameStorage_;
}

RenderStats CpuRenderer::render(const Scene& scene, Image& image) {
    const auto start = std::chrono::steady_clock::now();
    if (image.width <= 0 || image.height <= 0)
        throw RenderError("render: resize the image before rendering");
    PreparedFrame prepared = prepareFrame(scene, image.width, image.height);
    // The stencil where the frame allows it (not for a tilted light) and the peer does not ask
    // for the 8 taps.
    if (!occlusionStencil_) prepared.constants.occlusionStencil = 0;
    RenderStats stats;
    stats.backend = name();
    stats.width = image.width;
    stats.height = image.height;
    const std::function<bool()> cancelled = [this] { return cancelRequested(); };
    const VolumeView* coarse = coarseLevelFor(scene);
    const cpu::BlockedVolume* blocked =
        scene.bricks ? nullptr : blockedCopyFor(coarse ? *coarse : scene.volume, coarse ? 1 : 0);
    const cpu::FrameJob job{prepared, scene,    coarse,   blocked,        threads_, vectorised_,
                            image,    bufferA_, bufferB_, frameStorage(), stats,    cancelled};
    current_ = renderFrame(job, scene.volume.format == VoxelFormat::UInt8);
    stats.milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

namespace {

template <typename Voxel>
std::optional<glm::vec3> pickWith(const PreparedFrame& prepared, const Scene& scene, int px, int py,
                                  float alpha) {
    const FrameConstants& f = prepared.constants;
    const VolumeView& v = scene.volume;
    const VolumeSampler<Voxel, CpuRenderer::Weights::Exact> inCore{
        static_cast<const Voxel*>(v.voxels),
        v.dims.x,
        v.dims.y,
        v.dims.z,
        v.dims.x,
        static_cast<std::ptrdiff_t>(v.dims.x) * v.dims.y};
    // A streamed volume: the finest resident level at each sample.
    using Bricked = BrickedSampler<Voxel, CpuRenderer::Weights::Exact>;
    std::unique_ptr<Bricked> bricked;
    if (scene.bricks) bricked = std::make_unique<Bricked>(*scene.bricks);
    typename Bricked::Cursor cursor;
    auto sampler = [&](Float3 u) { return bricked ? (*bricked)(u, 0, cursor) : inCore(u); };
    const SurfaceSet surfaces = cpu::surfaceSet(scene);
    const RaySetup ray =
        setupRay(f, px, py, surfaces.count ? intersectSurfaces(f, surfaces, px, py).t : kNoSurface);
    auto toWorld = [&](Float3 u) {
        return glm::vec3(v.voxelToWorld * glm::vec4(u.x, u.y, u.z, 1.0f));
    };
    RayAccumulator acc;
    for (int k = ray.kBegin; k <= ray.kEnd; ++k) {
        const Float3 u = samplePosition(ray, k);
        const Float4 s =
            classify(prepared.table.data(), f.tfCount, sampler(u) * f.tfScale + f.tfOffset);
        composite(acc, s, 1.0f, 1.0f, 0);
        if (acc.a >= alpha) return toWorld(u);
    }
    if (ray.kHit != kNoHit) return toWorld(positionAtStep(ray, ray.hitStep));
    return std::nullopt;
}

}  // namespace

std::optional<glm::vec3> pickSurface(const Scene& scene, int width, int height, int px, int py,
                                     float alpha) {
    Scene s = scene;
    s.params.quality = Quality::Final;
    const PreparedFrame prepared = prepareFrame(s, width, height);
    if (px < 0 || py < 0 || px >= width || py >= height) return std::nullopt;
    return scene.volume.format == VoxelFormat::UInt8 ? pickWith<uint8_t>(prepared, s, px, py, alpha)
                                                     : pickWith<float>(prepared, s, px, py, alpha);
}

}  // namespace penumbra::render
