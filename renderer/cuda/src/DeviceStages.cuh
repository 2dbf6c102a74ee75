#pragma once

// The stages of a directional-occlusion frame on the device, shared by the product renderer
// (CudaRenderer.cu: the graph schedule) and the schedule peers of the benchmark (tests/gpu): the
// frame's constants, the volume and transfer-table lookups, ray set-up, the per-pixel occlusion
// interval, emission-absorption and the resolve to RGBA. The per-ray arithmetic is RayMath.h's,
// which the CPU backend runs too. Each translation unit that includes this gets its own
// __constant__ frame and its own kernels (no relocatable device code is needed).
#include <cuda_runtime.h>

#include <mutex>
#include <string>

#include "penumbra/render/CudaRenderer.h"
#include "penumbra/render/OcclusionBatch.h"
#include "penumbra/render/PagedVolume.h"
#include "penumbra/render/RayMath.h"

namespace penumbra::render {
namespace {

void check(cudaError_t status, const char* what) {
    if (status != cudaSuccess)
        throw RenderError(std::string("CUDA error ") + cudaGetErrorName(status) + " (" +
                          cudaGetErrorString(status) + ") in " + what);
}

#define PENUMBRA_CUDA(call) check((call), #call)

constexpr int kBlockX = IntervalTiling::tileX, kBlockY = IntervalTiling::tileY;
// Graphs are captured for a number of intervals rounded up to this, so that small changes of the
// camera distance reuse the graph; the extra nodes return at once.
constexpr int kIntervalPadding = 32;

// A streamed volume's device pool (PagedVolume.h): the page table, the slots, and the flags the
// rays leave per brick.
struct PagesOnDevice {
    const int32_t* table;
    const void* pool;
    uint8_t* flags;
    int slotVoxels;  // brickSize³
    int codes;       // 1: uint8 codes (read as code / 255), 0: float32
};

struct FrameOnDevice {
    FrameConstants f;
    cudaTextureObject_t volume;
    cudaTextureObject_t volumePoint;  // unfiltered, for sampleVolumeExact
    cudaTextureObject_t table;
    int raySummaries;  // the interval kernels read the rays' summaries (else: set-up every time)
    int paged;         // the volume is streamed: sampled from `pages` (else from the textures)
    PagesOnDevice pages;
    PagedLayout layout;
};

// One frame's constants, read by every thread (constant-cache broadcast). Frames of different
// renderer instances are serialised by a mutex (see renderInternal).
__constant__ FrameOnDevice c_frame;
std::mutex g_frameMutex;

struct TextureTable {
    cudaTextureObject_t texture;
    int base = 0;  // first entry (the slice planes' colours follow the transfer entries)
    __device__ Float4 operator[](int i) const {
        const float4 v = tex1Dfetch<float4>(texture, base + i);
        return {v.x, v.y, v.z, v.w};
    }
};

// Hardware trilinear filtering; voxel centres are at integer voxel coordinates, texel centres at
// +0.5 in unnormalised texture coordinates. Weights are 8-bit fixed point (CUDA Programming
// Guide, "Linear Filtering"), the source of the difference from the CPU oracle.
__device__ __forceinline__ float sampleVolume(Float3 u) {
    return tex3D<float>(c_frame.volume, u.x + 0.5f, u.y + 0.5f, u.z + 0.5f);
}

// Trilinear interpolation with full-precision weights from the 8 unfiltered corners, in the CPU
// oracle's order (VolumeSampler): for the slice planes, whose colour map spans only the display
// clip, so that the 8-bit weights of sampleVolume would show (up to 0.07 of a channel on a GPU).
__device__ __forceinline__ float sampleVolumeExact(Float3 u) {
    const FrameConstants& f = c_frame.f;
    const float x = clampf(u.x, 0.0f, static_cast<float>(f.dims[0] - 1));
    const float y = clampf(u.y, 0.0f, static_cast<float>(f.dims[1] - 1));
    const float z = clampf(u.z, 0.0f, static_cast<float>(f.dims[2] - 1));
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y), z0 = static_cast<int>(z);
    const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0),
                fz = z - static_cast<float>(z0);
    // Point fetches at texel centres; clamp addressing repeats the last voxel, like the CPU's dx =
    // 0.
    auto at = [](int i, int j, int k) {
        return tex3D<float>(c_frame.volumePoint, i + 0.5f, j + 0.5f, k + 0.5f);
    };
    const float c00 = lerp(at(x0, y0, z0), at(x0 + 1, y0, z0), fx);
    const float c10 = lerp(at(x0, y0 + 1, z0), at(x0 + 1, y0 + 1, z0), fx);
    const float c01 = lerp(at(x0, y0, z0 + 1), at(x0 + 1, y0, z0 + 1), fx);
    const float c11 = lerp(at(x0, y0 + 1, z0 + 1), at(x0 + 1, y0 + 1, z0 + 1), fx);
    return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
}

