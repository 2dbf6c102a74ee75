// The CUDA backend of the directional-occlusion ray caster. The per-ray arithmetic is the shared
// code of RayMath.h (the CPU backend runs the same functions); what differs is where the data
// lives: the volume in a 3D texture with hardware trilinear filtering, the transfer table in a 1D
// texture, the ray state and the ping-pong occlusion buffers in device memory.
#include <cooperative_groups.h>
#include <cuda_runtime.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <string>

#include "penumbra/render/CudaRenderer.h"
#include "penumbra/render/OcclusionBatch.h"
#include "penumbra/render/RayMath.h"

namespace penumbra::render {
namespace {

namespace cg = cooperative_groups;

void check(cudaError_t status, const char* what) {
    if (status != cudaSuccess)
        throw RenderError(std::string("CUDA error ") + cudaGetErrorName(status) + " (" +
                          cudaGetErrorString(status) + ") in " + what);
}

#define PENUMBRA_CUDA(call) check((call), #call)

constexpr int kBlockX = 16, kBlockY = 8;
// Graphs are captured for a number of intervals rounded up to this, so that small changes of the
// camera distance reuse the graph; the extra nodes return at once.
constexpr int kIntervalPadding = 32;

struct DeviceFrame {
    FrameConstants f;
    cudaTextureObject_t volume;
    cudaTextureObject_t table;
    int raySummaries;  // the interval kernels read the rays' summaries (else: set-up every time)
};

// One frame's constants, read by every thread (constant-cache broadcast). Frames of different
// renderer instances are serialised by a mutex (see renderInternal).
__constant__ DeviceFrame c_frame;
std::mutex g_frameMutex;

struct TextureTable {
    cudaTextureObject_t texture;
    __device__ Float4 operator[](int i) const {
        const float4 v = tex1Dfetch<float4>(texture, i);
        return {v.x, v.y, v.z, v.w};
    }
};

// Hardware trilinear filtering; voxel centres are at integer voxel coordinates, texel centres at
// +0.5 in unnormalised texture coordinates. Weights are 8-bit fixed point (CUDA Programming
// Guide, "Linear Filtering"), the source of the difference from the CPU oracle.
__device__ __forceinline__ float sampleVolume(Float3 u) {
    return tex3D<float>(c_frame.volume, u.x + 0.5f, u.y + 0.5f, u.z + 0.5f);
}

__device__ __forceinline__ Float4 classifySample(float value) {
    const FrameConstants& f = c_frame.f;
    return classify(TextureTable{c_frame.table}, f.tfCount, value * f.tfScale + f.tfOffset);
}

struct RayBuffers {
    int4* summary;          // RaySummary: first and last active interval, eye z (float bits)
    float4* accum;          // premultiplied colour, alpha
    float* transmittance;   // naive scheme: Π(1 − α) so far in the current interval
    float* surfaceT;        // ray parameter of the nearest horizon surface (kNoSurface: none)
    float4* surfaceColour;  // its shaded colour
};

// The pixel's ray, stopped at its horizon surface (from surfaceKernel) when the scene has any.
__device__ __forceinline__ RaySetup pixelRay(const RayBuffers& rays, int x, int y, int i) {
    const FrameConstants& f = c_frame.f;
    return setupRay(f, x, y, f.surfaceCount ? rays.surfaceT[i] : kNoSurface);
}

// The opaque sample a ray stops at: a horizon surface's colour, or a slice plane's volume value
// through the transfer table. Returns the factor (0) for the ray's transmittance.
__device__ __forceinline__ float compositeHit(RayAccumulator& acc, const RaySetup& ray,
                                              const RayBuffers& rays, int i, float visibility) {
    const FrameConstants& f = c_frame.f;
    if (ray.hitSurface) {
        const float4 c = rays.surfaceColour[i];
        return compositeSurface(acc, {c.x, c.y, c.z}, f.ambient, visibility);
    }
    const float value = sampleVolume(positionAtStep(ray, ray.hitStep));
    return compositePlane(acc, TextureTable{c_frame.table}, f.tfCount,
                          value * f.tfScale + f.tfOffset, f.ambient, visibility);
}

// The nearest horizon surface per pixel, once per frame (the interval kernels re-derive the ray
// from it, like the set-up kernel does).
__global__ void surfaceKernel(SurfaceSet set, RayBuffers rays) {
    const FrameConstants& f = c_frame.f;
    const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
    if (x >= f.width || y >= f.height) return;
    const int i = y * f.width + x;
    const SurfaceHit hit = intersectSurfaces(f, set, x, y);
    rays.surfaceT[i] = hit.t;
    rays.surfaceColour[i] = make_float4(hit.colour.x, hit.colour.y, hit.colour.z, 0.0f);
}

__device__ __forceinline__ RayAccumulator toAccumulator(float4 v) {
    return accumulatorFrom({v.x, v.y, v.z, v.w}, c_frame.f.earlyTermination);
}

__device__ __forceinline__ RayAccumulator loadAccumulator(const float4* accum, int i) {
    return toAccumulator(accum[i]);
}

__device__ __forceinline__ unsigned long long warpSum(unsigned long long v) {
    for (int offset = 16; offset > 0; offset >>= 1) v += __shfl_down_sync(0xffffffffu, v, offset);
    return v;
}

__device__ __forceinline__ void countSamples(unsigned long long* counter,
                                             unsigned long long samples) {
    samples = warpSum(samples);
    if ((threadIdx.x + threadIdx.y * blockDim.x) % 32 == 0 && samples) atomicAdd(counter, samples);
}

// Ray setup for every pixel; resets accumulation and both occlusion buffers (V ≡ 1), and records
// each tile's (thread block's) first and last active interval for the occlusion windows.
__global__ void setupKernel(RayBuffers rays, float* bufferA, float* bufferB,
                            unsigned long long* samples, int2* tileActivity) {
    const FrameConstants& f = c_frame.f;
    const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
    unsigned long long count = 0;
    int firstActive = 0x7fffffff, lastActive = -0x7fffffff;
    if (x < f.width && y < f.height) {
        const int i = y * f.width + x;
        const RaySetup r = pixelRay(rays, x, y, i);
        const RaySummary s = summariseRay(f, r);
        rays.summary[i] =
            make_int4(s.first, s.last, __float_as_int(s.zEye0), __float_as_int(s.zEyeStep));
        rays.accum[i] = make_float4(0.0f, 0.0f, 0.0f, 0.0f);
        bufferA[i] = 1.0f;
        bufferB[i] = 1.0f;  // entries outside the windows are never written: both must start at 1
        const int first = max(r.kBegin, f.kFirst), last = min(r.kEnd, f.kLast);
        if (first <= last) count = static_cast<unsigned long long>(last - first + 1);
        firstActive = s.first;
        lastActive = s.last;
    }
    countSamples(samples, count);
    // Block-wide min/max through the warps, then shared memory.
    for (int offset = 16; offset > 0; offset >>= 1) {
        firstActive = min(firstActive, __shfl_down_sync(0xffffffffu, firstActive, offset));
        lastActive = max(lastActive, __shfl_down_sync(0xffffffffu, lastActive, offset));
    }
    __shared__ int warpFirst[32], warpLast[32];
    const int thread = threadIdx.y * blockDim.x + threadIdx.x, warp = thread / 32,
              lane = thread % 32;
    if (lane == 0) warpFirst[warp] = firstActive, warpLast[warp] = lastActive;
    __syncthreads();
    if (thread == 0) {
        const int warps = (blockDim.x * blockDim.y + 31) / 32;
        int a = 0x7fffffff, b = -0x7fffffff;
        for (int w = 0; w < warps; ++w) a = min(a, warpFirst[w]), b = max(b, warpLast[w]);
        tileActivity[blockIdx.y * gridDim.x + blockIdx.x] = make_int2(a, b);
    }
}

// What the shared per-pixel code (OcclusionBatch.h) needs from the device: the pixel's ray,
// classified volume samples through the textures, and the opaque plane or surface hit.
struct DeviceRayOps {
    RayBuffers rays;
    __device__ __forceinline__ RaySetup ray(int x, int y) const {
        // Where the ray has a sample in the interval: recomputing it (≈ 100 instructions) rather
        // than loading 48 bytes of set-up, bit for bit the set-up kernel's values (same function,
        // same inputs).
        return pixelRay(rays, x, y, y * c_frame.f.width + x);
    }
    // Elsewhere (most pixel-intervals) the 16-byte summary the set-up kernel stored is enough.
    __device__ __forceinline__ bool summary(int x, int y, RaySummary& s) const {
        if (!c_frame.raySummaries) return false;
        const int4 v = __ldg(&rays.summary[y * c_frame.f.width + x]);
        s = {v.x, v.y, __int_as_float(v.z), __int_as_float(v.w)};
        return true;
    }
    __device__ __forceinline__ Float4 sample(const RaySetup& ray, int k) const {
        return classifySample(sampleVolume(samplePosition(ray, k)));
    }
    __device__ __forceinline__ float hit(RayAccumulator& acc, const RaySetup& ray, int x, int y,
                                         float visibility) const {
        return compositeHit(acc, ray, rays, y * c_frame.f.width + x, visibility);
    }
};

// One occlusion interval m for pixel (x, y): march the interval's samples with V = current[pixel],
// then next[pixel] = mean of the 8 taps of current · Π(1 − α).
// The ray's accumulator lives at `accumSlot`: rays.accum in global memory, or (Resident scheme)
// shared memory; the arithmetic is the same either way.
__device__ __forceinline__ void intervalPixel(int m, int x, int y, const RayBuffers& rays,
                                              const float* __restrict__ current,
                                              float* __restrict__ next, float4* accumSlot) {
    const FrameConstants& f = c_frame.f;
    next[y * f.width + x] = occlusionIntervalPixel(f, DeviceRayOps{rays}, m, x, y,
                                                   ImageBuffer{current, f.width}, accumSlot);
}

// Interval m for every pixel, one thread per pixel, one block per tile. The kernel boundary is the
// barrier.
__global__ void intervalKernel(int m, RayBuffers rays, const float* __restrict__ current,
                               float* __restrict__ next, const int2* __restrict__ tileWindows) {
    const FrameConstants& f = c_frame.f;
    if (m >= f.intervals) return;  // padding node of a reused graph
    // The whole tile skips the interval when its buffer entries are still exactly 1 (the
    // occlusion front has not reached it) or no longer read (docs/renderer.md): same result.
    const int2 window = tileWindows[blockIdx.y * gridDim.x + blockIdx.x];
    if (m + 1 < window.x || m > window.y) return;
    const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
    if (x >= f.width || y >= f.height) return;
    intervalPixel(m, x, y, rays, current, next, &rays.accum[y * f.width + x]);
}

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
            if (m + 1 < window.x || m > window.y) continue;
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
            if (m + 1 < window.x || m > window.y) continue;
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
    batchKernel(int batch, int levels, int reach, RayBuffers rays, const float* __restrict__ from,
                float* __restrict__ to, const int2* __restrict__ batchWindows,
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
    if (!occlusionBatch(f, team, DeviceRayOps{rays}, tile, m0, count, reach, quiet, from, to,
                        window0, window1, accumulators))
        return;  // all ones, nothing sampled: the accumulators are unchanged
    // Same thread ↔ pixel mapping as the batch's last level: no barrier needed.
    team.forEach(rectArea(tile), [&](int i) {
        rays.accum[(tile.y0 + i / tileWidth) * f.width + tile.x0 + i % tileWidth] = accumulators[i];
    });
}

// Emission-absorption: no barrier is needed, each ray marches to its end (or termination).
__global__ void emissionAbsorptionKernel(RayBuffers rays, unsigned long long* samples) {
    const FrameConstants& f = c_frame.f;
    const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
    unsigned long long count = 0;
    if (x < f.width && y < f.height) {
        const int i = y * f.width + x;
        const RaySetup ray = pixelRay(rays, x, y, i);
        RayAccumulator acc;
        for (int k = ray.kBegin; k <= ray.kEnd && !acc.terminated; ++k) {
            const Float4 s = classifySample(sampleVolume(samplePosition(ray, k)));
            composite(acc, s, f.ambient, 1.0f, f.earlyTermination);
            ++count;
        }
        if (ray.kHit != kNoHit) compositeHit(acc, ray, rays, i, 1.0f);
        rays.accum[i] = make_float4(acc.r, acc.g, acc.b, acc.a);
    }
    countSamples(samples, count);
}

// The naive scheme (benchmark peer): one launch per sample step, the ray set up again from the
// pixel in every launch, the interval's transmittance kept in memory, no graph.
__global__ void naiveStepKernel(int m, int k, RayBuffers rays, const float* __restrict__ current,
                                float* __restrict__ next, bool lastOfInterval) {
    const FrameConstants& f = c_frame.f;
    const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
    if (x >= f.width || y >= f.height) return;
    const int i = y * f.width + x;
    const RaySetup ray = pixelRay(rays, x, y, i);
    const int kA = f.kFirst + m * f.occlusionInterval;
    float transmittance = k == kA ? 1.0f : rays.transmittance[i];
    if (k >= ray.kBegin && k <= ray.kEnd) {
        RayAccumulator acc = loadAccumulator(rays.accum, i);
        const Float4 s = classifySample(sampleVolume(samplePosition(ray, k)));
        composite(acc, s, f.ambient, current[i], f.earlyTermination);
        rays.accum[i] = make_float4(acc.r, acc.g, acc.b, acc.a);
        transmittance *= 1.0f - s.w;
    } else if (k == ray.kHit) {
        RayAccumulator acc = loadAccumulator(rays.accum, i);
        transmittance *= compositeHit(acc, ray, rays, i, current[i]);
        rays.accum[i] = make_float4(acc.r, acc.g, acc.b, acc.a);
    }
    if (lastOfInterval) {
        const float zEye = eyeDepthAtStep(ray.zEye0, ray.zEyeStep, intervalLastStep(f, m));
        next[i] = occlusionUpdate(f, current, x, y, zEye, transmittance);
    } else {
        rays.transmittance[i] = transmittance;
    }
}

__device__ __forceinline__ unsigned char toByteDevice(float v) {
    return static_cast<unsigned char>(clampf(v, 0.0f, 1.0f) * 255.0f + 0.5f);
}

// Final image: the float accumulation and/or 8-bit RGBA composited over the background.
__global__ void resolveKernel(const float4* accum, float4* image, uchar4* rgba, size_t pitch,
                              float3 background) {
    const FrameConstants& f = c_frame.f;
    const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
    if (x >= f.width || y >= f.height) return;
    const float4 p = accum[y * f.width + x];
    if (image) image[y * f.width + x] = p;
    if (rgba) {
        const float rest = 1.0f - p.w;
        uchar4* row = reinterpret_cast<uchar4*>(reinterpret_cast<char*>(rgba) + y * pitch);
        row[x] = make_uchar4(toByteDevice(p.x + rest * background.x),
                             toByteDevice(p.y + rest * background.y),
                             toByteDevice(p.z + rest * background.z), 255);
    }
}

template <typename T>
struct DeviceArray {
    T* data = nullptr;
    std::size_t count = 0;
    ~DeviceArray() { release(); }
    void release() {
        if (data) cudaFree(data);
        data = nullptr;
        count = 0;
    }
    void ensure(std::size_t n, const char* what) {
        if (count >= n) return;
        release();
        check(cudaMalloc(&data, n * sizeof(T)), what);
        count = n;
    }
};

}  // namespace

bool cudaDeviceUsable(std::string* detail) {
    int count = 0;
    const cudaError_t status = cudaGetDeviceCount(&count);
    if (status != cudaSuccess || count == 0) {
        if (detail)
            *detail = status == cudaSuccess
                          ? "no CUDA device"
                          : std::string("no CUDA device (") + cudaGetErrorString(status) + ")";
        cudaGetLastError();  // clear the sticky-free error
        return false;
    }
    cudaDeviceProp props{};
    if (cudaGetDeviceProperties(&props, 0) != cudaSuccess) {
        if (detail) *detail = "CUDA device 0 cannot be queried";
        return false;
    }
    if (detail)
        *detail = std::string(props.name) + ", " + std::to_string(props.totalGlobalMem >> 20) +
                  " MiB, compute capability " + std::to_string(props.major) + "." +
                  std::to_string(props.minor);
    return true;
}

std::string cudaRuntimeDescription() {
    int runtime = 0, driver = 0;
    cudaRuntimeGetVersion(&runtime);
    const bool hasDriver = cudaDriverGetVersion(&driver) == cudaSuccess && driver > 0;
    cudaGetLastError();
    auto version = [](int v) {
        return std::to_string(v / 1000) + "." + std::to_string(v % 1000 / 10);
    };
    return "CUDA runtime " + version(runtime) + ", driver " +
           (hasDriver ? version(driver) : std::string("none"));
}

struct CudaRenderer::Impl {
    int device = 0;
    std::string deviceName;
    cudaStream_t stream = nullptr;
    cudaEvent_t start = nullptr, stop = nullptr;

