#pragma once

// What a frame needs on the device besides its kernels (DeviceStages.cuh): the volume texture
// (uploaded once per volume), the transfer table, the per-pixel ray state and occlusion buffers,
// the tiles' occlusion windows, the horizon surfaces, and the frame's sequence from set-up to
// resolve, with the occlusion intervals left to a schedule. The product renderer's schedule is
// the graph of interval kernels (runGraph); the benchmark's peers (tests/gpu) bring their own.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <vector>

#include "DeviceStages.cuh"
#include "penumbra/render/BrickPool.h"

namespace penumbra::render {
namespace {

struct FrameResources {
    int device = 0;
    std::string deviceName;
    cudaStream_t stream = nullptr;
    cudaEvent_t start = nullptr, stop = nullptr;

    // Volume texture, cached by identity of the voxels.
    cudaArray_t volumeArray = nullptr;
    cudaTextureObject_t volumeTexture = 0;
    cudaTextureObject_t volumePointTexture = 0;  // the same array, unfiltered (slice planes)
    const void* volumeVoxels = nullptr;
    glm::ivec3 volumeDims{0};
    VoxelFormat volumeFormat = VoxelFormat::UInt8;
    uint64_t volumeRevision = ~0ull;

    DeviceArray<float4> table;
    cudaTextureObject_t tableTexture = 0;
    int tableCapacity = 0;

    // A streamed volume's brick pool (PagedVolume.h), kept across frames of the same volume.
    struct BrickPool {
        std::unique_ptr<BrickPoolResidency> residency;
        uint64_t source = 0;
        VoxelFormat format = VoxelFormat::UInt8;
        glm::ivec3 dims{0};
        int brickSize = 0;
        DeviceArray<unsigned char> slots;
        DeviceArray<int32_t> table;
        DeviceArray<uint8_t> flags;
        std::vector<uint8_t> hostFlags;
    } bricks;

    DeviceArray<float4> accum, image, surfaceColour;
    DeviceArray<int4> summary;
    DeviceArray<float> bufferA, bufferB, surfaceT;
    DeviceArray<float2> footprint;

    // Horizon surfaces, cached by the host data's identity and revision.
    struct SurfaceCopy {
        DeviceArray<float> heights;
        DeviceArray<unsigned char> colours;
        const float* source = nullptr;
        uint64_t revision = ~0ull;
        std::size_t cells = 0;
    };
    SurfaceCopy surfaces[kMaxSurfaces];
    DeviceArray<uchar4> rgba;
    DeviceArray<unsigned long long> sampleCounter;
    DeviceArray<int2> tileActivity, tileWindows;
    std::vector<IntervalRange> hostActivity;
    int lastIntervals = 0;
    const float* lastBuffer = nullptr;  // where the last DO frame's final occlusion buffer is
    int lastWidth = 0, lastHeight = 0;

    cudaGraphExec_t graph = nullptr;
    int graphWidth = 0, graphHeight = 0, graphIntervals = 0;
    bool graphPaged = false;

    ~FrameResources() {
        if (graph) cudaGraphExecDestroy(graph);
        if (tableTexture) cudaDestroyTextureObject(tableTexture);
        releaseVolume();
        if (start) cudaEventDestroy(start);
        if (stop) cudaEventDestroy(stop);
        if (stream) cudaStreamDestroy(stream);
    }

    void releaseVolume() {
        if (volumeTexture) cudaDestroyTextureObject(volumeTexture);
        if (volumePointTexture) cudaDestroyTextureObject(volumePointTexture);
        if (volumeArray) cudaFreeArray(volumeArray);
        volumeTexture = 0;
        volumePointTexture = 0;
        volumeArray = nullptr;
        volumeVoxels = nullptr;
    }

