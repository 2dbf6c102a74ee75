// The benchmark's schedule peers (SchedulePeers.h) on the product's device stages and resources.
#include <cooperative_groups.h>

#include "../../renderer/cuda/src/FrameResources.cuh"
#include "SchedulePeers.h"

namespace penumbra::render {
namespace {

namespace cg = cooperative_groups;

// Every interval in one cooperative launch: each block walks tiles (as intervalKernel's blocks
// would) and grid.sync() stands where the kernel boundary stood. grid.sync() orders the global
// memory writes of all threads before it against the reads after it, which is what the boundary
// guaranteed; the per-pixel work is intervalPixel in both, so the result is the same bit for bit.
__global__ void persistentKernel(RayBuffers rays, float* bufferA, float* bufferB,
                                 const int2* __restrict__ tileWindows, int tilesX, int tilesY) {
    const FrameConstants& f = c_frame.f;
    cg::grid_group grid = cg::this_grid();
    const int tiles = tilesX * tilesY;
    const int tx = threadIdx.x % kBlockX, ty = threadIdx.x / kBlockX;
    for (int m = 0; m < f.intervals; ++m) {
        const float* current = (m % 2 == 0) ? bufferA : bufferB;
        float* next = (m % 2 == 0) ? bufferB : bufferA;
        for (int tile = blockIdx.x; tile < tiles; tile += gridDim.x) {
            const int2 window = tileWindows[tile];
            if (intervalSkips({window.x, window.y}, m)) continue;
            const int x = (tile % tilesX) * kBlockX + tx, y = (tile / tilesX) * kBlockY + ty;
            if (x < f.width && y < f.height)
                intervalPixel(m, x, y, rays, current, next, &rays.accum[y * f.width + x]);
        }
        grid.sync();
    }
}

// The persistent scheme with the rays' accumulators on chip. The interval loop, the barrier and
// the per-pixel code are persistentKernel's; what changes is only where a ray's colour and alpha
// wait between intervals: in the block's shared memory instead of global memory, which the graph
// and persistent schemes read and write once per pixel per interval (32 bytes of the ~70 a pixel
// moves in an interval). Block b owns tiles b, b + gridDim.x, …; its slot s is pixel s % 128 of its
// tile s / 128. Slots past the shared capacity keep their accumulator in global memory.
__global__ void residentKernel(RayBuffers rays, float* bufferA, float* bufferB,
                               const int2* __restrict__ tileWindows, int tilesX, int tilesY,
                               int sharedSlots) {
    extern __shared__ float4 s_accum[];
    const FrameConstants& f = c_frame.f;
    cg::grid_group grid = cg::this_grid();
    constexpr int kTilePixels = kBlockX * kBlockY;
    const int tiles = tilesX * tilesY;
    const int ownedTiles = (tiles - static_cast<int>(blockIdx.x) + gridDim.x - 1) / gridDim.x;
    const int slots = ownedTiles * kTilePixels;
    auto pixelOf = [&](int slot, int& tile, int& x, int& y) {
        tile = blockIdx.x + (slot / kTilePixels) * gridDim.x;
        const int p = slot % kTilePixels;
        x = (tile % tilesX) * kBlockX + p % kBlockX;
        y = (tile / tilesX) * kBlockY + p / kBlockX;
    };
    // Each thread loads, updates and stores only its own slots: no block barrier is needed.
    for (int slot = threadIdx.x; slot < min(slots, sharedSlots); slot += blockDim.x) {
        int tile, x, y;
        pixelOf(slot, tile, x, y);
        if (x < f.width && y < f.height) s_accum[slot] = rays.accum[y * f.width + x];
    }
    for (int m = 0; m < f.intervals; ++m) {
        const float* current = (m % 2 == 0) ? bufferA : bufferB;
        float* next = (m % 2 == 0) ? bufferB : bufferA;
        for (int slot = threadIdx.x; slot < slots; slot += blockDim.x) {
            int tile, x, y;
            pixelOf(slot, tile, x, y);
            const int2 window = tileWindows[tile];
            if (intervalSkips({window.x, window.y}, m)) continue;
            if (x >= f.width || y >= f.height) continue;
            float4* accumSlot = slot < sharedSlots ? &s_accum[slot] : &rays.accum[y * f.width + x];
            intervalPixel(m, x, y, rays, current, next, accumSlot);
        }
        grid.sync();
    }
    for (int slot = threadIdx.x; slot < min(slots, sharedSlots); slot += blockDim.x) {
        int tile, x, y;
        pixelOf(slot, tile, x, y);
        if (x < f.width && y < f.height) rays.accum[y * f.width + x] = s_accum[slot];
    }
}

// The batched scheme (OcclusionBatch.h): each block runs `levels` intervals of its tile with the
// occlusion buffer of the tile and its margin in shared memory, and the kernel boundary is the
// barrier only between batches. Tiles, threads and the largest margin are BatchTiling's; the
// margin bounds the shared memory a block takes.
constexpr std::size_t kBatchSharedBytes = sizeof(float4) * BatchTiling::tileX * BatchTiling::tileY +
                                          2 * sizeof(float) * BatchTiling::windowPixels;

__global__ void __launch_bounds__(BatchTiling::threads, 2)
    batchKernel(int batch, int levels, TapReach sides, int reach, RayBuffers rays,
                const float* __restrict__ from, float* __restrict__ to,
                const int2* __restrict__ batchWindows,
                const int2* __restrict__ batchRegionActivity) {
    extern __shared__ float4 s_batch[];
    const FrameConstants& f = c_frame.f;
    const int m0 = batch * levels;
    if (m0 >= f.intervals) return;  // padding node of a reused graph
    const int count = min(levels, f.intervals - m0);
    const int2 window = batchWindows[blockIdx.y * gridDim.x + blockIdx.x];
    if (batchSkips({window.x, window.y}, m0, count)) return;
    const int x0 = blockIdx.x * BatchTiling::tileX, y0 = blockIdx.y * BatchTiling::tileY;
    const PixelRect tile{x0, y0, min(x0 + BatchTiling::tileX, f.width),
                         min(y0 + BatchTiling::tileY, f.height)};
    const int tileWidth = rectWidth(tile);
    float4* accumulators = s_batch;
    float* window0 = reinterpret_cast<float*>(s_batch + BatchTiling::tileX * BatchTiling::tileY);
    float* window1 = window0 + BatchTiling::windowPixels;
    const BlockTeam team;
    // The accumulators of the tile's rays stay in shared memory for the batch (occlusionBatch's
    // first barrier orders these loads before their use).
    team.forEach(rectArea(tile), [&](int i) {
        accumulators[i] = rays.accum[(tile.y0 + i / tileWidth) * f.width + tile.x0 + i % tileWidth];
    });
    const int2 region = batchRegionActivity[blockIdx.y * gridDim.x + blockIdx.x];
    const bool quiet = batchQuiet({region.x, region.y}, m0, count);
    if (!occlusionBatch(f, team, DeviceRayOps{rays}, tile, m0, count, sides, reach, quiet, from, to,
                        window0, window1, accumulators))
        return;  // all ones, nothing sampled: the accumulators are unchanged
    // Same thread ↔ pixel mapping as the batch's last level: no barrier needed.
    team.forEach(rectArea(tile), [&](int i) {
        rays.accum[(tile.y0 + i / tileWidth) * f.width + tile.x0 + i % tileWidth] = accumulators[i];
    });
}

// The graph's interval with its later stages left out, to separate their costs (gpu_bench's
// stage rows; the images are not the product's). Stages 1: the ray set up (the summary read, and
// the ray recomputed where it has a sample in the interval); 2: and its samples fetched and
// classified; 3: and composited into the ray's accumulator. None runs the occlusion update: each
// writes next = current · the interval's transmittance, so the full interval kernel less stage 3
// is the update's cost.
template <int Stages>
__global__ void stageIntervalKernel(int m, RayBuffers rays, const float* __restrict__ current,
                                    float* __restrict__ next,
                                    const int2* __restrict__ tileWindows) {
    static_assert(Stages >= 1 && Stages <= 3);
    const FrameConstants& f = c_frame.f;
    if (m >= f.intervals) return;
    const int2 window = tileWindows[blockIdx.y * gridDim.x + blockIdx.x];
    if (intervalSkips({window.x, window.y}, m)) return;
    const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
    if (x >= f.width || y >= f.height) return;
    const int i = y * f.width + x;
    const DeviceRayOps ops{rays};
    const float visibility = current[i];
    RaySummary summary;
    if (ops.summary(x, y, summary) && (m < summary.first || m > summary.last)) {
        next[i] = visibility;
        return;
    }
    const RaySetup ray = ops.ray(x, y);
    const int kA = f.kFirst + m * f.occlusionInterval;
    const int first = maxi(kA, ray.kBegin),
              last = mini(mini(intervalLastStep(f, m), f.kLast), ray.kEnd);
    float transmittance = 1.0f;
    if constexpr (Stages == 1) {
        // Keeps the set-up live: its result decides the value written.
        transmittance = first <= last ? 1.0f : 1.0f - 1e-30f * ray.zEyeStep;
    } else if constexpr (Stages == 2) {
        for (int k = first; k <= last; ++k) transmittance *= 1.0f - ops.sample(ray, k).w;
    } else {
        if (first <= last) {
            RayAccumulator acc = loadAccumulator(rays.accum, i);
            for (int k = first; k <= last; ++k) {
                const Float4 s = ops.sample(ray, k);
                composite(acc, s, f.ambient, visibility, f.earlyTermination);
                transmittance *= 1.0f - s.w;
            }
            rays.accum[i] = make_float4(acc.r, acc.g, acc.b, acc.a);
        }
    }
    next[i] = visibility * transmittance;
}

}  // namespace

struct gpu::PeerRenderer::Impl : FrameResources {
    DeviceArray<int2> batchWindows, batchRegionActivity;
    std::vector<IntervalRange> batchWindowsHost, batchRegionHost;
    cudaGraphExec_t batchGraph = nullptr;
    int batchGraphWidth = 0, batchGraphHeight = 0, batchGraphBatches = 0, batchGraphLevels = 0,
        batchGraphReach = 0;
    TapReach batchGraphSides{0, 0, 0, 0};
    static bool sameSides(TapReach a, TapReach b) {
        return a.right == b.right && a.left == b.left && a.down == b.down && a.up == b.up;
    }
    bool batchSharedSet = false;
    int persistentBlocks = 0;
    int residentThreads = 0, residentSharedBytes = 0, residentBlocks = 0;
    std::size_t residentSharedLimit = 0;
    int stagesOnly = 0;  // Plain scheme: 1–3 runs stageIntervalKernel<stagesOnly> (0: the full one)