    // Volume texture, cached by identity of the voxels.
    cudaArray_t volumeArray = nullptr;
    cudaTextureObject_t volumeTexture = 0;
    const void* volumeVoxels = nullptr;
    glm::ivec3 volumeDims{0};
    VoxelFormat volumeFormat = VoxelFormat::UInt8;
    uint64_t volumeRevision = ~0ull;

    DeviceArray<float4> table;
    cudaTextureObject_t tableTexture = 0;
    int tableCapacity = 0;

    DeviceArray<float4> accum, image, surfaceColour;
    DeviceArray<int4> summary;
    DeviceArray<float> transmittance, bufferA, bufferB, surfaceT;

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
    DeviceArray<int2> tileActivity, tileWindows, batchWindows, batchRegionActivity;
    std::vector<IntervalRange> hostActivity, batchWindowsHost, batchRegionHost;
    int lastIntervals = 0;
    const float* lastBuffer = nullptr;  // where the last DO frame's final occlusion buffer is
    int lastWidth = 0, lastHeight = 0;

    cudaGraphExec_t graph = nullptr;
    int graphWidth = 0, graphHeight = 0, graphIntervals = 0;
    cudaGraphExec_t batchGraph = nullptr;
    int batchGraphWidth = 0, batchGraphHeight = 0, batchGraphBatches = 0, batchGraphLevels = 0,
        batchGraphReach = 0;
    bool batchSharedSet = false;
    int persistentBlocks = 0;
    int residentThreads = 0, residentSharedBytes = 0, residentBlocks = 0;
    std::size_t residentSharedLimit = 0;