    void ensureVolume(const VolumeView& v, std::size_t memoryLimit) {
        if (volumeArray && v.voxels == volumeVoxels && v.dims == volumeDims &&
            v.format == volumeFormat && v.revision == volumeRevision)
            return;
        releaseVolume();
        const std::size_t bytes = v.byteSize();
        std::size_t freeBytes = 0, totalBytes = 0;
        PENUMBRA_CUDA(cudaMemGetInfo(&freeBytes, &totalBytes));
        if (memoryLimit > 0) freeBytes = std::min(freeBytes, memoryLimit);
        // Leave room for the image-sized buffers and the driver.
        const double usable = static_cast<double>(freeBytes) * 0.85;
        auto tooLarge = [&](const std::string& why) {
            const int factor = std::max(
                2, static_cast<int>(std::ceil(std::cbrt(static_cast<double>(bytes) / usable))));
            return VolumeTooLargeError(
                "the volume (" + std::to_string(bytes >> 20) + " MiB) does not fit in the " +
                    std::to_string(freeBytes >> 20) + " MiB free on " + deviceName + " (" + why +
                    "); render a copy downsampled " + std::to_string(factor) + "× per axis instead",
                factor);
        };
        if (static_cast<double>(bytes) > usable) throw tooLarge("not enough free memory");
        const cudaChannelFormatDesc desc = v.format == VoxelFormat::UInt8
                                               ? cudaCreateChannelDesc<unsigned char>()
                                               : cudaCreateChannelDesc<float>();
        const cudaExtent extent = make_cudaExtent(v.dims.x, v.dims.y, v.dims.z);
        const cudaError_t status = cudaMalloc3DArray(&volumeArray, &desc, extent);
        if (status == cudaErrorMemoryAllocation) {
            cudaGetLastError();
            volumeArray = nullptr;
            throw tooLarge("allocation failed");
        }
        check(status, "cudaMalloc3DArray (volume)");
        const std::size_t elementBytes = v.format == VoxelFormat::UInt8 ? 1 : 4;
        cudaMemcpy3DParms copy{};
        copy.srcPtr = make_cudaPitchedPtr(const_cast<void*>(v.voxels), v.dims.x * elementBytes,
                                          v.dims.x, v.dims.y);
        copy.dstArray = volumeArray;
        copy.extent = extent;
        copy.kind = cudaMemcpyHostToDevice;
        PENUMBRA_CUDA(cudaMemcpy3D(&copy));
        cudaResourceDesc resource{};
        resource.resType = cudaResourceTypeArray;
        resource.res.array.array = volumeArray;
        cudaTextureDesc texture{};
        texture.addressMode[0] = texture.addressMode[1] = texture.addressMode[2] =
            cudaAddressModeClamp;
        texture.filterMode = cudaFilterModeLinear;
        texture.readMode =
            v.format == VoxelFormat::UInt8 ? cudaReadModeNormalizedFloat : cudaReadModeElementType;
        texture.normalizedCoords = 0;
        PENUMBRA_CUDA(cudaCreateTextureObject(&volumeTexture, &resource, &texture, nullptr));
        texture.filterMode = cudaFilterModePoint;
        PENUMBRA_CUDA(cudaCreateTextureObject(&volumePointTexture, &resource, &texture, nullptr));
        volumeVoxels = v.voxels;
        volumeDims = v.dims;
        volumeFormat = v.format;
        volumeRevision = v.revision;
    }