    ~Impl() {
        if (batchGraph) cudaGraphExecDestroy(batchGraph);
    }

    // The batched scheme's windows, from the activity computeTileWindows copied to the host.
    void computeBatchWindows(const FrameConstants& f, dim3 grid) {
        const int reach = tapReachPixels(f);
        // The batched scheme's tiles are 4 × 4 of these.
        static_assert(BatchTiling::tileX % kBlockX == 0 && BatchTiling::tileY % kBlockY == 0);
        int coarseX = 0, coarseY = 0;
        const auto coarse = coarsenActivity(hostActivity, static_cast<int>(grid.x),
                                            static_cast<int>(grid.y), BatchTiling::tileX / kBlockX,
                                            BatchTiling::tileY / kBlockY, coarseX, coarseY);
        batchWindowsHost = tileOcclusionWindows(coarse, coarseX, coarseY, BatchTiling::tileX,
                                                BatchTiling::tileY, tapReachPerSide(f));
        batchWindows.ensure(batchWindowsHost.size(), "cudaMalloc (batch windows)");
        PENUMBRA_CUDA(cudaMemcpyAsync(batchWindows.data, batchWindowsHost.data(),
                                      batchWindowsHost.size() * sizeof(int2),
                                      cudaMemcpyHostToDevice, stream));
        // And the activity of each batch tile's window (the tile grown by the batch's margin).
        // (The largest side's reach on every side: a bound on the per-side growth.)
        const int margin =
            reach * batchLevels(tapReachPerSide(f), BatchTiling::maxMargin, BatchTiling::maxLevels);
        batchRegionHost = grownTileActivity(
            hostActivity, static_cast<int>(grid.x), static_cast<int>(grid.y), kBlockX, kBlockY,
            BatchTiling::tileX, BatchTiling::tileY, margin, f.width, f.height);
        batchRegionActivity.ensure(batchRegionHost.size(), "cudaMalloc (batch windows)");
        PENUMBRA_CUDA(cudaMemcpyAsync(batchRegionActivity.data, batchRegionHost.data(),
                                      batchRegionHost.size() * sizeof(int2), cudaMemcpyHostToDevice,
                                      stream));
        PENUMBRA_CUDA(cudaStreamSynchronize(stream));
    }

