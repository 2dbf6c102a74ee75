#pragma once

// Occlusion intervals per pixel, and batches of them per tile with the occlusion buffer on chip:
// the schedule shared by the CUDA kernels and the host tests that check it against the CPU
// renderer.
//
// A batch runs L consecutive intervals m0 … m0 + L − 1 of one tile T without any barrier between
// tiles. B_{m+1}(p) reads B_m only within the taps' reach of p (tapReachPerSide on each side,
// bilinear footprint and edge clamping included), so B_{m0+L} on T follows from B_{m0} on T grown
// by L times that reach on each side: the tile loads that window, computes level h + 1 on T grown
// by (L − 1 − h) reaches from level h, and writes back only T. Every value is computed by the same
// per-pixel code as in the one-interval- per-launch schedule, so the image is the same bit for bit;
// the pixels of the margin only march their rays for their transmittance (their colour belongs to
// the tile that owns them).
#include <vector>

#include "penumbra/render/RayMath.h"

namespace penumbra::render {

PENUMBRA_HD PENUMBRA_FORCEINLINE int mini(int a, int b) {
    return a < b ? a : b;
}
PENUMBRA_HD PENUMBRA_FORCEINLINE int maxi(int a, int b) {
    return a > b ? a : b;
}

// The accumulator of a ray stored as (r, g, b, α): the CPU keeps a "terminated" flag, which is
// set exactly when this holds after a composite.
PENUMBRA_HD PENUMBRA_FORCEINLINE RayAccumulator accumulatorFrom(Float4 v, int earlyTermination) {
    RayAccumulator acc;
    acc.r = v.x;
    acc.g = v.y;
    acc.b = v.z;
    acc.a = v.w;
    acc.terminated = earlyTermination && v.w >= kTerminationAlpha;
    return acc;
}

// The first and last occlusion interval in which the ray has a sample or its plane/surface hit
// (first > last: none).
PENUMBRA_HD PENUMBRA_FORCEINLINE IntervalRange rayActivity(const FrameConstants& f,
                                                           const RaySetup& r) {
    int first = maxi(r.kBegin, f.kFirst), last = mini(r.kEnd, f.kLast);
    if (r.kHit != kNoHit) {  // the plane's step slot is activity too
        if (first > last) first = last = r.kHit;
        first = mini(first, r.kHit);
        last = maxi(last, r.kHit);
    }
    if (first > last) return {0x7fffffff, -0x7fffffff};
    return {(first - f.kFirst) / f.occlusionInterval, (last - f.kFirst) / f.occlusionInterval};
}

// What an interval without a sample needs from a pixel's ray: its activity (rayActivity) and its
// eye depth. The CUDA set-up kernel stores it per pixel (16 bytes, one load), so that the pixel-
// intervals without a sample (about 90 % of them on a whole-volume view) skip the ray set-up.
struct RaySummary {
    int first, last;  // rayActivity: no sample or plane hit in intervals outside [first, last]
    float zEye0, zEyeStep;
};

PENUMBRA_HD PENUMBRA_FORCEINLINE RaySummary summariseRay(const FrameConstants& f,
                                                         const RaySetup& r) {
    const IntervalRange activity = rayActivity(f, r);
    return {activity.first, activity.last, r.zEye0, r.zEyeStep};
}

// Eye-space z of the ray at step k (one expression for both paths of occlusionIntervalPixel, so
// that they give the same bits).
PENUMBRA_HD PENUMBRA_FORCEINLINE float eyeDepthAtStep(float zEye0, float zEyeStep, int k) {
    return zEye0 + zEyeStep * static_cast<float>(k);
}

// B_{m+1}(x, y) from B_m and the interval's transmittance.
template <typename Buffer>
PENUMBRA_HD PENUMBRA_FORCEINLINE float nextOcclusion(const FrameConstants& f, const Buffer& current,
                                                     int x, int y, float zEye, float transmittance,
                                                     int interiorReach) {
    if (interiorReach > 0 && interiorPixel(f, interiorReach, x, y))
        return interiorOcclusionUpdate(f, current, x, y, zEye, transmittance);
    return occlusionUpdate(f, current, x, y, zEye, transmittance);
}

// Occlusion interval m for pixel (x, y): with an accumulator, march the interval's samples with
// V = current(x, y) and composite them; without one (a batch's margin pixel), march them for the
// transmittance only. Returns B_{m+1}(x, y) = mean of the 8 taps of current · Π(1 − α).
// Ops supplies the ray of a pixel, classified samples and the plane/surface hit (see the CUDA
// backend and tests/gpu for the two implementations), and may supply the ray's summary
// (summary(x, y, s) returns true): outside the ray's activity the interval only updates the
// buffer, with transmittance 1, exactly as the full path would.
// Slot: Float4 or CUDA's float4 (aligned, so that it moves as one 16-byte access). With
// interiorReach > 0 (tapReachPixels), pixels whose taps land strictly inside the image take the
// clamp-free update, which gives the same value.
template <typename Ops, typename Buffer, typename Slot>
PENUMBRA_HD PENUMBRA_FORCEINLINE float occlusionIntervalPixel(const FrameConstants& f,
                                                              const Ops& ops, int m, int x, int y,
                                                              const Buffer& current,
                                                              Slot* accumulator,
                                                              int interiorReach = 0) {
    const int kLastOfInterval = intervalLastStep(f, m);
    RaySummary summary;
    if (ops.summary(x, y, summary) && (m < summary.first || m > summary.last))
        return nextOcclusion(f, current, x, y,
                             eyeDepthAtStep(summary.zEye0, summary.zEyeStep, kLastOfInterval), 1.0f,
                             interiorReach);
    const auto ray = ops.ray(x, y);  // a RaySetup, or one with more of the pixel's state
    const int kA = f.kFirst + m * f.occlusionInterval;
    const int first = maxi(kA, ray.kBegin), last = mini(mini(kLastOfInterval, f.kLast), ray.kEnd);
    float transmittance = 1.0f;
    const bool plane = ray.kHit >= kA && ray.kHit <= mini(kLastOfInterval, f.kLast);
    if (first <= last || plane) {
        if (accumulator) {
            const Slot stored = *accumulator;
            RayAccumulator acc =
                accumulatorFrom({stored.x, stored.y, stored.z, stored.w}, f.earlyTermination);
            const float visibility = current(x, y);
            for (int k = first; k <= last; ++k) {
                const Float4 s = ops.sample(ray, k);
                composite(acc, s, f.ambient, visibility, f.earlyTermination);
                transmittance *= 1.0f - s.w;
            }
            if (plane) transmittance *= ops.hit(acc, ray, x, y, visibility);
            *accumulator = Slot{acc.r, acc.g, acc.b, acc.a};
        } else {
            for (int k = first; k <= last; ++k) transmittance *= 1.0f - ops.sample(ray, k).w;
            if (plane) transmittance *= hitTransmittance(ray);  // what compositing it returns
        }
    }
    return nextOcclusion(f, current, x, y, eyeDepthAtStep(ray.zEye0, ray.zEyeStep, kLastOfInterval),
                         transmittance, interiorReach);
}

// Pixels [x0, x1) × [y0, y1).
struct PixelRect {
    int x0, y0, x1, y1;
};

PENUMBRA_HD PENUMBRA_FORCEINLINE int rectWidth(PixelRect r) {
    return r.x1 - r.x0;
}
PENUMBRA_HD PENUMBRA_FORCEINLINE int rectArea(PixelRect r) {
    return (r.x1 - r.x0) * (r.y1 - r.y0);
}
// r grown by `by` pixels on every side, clipped to the w × h image.
PENUMBRA_HD PENUMBRA_FORCEINLINE PixelRect growClipped(PixelRect r, int by, int w, int h) {
    return {maxi(r.x0 - by, 0), maxi(r.y0 - by, 0), mini(r.x1 + by, w), mini(r.y1 + by, h)};
}

// r grown by what n intervals of occlusion updates read beyond it, clipped to the w × h image: a
// pixel reads the cells up to reach.right to its left and reach.left to its right, reach.down
// above it and reach.up below it (TapReach counts the sides occlusion travels to, so a tilted
// light's batch grows its tile far only on the side its taps lie).
PENUMBRA_HD PENUMBRA_FORCEINLINE PixelRect growByReads(PixelRect r, TapReach reach, int n, int w,
                                                       int h) {
    return {maxi(r.x0 - n * reach.right, 0), maxi(r.y0 - n * reach.down, 0),
            mini(r.x1 + n * reach.left, w), mini(r.y1 + n * reach.up, h)};
}

// Pixel i of `outer` minus `inner` (inner ⊆ outer, both non-empty): the rows above inner, the
// rows below it, then the left and right parts of the rows beside it.
PENUMBRA_HD PENUMBRA_FORCEINLINE void marginPixel(PixelRect outer, PixelRect inner, int i, int& x,
                                                  int& y) {
    const int width = rectWidth(outer);
    const int above = (inner.y0 - outer.y0) * width;
    if (i < above) {
        x = outer.x0 + i % width;
        y = outer.y0 + i / width;
        return;
    }
    i -= above;
    const int below = (outer.y1 - inner.y1) * width;
    if (i < below) {
        x = outer.x0 + i % width;
        y = inner.y1 + i / width;
        return;
    }
    i -= below;
    const int left = inner.x0 - outer.x0, beside = left + (outer.x1 - inner.x1);
    const int row = i / beside, column = i % beside;
    y = inner.y0 + row;
    x = column < left ? outer.x0 + column : inner.x1 + (column - left);
}

// A window of the occlusion buffer, read in image coordinates.
struct WindowBuffer {
    const float* data;
    int x0, y0, stride;
    PENUMBRA_HD PENUMBRA_FORCEINLINE float operator()(int x, int y) const {
        return data[(y - y0) * stride + (x - x0)];
    }
};

// The CUDA renderer's schedule (the graph of interval kernels): one thread per pixel, one block
// per 16×8 tile, and a whole tile skips interval m when its occlusion window allows
// (intervalSkips). The host replay (renderer/cpu/tests/test_graph_schedule.cpp) runs the same.
struct IntervalTiling {
    static constexpr int tileX = 16, tileY = 8;
};

// Whether a tile may skip occlusion interval m, from its occlusion window (tileOcclusionWindows):
// before it, the entries it would write stay exactly 1 and it has no sample; after it, what it
// would write is never read.
PENUMBRA_HD PENUMBRA_FORCEINLINE bool intervalSkips(IntervalRange window, int m) {
    return m + 1 < window.first || m > window.last;
}

// The CUDA backend's batch tiles: 64×32 pixels, 512 threads, a margin of at most 8 pixels and
// at most 8 intervals per batch (what a block's 62 KiB of shared memory is sized for).
struct BatchTiling {
    static constexpr int tileX = 64, tileY = 32, threads = 512;
    static constexpr int maxMargin = 8, maxLevels = 8;
    static constexpr int windowPixels = (tileX + 2 * maxMargin) * (tileY + 2 * maxMargin);
};

// How many intervals one batch runs: L = ⌊maxMargin / R⌋ for the largest side R, at least 1 and
// at most maxLevels. The margins per side then only shrink the grown tile (growByReads) from the
// symmetric one. (More levels would fit where the sides differ, but each level adds its margin's
// pixels again: on the tilted benchmark view at Δb = 4, 3 levels instead of 2 read 4 % more
// pixels per interval; which trade is faster is the device's to say.)
PENUMBRA_HD PENUMBRA_FORCEINLINE int batchLevels(TapReach reach, int maxMargin, int maxLevels) {
    const int largest = maxi(maxi(reach.right, reach.left), maxi(reach.down, reach.up));
    return maxi(1, mini(maxLevels, maxMargin / maxi(largest, 1)));
}
// Whether a batch of one interval fits the window at all.
PENUMBRA_HD PENUMBRA_FORCEINLINE bool batchFits(TapReach reach, int maxMargin) {
    return reach.right + reach.left <= 2 * maxMargin && reach.down + reach.up <= 2 * maxMargin;
}

// Whether a tile may skip the batch [m0, m0 + levels) altogether, from its occlusion window
// (tileOcclusionWindows: B_j on the tile is exactly 1 for j < window.first, and no B_j with
// j > window.last is read for any sample). Before the window, its entries stay 1 and it has no
// sample; after it, what it would write is never used.
PENUMBRA_HD PENUMBRA_FORCEINLINE bool batchSkips(IntervalRange window, int m0, int levels) {
    return m0 + levels < window.first || m0 > window.last;
}

// One batch of `levels` intervals from m0 for tile `tile` (clipped to the image), run by the
// threads of `team` (forEach(n, body) spreads body(0 … n − 1) over them, sync() waits for all,
// all(v) waits for all and tells whether v held on every one).
// `from` holds B_{m0} and `to` receives B_{m0+levels} on the tile (w × h images); window0 and
// window1 are scratch for the grown tile, growByReads(tile, reach, levels) pixels each.
// interiorReach: tapReachPixels, for the clamp-free update of occlusionIntervalPixel. The tile's
// accumulators are accumulators[(y − tile.y0) · width + (x − tile.x0)].
// `quiet`: no ray of the grown tile has a sample or a plane hit in the batch (batchQuiet). Then,
// if B_{m0} is exactly 1 all over the grown tile, so is every level (the mean of eight ones is
// exactly one), and the batch only writes ones: returns false. Otherwise it runs: returns true.
template <typename Team, typename Ops, typename Slot>
PENUMBRA_HD bool occlusionBatch(const FrameConstants& f, const Team& team, const Ops& ops,
                                PixelRect tile, int m0, int levels, TapReach reach,
                                int interiorReach, bool quiet, const float* from, float* to,
                                float* window0, float* window1, Slot* accumulators) {
    const int w = f.width, h = f.height;
    const PixelRect window = growByReads(tile, reach, levels, w, h);
    const int stride = rectWidth(window), tileWidth = rectWidth(tile);
    const int tilePixels = rectArea(tile);
    bool ones = true;  // this thread's share of the window
    team.forEach(rectArea(window), [&](int i) {
        const float value = from[(window.y0 + i / stride) * w + window.x0 + i % stride];
        window0[i] = value;
        ones = ones && value == 1.0f;
    });
    if (team.all(quiet && ones)) {
        team.forEach(tilePixels, [&](int i) {
            to[(tile.y0 + i / tileWidth) * w + tile.x0 + i % tileWidth] = 1.0f;
        });
        return false;
    }
    for (int level = 0; level < levels; ++level) {
        const float* current = level % 2 == 0 ? window0 : window1;
        float* next = level % 2 == 0 ? window1 : window0;
        const WindowBuffer buffer{current, window.x0, window.y0, stride};
        const PixelRect outer = growByReads(tile, reach, levels - 1 - level, w, h);
        const int m = m0 + level;
        team.forEach(rectArea(outer), [&](int i) {
            int x, y;
            Slot* accumulator = nullptr;
            if (i < tilePixels) {
                x = tile.x0 + i % tileWidth;
                y = tile.y0 + i / tileWidth;
                accumulator = &accumulators[i];
            } else {
                marginPixel(outer, tile, i - tilePixels, x, y);
            }
            next[(y - window.y0) * stride + (x - window.x0)] =
                occlusionIntervalPixel(f, ops, m, x, y, buffer, accumulator, interiorReach);
        });
        team.sync();
    }
    const float* last = levels % 2 == 0 ? window0 : window1;
    team.forEach(tilePixels, [&](int i) {
        const int x = tile.x0 + i % tileWidth, y = tile.y0 + i / tileWidth;
        to[y * w + x] = last[(y - window.y0) * stride + (x - window.x0)];
    });
    return true;
}

// Whether the batch [m0, m0 + levels) has no sample or plane hit in a region, from the region's
// activity (first and last active interval; first > last: never active).
PENUMBRA_HD PENUMBRA_FORCEINLINE bool batchQuiet(IntervalRange regionActivity, int m0, int levels) {
    return regionActivity.last < m0 || regionActivity.first >= m0 + levels;
}

// On the host (tests and counts): what the CUDA set-up kernel records, each tileWidth ×
// tileHeight tile's first and last active interval, for rays without horizon surfaces.
// activeIntervals, if given, receives the sum over pixels of the intervals with a sample.
inline std::vector<IntervalRange> tileActivityOnHost(const FrameConstants& f, int tileWidth,
                                                     int tileHeight,
                                                     double* activeIntervals = nullptr) {
    const int tilesX = (f.width + tileWidth - 1) / tileWidth,
              tilesY = (f.height + tileHeight - 1) / tileHeight;
    std::vector<IntervalRange> activity(static_cast<std::size_t>(tilesX) * tilesY,
                                        IntervalRange{0x7fffffff, -0x7fffffff});
    double active = 0.0;
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            const IntervalRange a = rayActivity(f, setupRay(f, x, y));
            if (a.first <= a.last) active += a.last - a.first + 1;
            IntervalRange& t =
                activity[static_cast<std::size_t>(y / tileHeight) * tilesX + x / tileWidth];
            t.first = mini(t.first, a.first);
            t.last = maxi(t.last, a.last);
        }
    if (activeIntervals) *activeIntervals = active;
    return activity;
}

#if defined(__CUDACC__)
// The team of occlusionBatch on the GPU: the threads of one block.
struct BlockTeam {
    template <typename Body>
    __device__ __forceinline__ void forEach(int n, const Body& body) const {
        for (int i = threadIdx.x; i < n; i += blockDim.x) body(i);
    }
    __device__ __forceinline__ void sync() const { __syncthreads(); }
    __device__ __forceinline__ bool all(bool value) const { return __syncthreads_and(value); }
};
#endif

}  // namespace penumbra::render