    // The pool for a streamed volume: `budget` bytes of slots (0: half the device's free memory),
    // kept while the frames are of the same volume (BrickedVolume::source). The coarsest level is
    // copied in at once; the page table and cleared flags go before every frame.
    PagesOnDevice ensureBrickPool(const Scene& scene, std::size_t budget) {
        const BrickedVolume& v = *scene.bricks;
        const std::size_t voxelBytes = scene.volume.format == VoxelFormat::UInt8 ? 1 : 4;
        BrickPool& p = bricks;
        if (!p.residency || v.source == 0 || p.source != v.source ||
            p.format != scene.volume.format || p.dims != scene.volume.dims ||
            p.brickSize != v.brickSize) {
            releaseBrickPool();
            releaseVolume();  // an in-core volume's texture is not needed meanwhile
            const std::size_t n = static_cast<std::size_t>(v.brickSize);
            const std::size_t slotBytes = n * n * n * voxelBytes;
            std::size_t freeBytes = 0, totalBytes = 0;
            PENUMBRA_CUDA(cudaMemGetInfo(&freeBytes, &totalBytes));
            const std::size_t bytes = budget > 0 ? budget : freeBytes / 2;
            std::size_t pages = 0;
            for (const auto& level : v.levels) pages += level.pages.size();
            const std::size_t slotCount = std::min(bytes / slotBytes, pages);
            p.residency = std::make_unique<BrickPoolResidency>(v, slotCount, voxelBytes);
            const cudaError_t status = cudaMalloc(&p.slots.data, slotCount * slotBytes);
            if (status != cudaSuccess) {
                cudaGetLastError();
                p.slots.data = nullptr;
                p.residency.reset();
                throw RenderError("the brick pool of " +
                                  std::to_string((slotCount * slotBytes) >> 20) +
                                  " MiB does not fit on " + deviceName + " (" +
                                  cudaGetErrorString(status) + "); set a smaller brick budget");
            }
            p.slots.count = slotCount * slotBytes;
            p.table.ensure(p.residency->pages(), "cudaMalloc (page table)");
            p.flags.ensure(p.residency->pages(), "cudaMalloc (brick flags)");
            p.source = v.source;
            p.format = scene.volume.format;
            p.dims = scene.volume.dims;
            p.brickSize = v.brickSize;
        }
        copyUploads(p.residency->pinCoarsest(v));
        const auto& table = p.residency->pageTable();
        PENUMBRA_CUDA(cudaMemcpyAsync(p.table.data, table.data(), table.size() * sizeof(int32_t),
                                      cudaMemcpyHostToDevice, stream));
        PENUMBRA_CUDA(cudaMemsetAsync(p.flags.data, 0, p.residency->pages(), stream));
        return {p.table.data, p.slots.data, p.flags.data,
                static_cast<int>(p.residency->slotVoxels()),
                scene.volume.format == VoxelFormat::UInt8 ? 1 : 0};
    }

    void releaseBrickPool() {
        bricks.residency.reset();
        bricks.slots.release();
        bricks.table.release();
        bricks.flags.release();
        bricks.source = 0;
    }

    // Bricks into their slots, in stream order before the next frame. The sources are pageable
    // host memory, so each call returns once its bytes are staged: the caller's snapshot may go.
    void copyUploads(const std::vector<PoolUpload>& uploads) {
        const std::size_t slotBytes =
            bricks.residency->slotVoxels() * (bricks.format == VoxelFormat::UInt8 ? 1 : 4);
        for (const PoolUpload& u : uploads)
            PENUMBRA_CUDA(
                cudaMemcpyAsync(bricks.slots.data + static_cast<std::size_t>(u.slot) * slotBytes,
                                u.source, u.bytes, cudaMemcpyHostToDevice, stream));
    }

    // After a streamed frame: what its rays read and wanted, and the uploads they asked for.
    BrickUse afterStreamedFrame(const BrickedVolume& snapshot) {
        BrickPool& p = bricks;
        p.hostFlags.resize(p.residency->pages());
        PENUMBRA_CUDA(cudaMemcpy(p.hostFlags.data(), p.flags.data, p.hostFlags.size(),
                                 cudaMemcpyDeviceToHost));
        BrickPoolResidency::Plan plan = p.residency->afterFrame(p.hostFlags.data(), snapshot);
        // A snapshot that names no volume gets a new pool every frame (ensureBrickPool): uploads
        // for it would be lost, and a caller waiting for them would never see the last.
        const bool kept = snapshot.source != 0;
        if (kept) copyUploads(plan.uploads);
        BrickUse use;
        use.missing = std::move(plan.hostMissing);
        use.used = std::move(plan.used);
        use.uploads = kept ? plan.uploads.size() : 0;
        return use;
    }

    void uploadTable(const std::vector<Float4>& entries) {
        const int count = static_cast<int>(entries.size());
        if (count > tableCapacity) {
            if (tableTexture) cudaDestroyTextureObject(tableTexture);
            tableTexture = 0;
            table.release();
            table.ensure(static_cast<std::size_t>(count), "cudaMalloc (transfer table)");
            cudaResourceDesc resource{};
            resource.resType = cudaResourceTypeLinear;
            resource.res.linear.devPtr = table.data;
            resource.res.linear.desc = cudaCreateChannelDesc<float4>();
            resource.res.linear.sizeInBytes = static_cast<std::size_t>(count) * sizeof(float4);
            cudaTextureDesc texture{};
            texture.readMode = cudaReadModeElementType;
            texture.filterMode = cudaFilterModePoint;
            PENUMBRA_CUDA(cudaCreateTextureObject(&tableTexture, &resource, &texture, nullptr));
            tableCapacity = count;
        }
        PENUMBRA_CUDA(cudaMemcpyAsync(table.data, entries.data(), entries.size() * sizeof(float4),
                                      cudaMemcpyHostToDevice, stream));
    }