    // The persistent scheme: as many blocks as can be resident at once (a cooperative launch
    // needs them all resident for grid.sync). Returns false where cooperative launch is missing.
    bool runPersistent(dim3 tileGrid) {
        int supported = 0;
        cudaDeviceGetAttribute(&supported, cudaDevAttrCooperativeLaunch, device);
        if (!supported) return false;
        if (persistentBlocks == 0) {
            int perSm = 0, sms = 0;
            PENUMBRA_CUDA(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&perSm, persistentKernel,
                                                                        kBlockX * kBlockY, 0));
            PENUMBRA_CUDA(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, device));
            persistentBlocks = std::max(1, perSm * sms);
        }
        const int tiles = static_cast<int>(tileGrid.x * tileGrid.y);
        const dim3 grid(static_cast<unsigned>(std::min(persistentBlocks, tiles))),
            block(kBlockX * kBlockY);
        RayBuffers rays = rayBuffers();
        float* a = bufferA.data;
        float* b = bufferB.data;
        const int2* windows = tileWindows.data;
        int tilesX = static_cast<int>(tileGrid.x), tilesY = static_cast<int>(tileGrid.y);
        void* args[] = {&rays, &a, &b, &windows, &tilesX, &tilesY};
        PENUMBRA_CUDA(cudaLaunchCooperativeKernel(reinterpret_cast<void*>(persistentKernel), grid,
                                                  block, args, 0, stream));
        return true;
    }

    // The resident scheme: one block per multiprocessor, as many threads as the kernel's registers
    // allow (up to 1024), and all the shared memory a block may opt in to for the accumulators.
    bool runResident(dim3 tileGrid) {
        int supported = 0;
        cudaDeviceGetAttribute(&supported, cudaDevAttrCooperativeLaunch, device);
        if (!supported) return false;
        if (residentBlocks == 0) {
            cudaFuncAttributes attributes{};
            PENUMBRA_CUDA(cudaFuncGetAttributes(&attributes, residentKernel));
            int optIn = 0, sms = 0;
            PENUMBRA_CUDA(
                cudaDeviceGetAttribute(&optIn, cudaDevAttrMaxSharedMemoryPerBlockOptin, device));
            PENUMBRA_CUDA(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, device));
            const int threads = std::min(1024, attributes.maxThreadsPerBlock) / 128 * 128;
            int shared = optIn - static_cast<int>(attributes.sharedSizeBytes);
            if (residentSharedLimit > 0)
                shared = std::min(shared, static_cast<int>(residentSharedLimit));
            shared = shared / 16 * 16;
            PENUMBRA_CUDA(cudaFuncSetAttribute(
                residentKernel, cudaFuncAttributeMaxDynamicSharedMemorySize, shared));
            int perSm = 0;
            PENUMBRA_CUDA(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&perSm, residentKernel,
                                                                        threads, shared));
            if (perSm < 1 || threads < 128) return false;
            residentThreads = threads;
            residentSharedBytes = shared;
            residentBlocks = sms;
        }
        const int tiles = static_cast<int>(tileGrid.x * tileGrid.y);
        const dim3 grid(static_cast<unsigned>(std::min(residentBlocks, tiles))),
            block(static_cast<unsigned>(residentThreads));
        RayBuffers rays = rayBuffers();
        float* a = bufferA.data;
        float* b = bufferB.data;
        const int2* windows = tileWindows.data;
        int tilesX = static_cast<int>(tileGrid.x), tilesY = static_cast<int>(tileGrid.y);
        int sharedSlots = residentSharedBytes / 16;
        void* args[] = {&rays, &a, &b, &windows, &tilesX, &tilesY, &sharedSlots};
        PENUMBRA_CUDA(
            cudaLaunchCooperativeKernel(reinterpret_cast<void*>(residentKernel), grid, block, args,
                                        static_cast<std::size_t>(residentSharedBytes), stream));
        return true;
    }

    // The batched scheme: ⌈intervals / L⌉ launches of batchKernel in a CUDA graph (padded like
    // the interval graph). Returns false where the taps reach too far for the shared window.
    bool runBatched(const FrameConstants& f) {
        const int reach = tapReachPixels(f);
        const TapReach sides = tapReachPerSide(f);  // the batches grow their tiles by these
        if (!batchFits(sides, BatchTiling::maxMargin)) return false;
        const int levels = batchLevels(sides, BatchTiling::maxMargin, BatchTiling::maxLevels);
        const int batches = (f.intervals + levels - 1) / levels;
        const int padded = (batches + 7) / 8 * 8;
        if (!batchSharedSet) {
            PENUMBRA_CUDA(cudaFuncSetAttribute(batchKernel,
                                               cudaFuncAttributeMaxDynamicSharedMemorySize,
                                               static_cast<int>(kBatchSharedBytes)));
            batchSharedSet = true;
        }
        if (!batchGraph || batchGraphWidth != f.width || batchGraphHeight != f.height ||
            batchGraphBatches != padded || batchGraphLevels != levels || batchGraphReach != reach ||
            !sameSides(batchGraphSides, sides)) {
            if (batchGraph) cudaGraphExecDestroy(batchGraph);
            batchGraph = nullptr;
            const dim3 grid((f.width + BatchTiling::tileX - 1) / BatchTiling::tileX,
                            (f.height + BatchTiling::tileY - 1) / BatchTiling::tileY);
            const RayBuffers rays = rayBuffers();
            cudaGraph_t captured = nullptr;
            PENUMBRA_CUDA(cudaStreamBeginCapture(stream, cudaStreamCaptureModeThreadLocal));
            for (int b = 0; b < padded; ++b) {
                const float* from = b % 2 == 0 ? bufferA.data : bufferB.data;
                float* to = b % 2 == 0 ? bufferB.data : bufferA.data;
                batchKernel<<<grid, BatchTiling::threads, kBatchSharedBytes, stream>>>(
                    b, levels, sides, reach, rays, from, to, batchWindows.data,
                    batchRegionActivity.data);
            }
            PENUMBRA_CUDA(cudaStreamEndCapture(stream, &captured));
            const cudaError_t status = cudaGraphInstantiate(&batchGraph, captured, 0);
            cudaGraphDestroy(captured);
            check(status, "cudaGraphInstantiate (batches)");
            batchGraphWidth = f.width;
            batchGraphHeight = f.height;
            batchGraphBatches = padded;
            batchGraphLevels = levels;
            batchGraphReach = reach;
            batchGraphSides = sides;
        }
        PENUMBRA_CUDA(cudaGraphLaunch(batchGraph, stream));
        // Batch b writes B when b is even, so the last one decides.
        lastBuffer =
            batches == 0 ? bufferA.data : ((batches - 1) % 2 == 0 ? bufferB.data : bufferA.data);
        return true;
    }
};