__device__ __forceinline__ Float4 classifySample(float value) {
    const FrameConstants& f = c_frame.f;
    return classify(TextureTable{c_frame.table}, f.tfCount, value * f.tfScale + f.tfOffset);
}

struct RayBuffers {
    int4* summary;          // RaySummary: first and last active interval, eye z (float bits)
    float4* accum;          // premultiplied colour, alpha
    float* surfaceT;        // ray parameter of the nearest horizon surface (kNoSurface: none)
    float4* surfaceColour;  // its shaded colour
    float2* footprint;      // streamed volumes: the ray's FootprintLine (at, perStep)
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
        return compositeSurface(acc, {c.x, c.y, c.z}, f.ambient, visibility, f.surfaceReveal);
    }
    const float value = sampleVolumeExact(positionAtStep(ray, ray.hitStep));
    return compositePlane(acc, TextureTable{c_frame.table, f.planeTableOffset}, f.tfCount,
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
        if (c_frame.paged) {
            const FootprintLine line = rayFootprint(f, x, y, r);
            rays.footprint[i] = make_float2(line.at, line.perStep);
        }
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

// The pool of a streamed volume as PagedVolume.h reads it. The flags are plain stores: every
// thread that writes one writes the same value (the page table does not change in a frame).
struct DevicePages {
    __device__ __forceinline__ int32_t slot(int page) const {
        return __ldg(c_frame.pages.table + page);
    }
    __device__ __forceinline__ float voxel(int32_t slot, int offset) const {
        const std::size_t i = static_cast<std::size_t>(slot) * c_frame.pages.slotVoxels + offset;
        if (c_frame.pages.codes)
            return static_cast<float>(
                       __ldg(static_cast<const unsigned char*>(c_frame.pages.pool) + i)) *
                   (1.0f / 255.0f);
        return __ldg(static_cast<const float*>(c_frame.pages.pool) + i);
    }
    __device__ __forceinline__ void used(int page) const {
        if (c_frame.pages.flags[page] != kBrickUsed) c_frame.pages.flags[page] = kBrickUsed;
    }
    __device__ __forceinline__ void wanted(int page) const {
        if (c_frame.pages.flags[page] != kBrickWanted) c_frame.pages.flags[page] = kBrickWanted;
    }
};

// A streamed volume's value at u, from the level the ray's footprint at step k asks for (or a
// coarser one where the pool lacks it), exactly as the CPU's BrickedSampler computes it.
__device__ __forceinline__ float pagedValue(FootprintLine footprint, Float3 u, float k,
                                            unsigned& coarser) {
    const PagedLayout& l = c_frame.layout;
    const int level =
        levelForFootprint(footprint.at + footprint.perStep * k, l.levelOfDetail != 0, l.levels - 1);
    return pagedSample(l, DevicePages{}, u, level, coarser);
}

// A pixel's ray on a streamed volume: with its footprint, which sets each sample's level.
struct PagedRay : RaySetup {
    FootprintLine footprint;
};

// DeviceRayOps for a streamed volume: samples from the pool, the footprint from the set-up
// kernel.
struct PagedRayOps {
    RayBuffers rays;
    __device__ __forceinline__ PagedRay ray(int x, int y) const {
        const int i = y * c_frame.f.width + x;
        PagedRay r;
        static_cast<RaySetup&>(r) = pixelRay(rays, x, y, i);
        const float2 line = rays.footprint[i];
        r.footprint = {line.x, line.y};
        return r;
    }
    __device__ __forceinline__ bool summary(int x, int y, RaySummary& s) const {
        return DeviceRayOps{rays}.summary(x, y, s);
    }
    __device__ __forceinline__ Float4 sample(const PagedRay& ray, int k) const {
        unsigned coarser = 0;
        return classifySample(
            pagedValue(ray.footprint, samplePosition(ray, k), static_cast<float>(k), coarser));
    }
    __device__ __forceinline__ float hit(RayAccumulator& acc, const PagedRay& ray, int x, int y,
                                         float visibility) const {
        const FrameConstants& f = c_frame.f;
        if (ray.hitSurface) return compositeHit(acc, ray, rays, y * f.width + x, visibility);
        unsigned coarser = 0;
        const float value =
            pagedValue(ray.footprint, positionAtStep(ray, ray.hitStep), ray.hitStep, coarser);
        return compositePlane(acc, TextureTable{c_frame.table, f.planeTableOffset}, f.tfCount,
                              value * f.tfScale + f.tfOffset, f.ambient, visibility);
    }
};

// One occlusion interval m for pixel (x, y): march the interval's samples with V = current[pixel],
// then next[pixel] = mean of the 8 taps of current · Π(1 − α).
// The ray's accumulator lives at `accumSlot`: rays.accum in global memory, or (Resident scheme)
// shared memory; the arithmetic is the same either way.
template <typename Ops = DeviceRayOps>
__device__ __forceinline__ void intervalPixel(int m, int x, int y, const RayBuffers& rays,
                                              const float* __restrict__ current,
                                              float* __restrict__ next, float4* accumSlot) {
    const FrameConstants& f = c_frame.f;
    next[y * f.width + x] =
        occlusionIntervalPixel(f, Ops{rays}, m, x, y, ImageBuffer{current, f.width}, accumSlot);
}

// Interval m for every pixel, one thread per pixel, one block per tile. The kernel boundary is the
// barrier. Ops: DeviceRayOps (the volume in textures) or PagedRayOps (streamed).
template <typename Ops>
__global__ void intervalKernel(int m, RayBuffers rays, const float* __restrict__ current,
                               float* __restrict__ next, const int2* __restrict__ tileWindows) {
    const FrameConstants& f = c_frame.f;
    if (m >= f.intervals) return;  // padding node of a reused graph
    // The whole tile skips the interval when its buffer entries are still exactly 1 (the
    // occlusion front has not reached it) or no longer read (docs/renderer.md): same result.
    const int2 window = tileWindows[blockIdx.y * gridDim.x + blockIdx.x];
    if (intervalSkips({window.x, window.y}, m)) return;
    const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
    if (x >= f.width || y >= f.height) return;
    intervalPixel<Ops>(m, x, y, rays, current, next, &rays.accum[y * f.width + x]);
}

// Emission-absorption: no barrier is needed, each ray marches to its end (or termination).
__global__ void emissionAbsorptionKernel(RayBuffers rays, unsigned long long* samples) {
    const FrameConstants& f = c_frame.f;
    const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
    unsigned long long count = 0;
    if (x < f.width && y < f.height) {
        const int i = y * f.width + x;
        RayAccumulator acc;
        if (c_frame.paged) {
            PagedRay ray;
            static_cast<RaySetup&>(ray) = pixelRay(rays, x, y, i);
            ray.footprint = rayFootprint(f, x, y, ray);
            const PagedRayOps ops{rays};
            for (int k = ray.kBegin; k <= ray.kEnd && !acc.terminated; ++k) {
                composite(acc, ops.sample(ray, k), f.ambient, 1.0f, f.earlyTermination);
                ++count;
            }
            if (ray.kHit != kNoHit) ops.hit(acc, ray, x, y, 1.0f);
        } else {
            const RaySetup ray = pixelRay(rays, x, y, i);
            for (int k = ray.kBegin; k <= ray.kEnd && !acc.terminated; ++k) {
                const Float4 s = classifySample(sampleVolume(samplePosition(ray, k)));
                composite(acc, s, f.ambient, 1.0f, f.earlyTermination);
                ++count;
            }
            if (ray.kHit != kNoHit) compositeHit(acc, ray, rays, i, 1.0f);
        }
        rays.accum[i] = make_float4(acc.r, acc.g, acc.b, acc.a);
    }
    countSamples(samples, count);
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
}  // namespace penumbra::render