    void ensureImage(int width, int height) {
        const std::size_t n = static_cast<std::size_t>(width) * height;
        summary.ensure(n, "cudaMalloc (ray state)");
        accum.ensure(n, "cudaMalloc (ray state)");
        surfaceT.ensure(n, "cudaMalloc (surface hits)");
        surfaceColour.ensure(n, "cudaMalloc (surface hits)");
        footprint.ensure(n, "cudaMalloc (ray footprints)");
        bufferA.ensure(n, "cudaMalloc (occlusion buffer)");
        bufferB.ensure(n, "cudaMalloc (occlusion buffer)");
        sampleCounter.ensure(1, "cudaMalloc (counter)");
        const std::size_t tiles = static_cast<std::size_t>((width + kBlockX - 1) / kBlockX) *
                                  ((height + kBlockY - 1) / kBlockY);
        tileActivity.ensure(tiles, "cudaMalloc (tile activity)");
        tileWindows.ensure(tiles, "cudaMalloc (tile windows)");
    }

    // From the tiles' activity (after the set-up kernel) to their occlusion windows, on the host.
    void computeTileWindows(const FrameConstants& f, dim3 grid) {
        const std::size_t tiles = static_cast<std::size_t>(grid.x) * grid.y;
        hostActivity.resize(tiles);
        static_assert(sizeof(IntervalRange) == sizeof(int2));
        PENUMBRA_CUDA(cudaMemcpyAsync(hostActivity.data(), tileActivity.data, tiles * sizeof(int2),
                                      cudaMemcpyDeviceToHost, stream));
        PENUMBRA_CUDA(cudaStreamSynchronize(stream));
        // Per side: a tilted light's occlusion travels mostly away from the light.
        const auto windows =
            tileOcclusionWindows(hostActivity, static_cast<int>(grid.x), static_cast<int>(grid.y),
                                 kBlockX, kBlockY, tapReachPerSide(f));
        PENUMBRA_CUDA(cudaMemcpyAsync(tileWindows.data, windows.data(), tiles * sizeof(int2),
                                      cudaMemcpyHostToDevice, stream));
        // The host vector must outlive the copy: wait for it (the frame's kernels follow anyway).
        PENUMBRA_CUDA(cudaStreamSynchronize(stream));
    }

    RayBuffers rayBuffers() const {
        return {summary.data, accum.data, surfaceT.data, surfaceColour.data, footprint.data};
    }

    SurfaceSet uploadSurfaces(const Scene& scene) {
        SurfaceSet set{};
        set.count = static_cast<int>(std::min<std::size_t>(scene.surfaces.size(), kMaxSurfaces));
        const int width = scene.volume.dims.y, height = scene.volume.dims.z;
        const std::size_t cells = static_cast<std::size_t>(width) * height;
        for (int k = 0; k < set.count; ++k) {
            const HeightFieldSurface& s = scene.surfaces[static_cast<std::size_t>(k)];
            SurfaceCopy& copy = surfaces[k];
            if (copy.source != s.heights || copy.revision != s.revision || copy.cells != cells) {
                copy.heights.ensure(cells, "cudaMalloc (horizon surface)");
                copy.colours.ensure(3 * cells, "cudaMalloc (horizon surface)");
                PENUMBRA_CUDA(cudaMemcpyAsync(copy.heights.data, s.heights, cells * sizeof(float),
                                              cudaMemcpyHostToDevice, stream));
                PENUMBRA_CUDA(cudaMemcpyAsync(copy.colours.data, s.colours, 3 * cells,
                                              cudaMemcpyHostToDevice, stream));
                copy.source = s.heights;
                copy.revision = s.revision;
                copy.cells = cells;
            }
            set.surface[k] = {copy.heights.data, copy.colours.data, width, height,
                              s.minHeight,       s.maxHeight};
        }
        return set;
    }