    ~Impl() {
        if (graph) cudaGraphExecDestroy(graph);
        if (batchGraph) cudaGraphExecDestroy(batchGraph);
        if (tableTexture) cudaDestroyTextureObject(tableTexture);
        releaseVolume();
        if (start) cudaEventDestroy(start);
        if (stop) cudaEventDestroy(stop);
        if (stream) cudaStreamDestroy(stream);
    }

    void releaseVolume() {
        if (volumeTexture) cudaDestroyTextureObject(volumeTexture);
        if (volumeArray) cudaFreeArray(volumeArray);
        volumeTexture = 0;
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
        volumeVoxels = v.voxels;
        volumeDims = v.dims;
        volumeFormat = v.format;
        volumeRevision = v.revision;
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
        transmittance.ensure(n, "cudaMalloc (ray state)");
        surfaceT.ensure(n, "cudaMalloc (surface hits)");
        surfaceColour.ensure(n, "cudaMalloc (surface hits)");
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
        const int reach = tapReachPixels(f);
        const auto windows =
            tileOcclusionWindows(hostActivity, static_cast<int>(grid.x), static_cast<int>(grid.y),
                                 kBlockX, kBlockY, reach);
        PENUMBRA_CUDA(cudaMemcpyAsync(tileWindows.data, windows.data(), tiles * sizeof(int2),
                                      cudaMemcpyHostToDevice, stream));
        // The batched scheme's tiles are 4 × 4 of these.
        static_assert(BatchTiling::tileX % kBlockX == 0 && BatchTiling::tileY % kBlockY == 0);
        int coarseX = 0, coarseY = 0;
        const auto coarse = coarsenActivity(hostActivity, static_cast<int>(grid.x),
                                            static_cast<int>(grid.y), BatchTiling::tileX / kBlockX,
                                            BatchTiling::tileY / kBlockY, coarseX, coarseY);
        batchWindowsHost = tileOcclusionWindows(coarse, coarseX, coarseY, BatchTiling::tileX,
                                                BatchTiling::tileY, reach);
        batchWindows.ensure(batchWindowsHost.size(), "cudaMalloc (batch windows)");
        PENUMBRA_CUDA(cudaMemcpyAsync(batchWindows.data, batchWindowsHost.data(),
                                      batchWindowsHost.size() * sizeof(int2),
                                      cudaMemcpyHostToDevice, stream));
        // And the activity of each batch tile's window (the tile grown by the batch's margin).
        const int margin =
            reach * batchLevels(reach, BatchTiling::maxMargin, BatchTiling::maxLevels);
        batchRegionHost = grownTileActivity(
            hostActivity, static_cast<int>(grid.x), static_cast<int>(grid.y), kBlockX, kBlockY,
            BatchTiling::tileX, BatchTiling::tileY, margin, f.width, f.height);
        batchRegionActivity.ensure(batchRegionHost.size(), "cudaMalloc (batch windows)");
        PENUMBRA_CUDA(cudaMemcpyAsync(batchRegionActivity.data, batchRegionHost.data(),
                                      batchRegionHost.size() * sizeof(int2), cudaMemcpyHostToDevice,
                                      stream));
        // The host vector must outlive the copy: wait for it (the frame's kernels follow anyway).
        PENUMBRA_CUDA(cudaStreamSynchronize(stream));
    }