namespace gpu {

PeerRenderer::PeerRenderer(Scheme scheme, int device)
    : impl_(std::make_unique<Impl>()), scheme_(scheme) {
    std::string detail;
    if (!cudaDeviceUsable(&detail))
        throw RenderError("the CUDA backend is not available: " + detail);
    impl_->device = device;
    PENUMBRA_CUDA(cudaSetDevice(device));
    cudaDeviceProp props{};
    PENUMBRA_CUDA(cudaGetDeviceProperties(&props, device));
    impl_->deviceName = props.name;
    PENUMBRA_CUDA(cudaStreamCreateWithFlags(&impl_->stream, cudaStreamNonBlocking));
    PENUMBRA_CUDA(cudaEventCreate(&impl_->start));
    PENUMBRA_CUDA(cudaEventCreate(&impl_->stop));
}

PeerRenderer::~PeerRenderer() = default;

void PeerRenderer::setRaySummaries(bool on) {
    impl_->raySummaries = on;
}
void PeerRenderer::setOcclusionStencil(bool on) {
    impl_->occlusionStencil = on;
}
void PeerRenderer::setStagesOnly(int stages) {
    if (stages < 0 || stages > 3) throw RenderError("setStagesOnly: 0 to 3 stages");
    impl_->stagesOnly = stages;
}
void PeerRenderer::setResidentSharedLimit(std::size_t bytes) {
    impl_->residentSharedLimit = bytes;
    impl_->residentBlocks = 0;  // sized again at the next Resident frame
}
double PeerRenderer::lastGpuMilliseconds() const {
    return impl_->lastGpuMs;
}

RenderStats PeerRenderer::render(const Scene& scene, Image& image) {
    if (image.width <= 0 || image.height <= 0)
        throw RenderError("render: resize the image before rendering");
    return renderInternal(scene, image.width, image.height, nullptr, 0, &image);
}

RenderStats PeerRenderer::renderRgba8(const Scene& scene, int width, int height,
                                      std::vector<uint8_t>& out) {
    impl_->rgba.ensure(static_cast<std::size_t>(width) * height, "cudaMalloc (RGBA image)");
    RenderStats stats = renderInternal(scene, width, height, impl_->rgba.data,
                                       static_cast<std::size_t>(width) * 4, nullptr);
    out.resize(static_cast<std::size_t>(width) * height * 4);
    PENUMBRA_CUDA(cudaMemcpy(out.data(), impl_->rgba.data, out.size(), cudaMemcpyDeviceToHost));
    return stats;
}

RenderStats PeerRenderer::renderInternal(const Scene& scene, int width, int height, void* rgba8,
                                         std::size_t pitch, Image* image) {
    Impl& d = *impl_;
    if (scene.bricks && scheme_ != Scheme::Graph)
        throw RenderError("the schedule peers render volumes in memory only");
    return d.renderFrame(
        scene, width, height, rgba8, pitch, image, 0, nullptr,
        [&](const FrameConstants& f, dim3 grid, dim3 block) -> const float* {
            lastScheme_ = scheme_;
            d.computeTileWindows(f, grid);
            d.lastBuffer = d.bufferAfter(f.intervals);
            bool ran = true;
            switch (scheme_) {
                case Scheme::Graph:
                    ran = false;
                    break;
                case Scheme::Plain:
                    if (d.stagesOnly == 0) {
                        d.launchIntervals(0, f.intervals, grid, block, false);
                        break;
                    }
                    for (int m = 0; m < f.intervals; ++m) {
                        const RayBuffers rays = d.rayBuffers();
                        const float* current = m % 2 == 0 ? d.bufferA.data : d.bufferB.data;
                        float* next = m % 2 == 0 ? d.bufferB.data : d.bufferA.data;
                        const int2* windows = d.tileWindows.data;
                        if (d.stagesOnly == 1)
                            stageIntervalKernel<1>
                                <<<grid, block, 0, d.stream>>>(m, rays, current, next, windows);
                        else if (d.stagesOnly == 2)
                            stageIntervalKernel<2>
                                <<<grid, block, 0, d.stream>>>(m, rays, current, next, windows);
                        else
                            stageIntervalKernel<3>
                                <<<grid, block, 0, d.stream>>>(m, rays, current, next, windows);
                    }
                    break;
                case Scheme::Persistent:
                    ran = d.runPersistent(grid);
                    break;
                case Scheme::Resident:
                    ran = d.runResident(grid);
                    break;
                case Scheme::Batched:
                    d.computeBatchWindows(f, grid);
                    ran = d.runBatched(f);
                    break;
            }
            if (!ran) {
                d.runGraph(f.width, f.height, f.intervals, grid, block, d.framePaged);
                lastScheme_ = Scheme::Graph;
                return d.bufferAfter(f.intervals);
            }
            return d.lastBuffer;  // runBatched sets its own
        });
}

}  // namespace gpu
}  // namespace penumbra::render