    void launchIntervals(int first, int count, dim3 grid, dim3 block, bool paged) {
        const RayBuffers rays = rayBuffers();
        for (int m = first; m < first + count; ++m) {
            const float* current = (m % 2 == 0) ? bufferA.data : bufferB.data;
            float* next = (m % 2 == 0) ? bufferB.data : bufferA.data;
            if (paged)
                intervalKernel<PagedRayOps>
                    <<<grid, block, 0, stream>>>(m, rays, current, next, tileWindows.data);
            else
                intervalKernel<DeviceRayOps>
                    <<<grid, block, 0, stream>>>(m, rays, current, next, tileWindows.data);
        }
    }

    void runGraph(int width, int height, int intervals, dim3 grid, dim3 block, bool paged) {
        const int padded = (intervals + kIntervalPadding - 1) / kIntervalPadding * kIntervalPadding;
        if (!graph || graphWidth != width || graphHeight != height || graphIntervals != padded ||
            graphPaged != paged) {
            if (graph) cudaGraphExecDestroy(graph);
            graph = nullptr;
            cudaGraph_t captured = nullptr;
            PENUMBRA_CUDA(cudaStreamBeginCapture(stream, cudaStreamCaptureModeThreadLocal));
            launchIntervals(0, padded, grid, block, paged);
            PENUMBRA_CUDA(cudaStreamEndCapture(stream, &captured));
            const cudaError_t status = cudaGraphInstantiate(&graph, captured, 0);
            cudaGraphDestroy(captured);
            check(status, "cudaGraphInstantiate");
            graphWidth = width;
            graphHeight = height;
            graphIntervals = padded;
            graphPaged = paged;
        }
        PENUMBRA_CUDA(cudaGraphLaunch(graph, stream));
    }

    // Whether the interval kernels read the rays' summaries and use the 3×3 occlusion stencil
    // (both on in the product; the benchmark's peers turn them off to measure them).
    bool raySummaries = true, occlusionStencil = true;
    double lastGpuMs = 0.0;
    std::size_t brickBudget = 0;  // bytes of brick slots for streamed volumes (0: half of free)
    bool framePaged = false;      // the frame in progress samples the brick pool