    RayBuffers rayBuffers() const {
        return {summary.data, accum.data, transmittance.data, surfaceT.data, surfaceColour.data};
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

    void launchIntervals(int first, int count, dim3 grid, dim3 block) {
        const RayBuffers rays = rayBuffers();
        for (int m = first; m < first + count; ++m) {
            const float* current = (m % 2 == 0) ? bufferA.data : bufferB.data;
            float* next = (m % 2 == 0) ? bufferB.data : bufferA.data;
            intervalKernel<<<grid, block, 0, stream>>>(m, rays, current, next, tileWindows.data);
        }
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
        if (reach > BatchTiling::maxMargin) return false;
        const int levels = batchLevels(reach, BatchTiling::maxMargin, BatchTiling::maxLevels);
        const int batches = (f.intervals + levels - 1) / levels;
        const int padded = (batches + 7) / 8 * 8;
        if (!batchSharedSet) {
            PENUMBRA_CUDA(cudaFuncSetAttribute(batchKernel,
                                               cudaFuncAttributeMaxDynamicSharedMemorySize,
                                               static_cast<int>(kBatchSharedBytes)));
            batchSharedSet = true;
        }
        if (!batchGraph || batchGraphWidth != f.width || batchGraphHeight != f.height ||
            batchGraphBatches != padded || batchGraphLevels != levels || batchGraphReach != reach) {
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
                    b, levels, reach, rays, from, to, batchWindows.data, batchRegionActivity.data);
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
        }
        PENUMBRA_CUDA(cudaGraphLaunch(batchGraph, stream));
        // Batch b writes B when b is even, so the last one decides.
        lastBuffer =
            batches == 0 ? bufferA.data : ((batches - 1) % 2 == 0 ? bufferB.data : bufferA.data);
        return true;
    }

