#pragma once

// A streamed volume as a device samples it: bricks in the slots of a fixed pool, found through a
// page table (virtual texturing), the level of detail chosen per sample from the pixel's
// footprint, and a coarser level where the wanted brick is not in the pool, the rays flagging
// the bricks they wanted and missed (ray-guided streaming). Shared by the CUDA backend and by the
// host replay that checks it against the CPU renderer: the arithmetic is the CPU's
// BrickedSampler's (exact trilinear weights, the same corner order), so a pool holding what the
// CPU's snapshot holds gives the CPU's samples.
#include <cstdint>
#include <cstring>

#include "penumbra/render/Platform.h"
#include "penumbra/render/RayMath.h"

namespace penumbra::render {

inline constexpr int kMaxPagedLevels = 16;
inline constexpr int32_t kNotInPool = -1;  // a page-table entry whose brick has no slot

// What the rays write per brick in a frame: read from the pool, or wanted and missed.
enum BrickFlag : uint8_t { kBrickUntouched = 0, kBrickUsed = 1, kBrickWanted = 2 };

struct PagedLevel {
    int dims[3];    // voxels, axis 0 first
    int bricks[3];  // ⌈dims / brickSize⌉
    int firstPage;  // the page-table entry of its brick (0, 0, 0); bricks axis 0 fastest
    float scale;    // 2^−k
};

// The levels of a BrickedVolume as the page table numbers their bricks. A slot holds one brick
// as the host does: its voxels (up to brickSize per axis at the far edges) packed axis 0
// fastest, so a brick of extent e has strides e.x and e.x · e.y.
// (No member initialisers: the CUDA backend keeps one in __constant__ memory. pagedLayoutOf in
// BrickPool.h fills it.)
struct PagedLayout {
    int levels;
    int brickSize;
    int brickShift;  // log₂ brickSize where it is a power of two, else −1
    int levelOfDetail;
    PagedLevel level[kMaxPagedLevels];
};

// A brick's extent along an axis: brickSize, less at the far edge.
PENUMBRA_HD PENUMBRA_FORCEINLINE int brickExtent(int brickSize, int rest) {
    return brickSize < rest ? brickSize : rest;
}

PENUMBRA_HD PENUMBRA_FORCEINLINE int pagedBrickOf(const PagedLayout& l, int voxel) {
    return l.brickShift >= 0 ? voxel >> l.brickShift : voxel / l.brickSize;
}

// A sample's pixel footprint in level-0 voxels: the larger of its distances to the rays of the
// pixels to the right and below at the same ray parameter t.
PENUMBRA_HD PENUMBRA_FORCEINLINE float footprintAt(const RayGeometry& ray, const RayGeometry& right,
                                                   const RayGeometry& below, float t) {
    auto offset = [&](const RayGeometry& n) {
        const Float3 d =
            (n.originVoxel - ray.originVoxel) + (n.directionVoxel - ray.directionVoxel) * t;
        return sqrtf(dot(d, d));
    };
    return maxf(offset(right), offset(below));
}

// A ray's pixel footprint in level-0 voxels at step k: at + perStep · k, from the footprints at
// the ray's first and last step (linear in between: exact for orthographic views, and nearly so
// for perspective ones).
struct FootprintLine {
    float at = 0.0f, perStep = 0.0f;
};

PENUMBRA_HD PENUMBRA_FORCEINLINE FootprintLine rayFootprint(const FrameConstants& f, int x, int y,
                                                            const RaySetup& ray) {
    const RayGeometry g = rayGeometry(f, x, y), right = rayGeometry(f, x + 1, y),
                      below = rayGeometry(f, x, y + 1);
    const float kA = static_cast<float>(ray.kBegin);
    const float kB = maxf(static_cast<float>(ray.kEnd), kA + 1.0f);
    const float a = footprintAt(g, right, below, kA * f.step),
                b = footprintAt(g, right, below, kB * f.step);
    FootprintLine line;
    line.perStep = (b - a) / (kB - kA);
    line.at = a - line.perStep * kA;
    return line;
}

// The level a sample whose footprint is `footprint` level-0 voxels wants: ⌊log₂ footprint⌋
// (level 0 below 2, and for NaN), at most maxLevel.
PENUMBRA_HD PENUMBRA_FORCEINLINE int levelForFootprint(float footprint, bool levelOfDetail,
                                                       int maxLevel) {
    if (!levelOfDetail || !(footprint >= 2.0f)) return 0;
    uint32_t bits;
#if defined(__CUDA_ARCH__)
    bits = __float_as_uint(footprint);
#else
    std::memcpy(&bits, &footprint, sizeof bits);
#endif
    const int level = static_cast<int>(bits >> 23) - 127;  // footprint is finite and ≥ 2
    return level < maxLevel ? level : maxLevel;
}

// The trilinear value from a sample's 8 corners (corner (i, j, k) at v[i + 2j + 4k]) and its
// weights: x first, then y, then z, the order both the CPU's BrickedSampler and the device pool
// use, so that their values agree bit for bit.
PENUMBRA_HD PENUMBRA_FORCEINLINE float trilinearCorners(const float v[8], float fx, float fy,
                                                        float fz) {
    const float c00 = lerp(v[0], v[1], fx);
    const float c10 = lerp(v[2], v[3], fx);
    const float c01 = lerp(v[4], v[5], fx);
    const float c11 = lerp(v[6], v[7], fx);
    return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
}

// The voxel that corner (i, j, k) (bits 0, 1, 2 of `corner`) of a sample reads: the sample's low
// corner (x0, y0, z0) plus the steps (sx, sy, sz) to its high corner where the bit is set (a step
// is 0 at a level's far edge, where clamp to edge reads the last voxel twice).
struct SampleCorner {
    int x, y, z;
};
PENUMBRA_HD PENUMBRA_FORCEINLINE SampleCorner sampleCorner(int corner, int x0, int y0, int z0,
                                                           int sx, int sy, int sz) {
    return {x0 + ((corner & 1) ? sx : 0), y0 + ((corner & 2) ? sy : 0),
            z0 + ((corner & 4) ? sz : 0)};
}

// Level `level`'s trilinear value at level-0 voxel coordinate u0, or false where a brick that its
// 8 corners read is not in the pool (flagged as wanted when `request`). Pages supplies
//   int32_t slot(int page): the slot holding the page-table entry's brick, or kNotInPool;
//   float voxel(int32_t slot, int offset): a voxel of a slot, uint8 codes as code / 255;
//   void used(int page), void wanted(int page): the flags of the frame.
template <typename Pages>
PENUMBRA_HD PENUMBRA_FORCEINLINE bool pagedSampleLevel(const PagedLayout& l, const Pages& pages,
                                                       Float3 u0, int level, bool request,
                                                       float& out) {
    const PagedLevel& d = l.level[level];
    Float3 u = u0;
    if (level > 0)
        u = {(u0.x + 0.5f) * d.scale - 0.5f, (u0.y + 0.5f) * d.scale - 0.5f,
             (u0.z + 0.5f) * d.scale - 0.5f};
    const float x = clampf(u.x, 0.0f, static_cast<float>(d.dims[0] - 1));
    const float y = clampf(u.y, 0.0f, static_cast<float>(d.dims[1] - 1));
    const float z = clampf(u.z, 0.0f, static_cast<float>(d.dims[2] - 1));
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y), z0 = static_cast<int>(z);
    const int sx = x0 + 1 < d.dims[0] ? 1 : 0, sy = y0 + 1 < d.dims[1] ? 1 : 0,
              sz = z0 + 1 < d.dims[2] ? 1 : 0;
    const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0),
                fz = z - static_cast<float>(z0);
    const int n = l.brickSize;
    auto pageOf = [&](int bx, int by, int bz) {
        return d.firstPage + (bz * d.bricks[1] + by) * d.bricks[0] + bx;
    };
    // Flags every missing brick the corners read, so that one round of uploads serves a sample
    // that straddles bricks.
    auto requestCorners = [&]() {
        if (!request) return;
        for (int corner = 0; corner < 8; ++corner) {
            const SampleCorner c = sampleCorner(corner, x0, y0, z0, sx, sy, sz);
            const int page =
                pageOf(pagedBrickOf(l, c.x), pagedBrickOf(l, c.y), pagedBrickOf(l, c.z));
            if (pages.slot(page) == kNotInPool) pages.wanted(page);
        }
    };
    const int bx = pagedBrickOf(l, x0), by = pagedBrickOf(l, y0), bz = pagedBrickOf(l, z0);
    const int ox = bx * n, oy = by * n, oz = bz * n;
    const int ex = brickExtent(n, d.dims[0] - ox), ey = brickExtent(n, d.dims[1] - oy),
              ez = brickExtent(n, d.dims[2] - oz);
    const int lx = x0 - ox, ly = y0 - oy, lz = z0 - oz;
    float v[8];  // corner (i, j, k) at v[i + 2j + 4k]
    if (lx + sx < ex && ly + sy < ey && lz + sz < ez) {
        const int page = pageOf(bx, by, bz);
        const int32_t slot = pages.slot(page);
        if (slot == kNotInPool) {
            requestCorners();
            return false;
        }
        pages.used(page);
        const int strideY = ex, strideZ = ex * ey;
        const int p = lx + ly * strideY + lz * strideZ, dy = sy * strideY, dz = sz * strideZ;
        v[0] = pages.voxel(slot, p), v[1] = pages.voxel(slot, p + sx);
        v[2] = pages.voxel(slot, p + dy), v[3] = pages.voxel(slot, p + dy + sx);
        v[4] = pages.voxel(slot, p + dz), v[5] = pages.voxel(slot, p + dz + sx);
        v[6] = pages.voxel(slot, p + dz + dy), v[7] = pages.voxel(slot, p + dz + dy + sx);
    } else {
        // The corners straddle bricks: each from its own.
        for (int corner = 0; corner < 8; ++corner) {
            const auto [cx, cy, cz] = sampleCorner(corner, x0, y0, z0, sx, sy, sz);
            const int cbx = pagedBrickOf(l, cx), cby = pagedBrickOf(l, cy),
                      cbz = pagedBrickOf(l, cz);
            const int page = pageOf(cbx, cby, cbz);
            const int32_t slot = pages.slot(page);
            if (slot == kNotInPool) {
                requestCorners();
                return false;
            }
            pages.used(page);
            const int cex = brickExtent(n, d.dims[0] - cbx * n),
                      cey = brickExtent(n, d.dims[1] - cby * n);
            v[corner] = pages.voxel(
                slot, (cx - cbx * n) + (cy - cby * n) * cex + (cz - cbz * n) * cex * cey);
        }
    }
    out = trilinearCorners(v, fx, fy, fz);
    return true;
}

// The value at level-0 voxel coordinate u from the `wanted` level or, where the pool lacks its
// bricks, the finest coarser level it has (the coarsest level is always in the pool, whole).
// `coarser` counts the samples that fell back.
template <typename Pages>
PENUMBRA_HD PENUMBRA_FORCEINLINE float pagedSample(const PagedLayout& l, const Pages& pages,
                                                   Float3 u, int wanted, unsigned& coarser) {
    float value = 0.0f;
    if (pagedSampleLevel(l, pages, u, wanted, true, value)) return value;
    ++coarser;
    const int coarsest = l.levels - 1;
    for (int level = wanted + 1; level < coarsest; ++level)
        if (pagedSampleLevel(l, pages, u, level, false, value)) return value;
    pagedSampleLevel(l, pages, u, coarsest, false, value);
    return value;
}

}  // namespace penumbra::render