    // One frame: constants, volume, table, set-up, the occlusion intervals through `intervals`
    // (called with the frame's constants and launch grid; it returns the buffer the last interval
    // wrote), then the resolve into the float image and/or RGBA8 at `rgba8`. Frames of all
    // instances in this translation unit share c_frame and are serialised.
    template <typename Intervals>
    RenderStats renderFrame(const Scene& scene, int width, int height, void* rgba8,
                            std::size_t pitch, Image* hostImage, std::size_t memoryLimit,
                            const std::atomic<bool>* cancel, Intervals&& intervals) {
        const auto wallStart = std::chrono::steady_clock::now();
        std::lock_guard lock(g_frameMutex);
        PENUMBRA_CUDA(cudaSetDevice(device));
        PreparedFrame prepared = prepareFrame(scene, width, height);
        if (!occlusionStencil) prepared.constants.occlusionStencil = 0;
        PagesOnDevice pages{};
        framePaged = scene.bricks != nullptr;
        if (scene.bricks) {
            pages = ensureBrickPool(scene, brickBudget);
        } else {
            releaseBrickPool();  // its memory is the in-core volume's now
            ensureVolume(scene.volume, memoryLimit);
        }
        ensureImage(width, height);
        if (hostImage)
            image.ensure(static_cast<std::size_t>(width) * height, "cudaMalloc (float image)");
        uploadTable(prepared.table);
        FrameOnDevice frame{prepared.constants,
                            scene.bricks ? 0 : volumeTexture,
                            scene.bricks ? 0 : volumePointTexture,
                            tableTexture,
                            raySummaries ? 1 : 0,
                            scene.bricks ? 1 : 0,
                            pages,
                            scene.bricks ? bricks.residency->layout() : PagedLayout{}};
        const FrameConstants& f = prepared.constants;
        const dim3 block(kBlockX, kBlockY);
        const dim3 grid((width + kBlockX - 1) / kBlockX, (height + kBlockY - 1) / kBlockY);
        RenderStats stats;
        stats.backend = "cuda";
        stats.width = width;
        stats.height = height;
        stats.step = f.step;
        // A frame already stale when it starts is not begun (the graph itself runs to its end).
        if (cancel && cancel->load(std::memory_order_relaxed)) {
            stats.cancelled = true;
            return stats;
        }
        PENUMBRA_CUDA(cudaEventRecord(start, stream));
        PENUMBRA_CUDA(cudaMemcpyToSymbolAsync(c_frame, &frame, sizeof frame, 0,
                                              cudaMemcpyHostToDevice, stream));
        PENUMBRA_CUDA(cudaMemsetAsync(sampleCounter.data, 0, sizeof(unsigned long long), stream));
        const RayBuffers rays = rayBuffers();
        if (f.surfaceCount > 0) {
            surfaceKernel<<<grid, block, 0, stream>>>(uploadSurfaces(scene), rays);
            PENUMBRA_CUDA(cudaGetLastError());
        }
        if (!f.directionalOcclusion) {
            emissionAbsorptionKernel<<<grid, block, 0, stream>>>(rays, sampleCounter.data);
            PENUMBRA_CUDA(cudaGetLastError());
            lastIntervals = 0;
            lastBuffer = bufferA.data;
        } else {
            setupKernel<<<grid, block, 0, stream>>>(rays, bufferA.data, bufferB.data,
                                                    sampleCounter.data, tileActivity.data);
            PENUMBRA_CUDA(cudaGetLastError());
            lastBuffer = intervals(f, grid, block);
            PENUMBRA_CUDA(cudaGetLastError());
            lastIntervals = f.intervals;
            lastWidth = width;
            lastHeight = height;
            stats.intervals = f.intervals;
        }
        const glm::vec3 bg = scene.params.background;
        resolveKernel<<<grid, block, 0, stream>>>(accum.data, hostImage ? image.data : nullptr,
                                                  static_cast<uchar4*>(rgba8), pitch,
                                                  make_float3(bg.r, bg.g, bg.b));
        PENUMBRA_CUDA(cudaGetLastError());
        PENUMBRA_CUDA(cudaEventRecord(stop, stream));
        unsigned long long samples = 0;
        PENUMBRA_CUDA(cudaMemcpyAsync(&samples, sampleCounter.data, sizeof samples,
                                      cudaMemcpyDeviceToHost, stream));
        if (hostImage)
            PENUMBRA_CUDA(cudaMemcpyAsync(hostImage->pixels.data(), image.data,
                                          static_cast<std::size_t>(width) * height * sizeof(float4),
                                          cudaMemcpyDeviceToHost, stream));
        PENUMBRA_CUDA(cudaStreamSynchronize(stream));
        float gpuMs = 0.0f;
        PENUMBRA_CUDA(cudaEventElapsedTime(&gpuMs, start, stop));
        lastGpuMs = gpuMs;
        stats.samples = samples;
        if (scene.bricks) stats.bricks = afterStreamedFrame(*scene.bricks);
        stats.milliseconds =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wallStart)
                .count();
        return stats;
    }

    // The buffer interval m writes: B when m is even, so the last interval decides.
    const float* bufferAfter(int intervals) const {
        return intervals == 0 ? bufferA.data
                              : ((intervals - 1) % 2 == 0 ? bufferB.data : bufferA.data);
    }

    // The product's schedule: one launch per interval, captured once in a CUDA graph.
    const float* runGraphSchedule(const FrameConstants& f, dim3 grid, dim3 block) {
        computeTileWindows(f, grid);
        runGraph(f.width, f.height, f.intervals, grid, block, framePaged);
        return bufferAfter(f.intervals);
    }

    std::vector<float> occlusionBufferCopy() const {
        std::vector<float> out(static_cast<std::size_t>(lastWidth) * lastHeight);
        if (lastBuffer)
            check(cudaMemcpy(out.data(), lastBuffer, out.size() * sizeof(float),
                             cudaMemcpyDeviceToHost),
                  "copying the occlusion buffer");
        return out;
    }
};

}  // namespace
}  // namespace penumbra::render