    void runGraph(int width, int height, int intervals, dim3 grid, dim3 block) {
        const int padded = (intervals + kIntervalPadding - 1) / kIntervalPadding * kIntervalPadding;
        if (!graph || graphWidth != width || graphHeight != height || graphIntervals != padded) {
            if (graph) cudaGraphExecDestroy(graph);
            graph = nullptr;
            cudaGraph_t captured = nullptr;
            PENUMBRA_CUDA(cudaStreamBeginCapture(stream, cudaStreamCaptureModeThreadLocal));
            launchIntervals(0, padded, grid, block);
            PENUMBRA_CUDA(cudaStreamEndCapture(stream, &captured));
            const cudaError_t status = cudaGraphInstantiate(&graph, captured, 0);
            cudaGraphDestroy(captured);
            check(status, "cudaGraphInstantiate");
            graphWidth = width;
            graphHeight = height;
            graphIntervals = padded;
        }
        PENUMBRA_CUDA(cudaGraphLaunch(graph, stream));
    }
};

CudaRenderer::CudaRenderer(Scheme scheme, int device)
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

CudaRenderer::~CudaRenderer() = default;

void CudaRenderer::setResidentSharedLimit(std::size_t bytes) {
    impl_->residentSharedLimit = bytes;
    impl_->residentBlocks = 0;  // sized again at the next Resident frame
}

std::string CudaRenderer::deviceName() const {
    return impl_->deviceName;
}

RenderStats CudaRenderer::render(const Scene& scene, Image& image) {
    if (image.width <= 0 || image.height <= 0)
        throw RenderError("render: resize the image before rendering");
    return renderInternal(scene, image.width, image.height, nullptr, 0, &image);
}

RenderStats CudaRenderer::renderToDevice(const Scene& scene, void* deviceRgba8, int width,
                                         int height, std::size_t pitch) {
    if (!deviceRgba8) throw RenderError("render: no device image to render into");
    return renderInternal(scene, width, height, deviceRgba8, pitch, nullptr);
}

RenderStats CudaRenderer::renderRgba8(const Scene& scene, int width, int height,
                                      std::vector<uint8_t>& out) {
    impl_->rgba.ensure(static_cast<std::size_t>(width) * height, "cudaMalloc (RGBA image)");
    RenderStats stats = renderInternal(scene, width, height, impl_->rgba.data,
                                       static_cast<std::size_t>(width) * 4, nullptr);
    out.resize(static_cast<std::size_t>(width) * height * 4);
    PENUMBRA_CUDA(cudaMemcpy(out.data(), impl_->rgba.data, out.size(), cudaMemcpyDeviceToHost));
    return stats;
}

std::vector<float> CudaRenderer::lastOcclusionBuffer() const {
    std::vector<float> out(static_cast<std::size_t>(impl_->lastWidth) * impl_->lastHeight);
    if (impl_->lastBuffer)
        check(cudaMemcpy(out.data(), impl_->lastBuffer, out.size() * sizeof(float),
                         cudaMemcpyDeviceToHost),
              "copying the occlusion buffer");
    return out;
}

RenderStats CudaRenderer::renderInternal(const Scene& scene, int width, int height, void* rgba8,
                                         std::size_t pitch, Image* image) {
    const auto wallStart = std::chrono::steady_clock::now();
    std::lock_guard lock(g_frameMutex);
    Impl& d = *impl_;
    PENUMBRA_CUDA(cudaSetDevice(d.device));
    PreparedFrame prepared = prepareFrame(scene, width, height);
    prepared.constants.occlusionStencil = occlusionStencil_ ? 1 : 0;
    d.ensureVolume(scene.volume, memoryLimit_);
    d.ensureImage(width, height);
    if (image) d.image.ensure(static_cast<std::size_t>(width) * height, "cudaMalloc (float image)");
    d.uploadTable(prepared.table);
    DeviceFrame frame{prepared.constants, d.volumeTexture, d.tableTexture, raySummaries_ ? 1 : 0};
    const FrameConstants& f = prepared.constants;
    const dim3 block(kBlockX, kBlockY);
    const dim3 grid((width + kBlockX - 1) / kBlockX, (height + kBlockY - 1) / kBlockY);

    PENUMBRA_CUDA(cudaEventRecord(d.start, d.stream));
    PENUMBRA_CUDA(cudaMemcpyToSymbolAsync(c_frame, &frame, sizeof frame, 0, cudaMemcpyHostToDevice,
                                          d.stream));
    PENUMBRA_CUDA(cudaMemsetAsync(d.sampleCounter.data, 0, sizeof(unsigned long long), d.stream));
    RenderStats stats;
    stats.backend = name();
    stats.width = width;
    stats.height = height;
    const RayBuffers rays = d.rayBuffers();
    if (f.surfaceCount > 0) {
        surfaceKernel<<<grid, block, 0, d.stream>>>(d.uploadSurfaces(scene), rays);
        PENUMBRA_CUDA(cudaGetLastError());
    }
    if (!f.directionalOcclusion) {
        emissionAbsorptionKernel<<<grid, block, 0, d.stream>>>(rays, d.sampleCounter.data);
        PENUMBRA_CUDA(cudaGetLastError());
        d.lastIntervals = 0;
        d.lastBuffer = d.bufferA.data;
    } else {
        setupKernel<<<grid, block, 0, d.stream>>>(rays, d.bufferA.data, d.bufferB.data,
                                                  d.sampleCounter.data, d.tileActivity.data);
        PENUMBRA_CUDA(cudaGetLastError());
        if (scheme_ != Scheme::Naive) d.computeTileWindows(f, grid);
        // Interval m writes B when m is even, so the last (m = intervals − 1) decides (the
        // batched scheme sets its own).
        d.lastBuffer = f.intervals == 0
                           ? d.bufferA.data
                           : ((f.intervals - 1) % 2 == 0 ? d.bufferB.data : d.bufferA.data);
        lastScheme_ = scheme_;
        auto fallBack = [&] {
            d.runGraph(width, height, f.intervals, grid, block);
            lastScheme_ = Scheme::Graph;
        };
        switch (scheme_) {
            case Scheme::Graph:
                d.runGraph(width, height, f.intervals, grid, block);
                break;
            case Scheme::Persistent:
                if (!d.runPersistent(grid)) fallBack();
                break;
            case Scheme::Resident:
                if (!d.runResident(grid)) fallBack();
                break;
            case Scheme::Batched:
                if (!d.runBatched(f)) fallBack();
                break;
            case Scheme::Plain:
                d.launchIntervals(0, f.intervals, grid, block);
                break;
            case Scheme::Naive:
                for (int m = 0; m < f.intervals; ++m) {
                    const float* current = (m % 2 == 0) ? d.bufferA.data : d.bufferB.data;
                    float* next = (m % 2 == 0) ? d.bufferB.data : d.bufferA.data;
                    const int kA = f.kFirst + m * f.occlusionInterval;
                    const int kB = intervalLastStep(f, m);
                    for (int k = kA; k <= kB; ++k)
                        naiveStepKernel<<<grid, block, 0, d.stream>>>(m, k, rays, current, next,
                                                                      k == kB);
                }
                break;
        }
        PENUMBRA_CUDA(cudaGetLastError());
        d.lastIntervals = f.intervals;
        d.lastWidth = width;
        d.lastHeight = height;
        stats.intervals = f.intervals;
    }
    const glm::vec3 bg = scene.params.background;
    resolveKernel<<<grid, block, 0, d.stream>>>(d.accum.data, image ? d.image.data : nullptr,
                                                static_cast<uchar4*>(rgba8), pitch,
                                                make_float3(bg.r, bg.g, bg.b));
    PENUMBRA_CUDA(cudaGetLastError());
    PENUMBRA_CUDA(cudaEventRecord(d.stop, d.stream));
    unsigned long long samples = 0;
    PENUMBRA_CUDA(cudaMemcpyAsync(&samples, d.sampleCounter.data, sizeof samples,
                                  cudaMemcpyDeviceToHost, d.stream));
    if (image)
        PENUMBRA_CUDA(cudaMemcpyAsync(image->pixels.data(), d.image.data,
                                      static_cast<std::size_t>(width) * height * sizeof(float4),
                                      cudaMemcpyDeviceToHost, d.stream));
    PENUMBRA_CUDA(cudaStreamSynchronize(d.stream));
    float gpuMs = 0.0f;
    PENUMBRA_CUDA(cudaEventElapsedTime(&gpuMs, d.start, d.stop));
    lastGpuMs_ = gpuMs;
    stats.samples = samples;
    stats.milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wallStart)
            .count();
    return stats;
}

std::unique_ptr<Renderer> createCudaRenderer() {
    return std::make_unique<CudaRenderer>();
}

}  // namespace penumbra::render
