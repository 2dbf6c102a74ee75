#pragma once

// The CPU backend's sampling of a streamed volume (BrickedVolume.h): the trilinear lookup of
// VolumeSampler on bricks, falling back to coarser levels where the wanted brick is missing, and
// the record of which bricks a frame used and missed.
#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

#include "OcclusionKernels.h"
#include "VolumeSampler.h"
#include "penumbra/render/BrickedVolume.h"
#include "penumbra/render/PagedVolume.h"

namespace penumbra::render {

template <typename Voxel, CpuRenderer::Weights Mode>
class BrickedSampler {
    using Filter = VolumeSampler<Voxel, Mode>;

  public:
    enum : uint8_t { kUntouched = 0, kUsed = 1, kMissing = 2 };

    // The brick last read, so that consecutive samples of a ray skip the page lookup; and the
    // samples that fell back to a coarser level. One per thread.
    struct Cursor {
        int level = -1;
        const Voxel* page = nullptr;
        int ox = 0, oy = 0, oz = 0;  // the brick's first voxel
        int ex = 0, ey = 0, ez = 0;  // its extent
        // The missing brick last met at the wanted level (already flagged).
        int missLevel = -1;
        int mx = 0, my = 0, mz = 0;
        uint64_t coarser = 0;
        bool holds(int lvl, int x, int y, int z) const {
            return lvl == level && unsigned(x - ox) < unsigned(ex) &&
                   unsigned(y - oy) < unsigned(ey) && unsigned(z - oz) < unsigned(ez);
        }
    };

    explicit BrickedSampler(const BrickedVolume& volume) : brickSize_(volume.brickSize) {
        shift_ = std::has_single_bit(static_cast<unsigned>(brickSize_))
                     ? std::countr_zero(static_cast<unsigned>(brickSize_))
                     : -1;
        std::size_t flagCount = 0;
        for (const auto& level : volume.levels) flagCount += level.pages.size();
        flags_ = std::vector<std::atomic<uint8_t>>(flagCount);
        std::size_t offset = 0;
        float scale = 1.0f;
        for (const auto& level : volume.levels) {
            allPages_.insert(allPages_.end(), level.pages.begin(), level.pages.end());
            levels_.push_back({level.dims.x, level.dims.y, level.dims.z, level.bricks.x,
                               level.bricks.y, level.pages.data(), flags_.data() + offset, scale,
                               level.bricks.z});
            offset += level.pages.size();
            scale *= 0.5f;
        }
        maxLevel_ = static_cast<int>(levels_.size()) - 1;
        levelOfDetail_ = volume.levelOfDetail;
    }

    int maxLevel() const { return maxLevel_; }

    // The bricks as the vector march reads them; false where it cannot (bricks not a power of
    // two wide, more than kMaxVectorLevels levels). footprints and fallback are the caller's.
    bool describe(cpu::BrickAccess& a) const {
        if (shift_ < 0 || maxLevel_ + 1 > cpu::kMaxVectorLevels) return false;
        a.pages = allPages_.data();
        a.usedFlags = flags_.data();
        a.missingFlags = flags_.data();
        a.levels = maxLevel_ + 1;
        a.brickShift = shift_;
        std::size_t offset = 0;
        for (int k = 0; k <= maxLevel_; ++k) {
            const LevelData& d = levels_[static_cast<std::size_t>(k)];
            a.dims[k][0] = d.nx, a.dims[k][1] = d.ny, a.dims[k][2] = d.nz;
            a.bricks[k][0] = d.bx, a.bricks[k][1] = d.by, a.bricks[k][2] = d.bz;
            a.pageOffset[k] = static_cast<int>(offset);
            a.scale[k] = d.scale;
            offset += static_cast<std::size_t>(d.bx) * d.by * d.bz;
        }
        return offset < (std::size_t{1} << 31);
    }
    bool levelOfDetail() const { return levelOfDetail_; }

    // The level a sample whose pixel footprint is `footprint` level-0 voxels wants: ⌊log₂⌋.
    int levelFor(float footprint) const {
        return levelForFootprint(footprint, levelOfDetail_, maxLevel_);
    }

    // The value at level-0 voxel coordinate u from `wanted` or, where its bricks are missing, the
    // finest coarser level that has them (the coarsest is resident whole).
    float operator()(Float3 u, int wanted, Cursor& cursor) const {
        float value = 0.0f;
        if (sampleLevel(u, wanted, true, cursor, value)) return value;
        ++cursor.coarser;
        for (int level = wanted + 1; level < maxLevel_; ++level)
            if (sampleLevel(u, level, false, cursor, value)) return value;
        sampleLevel(u, maxLevel_, false, cursor, value);
        return value;
    }

    // From `level` on without flagging or counting: the levels after a missed wanted one.
    float fromLevel(Float3 u, int level, Cursor& cursor) const {
        float value = 0.0f;
        for (; level < maxLevel_; ++level)
            if (sampleLevel(u, level, false, cursor, value)) return value;
        sampleLevel(u, maxLevel_, false, cursor, value);
        return value;
    }

    // The bricks flagged since construction, in level and index order.
    BrickUse use() const {
        BrickUse out;
        for (int k = 0; k <= maxLevel_; ++k) {
            const LevelData& d = levels_[static_cast<std::size_t>(k)];
            for (int z = 0; z < d.bz; ++z)
                for (int y = 0; y < d.by; ++y)
                    for (int x = 0; x < d.bx; ++x) {
                        const uint8_t flag =
                            d.flags[(static_cast<std::size_t>(z) * d.by + y) * d.bx + x].load(
                                std::memory_order_relaxed);
                        if (flag == kUsed) out.used.push_back({k, {x, y, z}});
                        if (flag == kMissing) out.missing.push_back({k, {x, y, z}});
                    }
        }
        return out;
    }

  private:
    struct LevelData {
        int nx, ny, nz;
        int bx, by;
        const void* const* pages;
        std::atomic<uint8_t>* flags;
        float scale;  // 2^−k
        int bz;
    };

    int brickOf(int voxel) const { return shift_ >= 0 ? voxel >> shift_ : voxel / brickSize_; }

    static void flag(std::atomic<uint8_t>& f, uint8_t value) {
        if (f.load(std::memory_order_relaxed) == kUntouched)
            f.store(value, std::memory_order_relaxed);
    }

    // Points the cursor at the brick holding voxel (x, y, z) of a level; false if it is missing
    // (flagged as wanted when `request`).
    bool locate(const LevelData& d, int level, int x, int y, int z, bool request, Cursor& c) const {
        if (c.holds(level, x, y, z)) return true;
        const int bx = brickOf(x), by = brickOf(y), bz = brickOf(z);
        const int brick = (bz * d.by + by) * d.bx + bx;
        const void* page = d.pages[brick];
        if (!page) {
            if (request) flag(d.flags[brick], kMissing);
            return false;
        }
        flag(d.flags[brick], kUsed);
        c.level = level;
        c.page = static_cast<const Voxel*>(page);
        c.ox = bx * brickSize_, c.oy = by * brickSize_, c.oz = bz * brickSize_;
        c.ex = std::min(brickSize_, d.nx - c.ox);
        c.ey = std::min(brickSize_, d.ny - c.oy);
        c.ez = std::min(brickSize_, d.nz - c.oz);
        return true;
    }

    // Flags every missing brick that the 8 corners of the sample at (x0, y0, z0) read, so that
    // one round of loading serves a sample that straddles bricks.
    void requestCorners(const LevelData& d, int x0, int y0, int z0, int sx, int sy, int sz) const {
        for (int corner = 0; corner < 8; ++corner) {
            const SampleCorner c = sampleCorner(corner, x0, y0, z0, sx, sy, sz);
            const int bx = brickOf(c.x), by = brickOf(c.y), bz = brickOf(c.z);
            const int brick = (bz * d.by + by) * d.bx + bx;
            if (!d.pages[brick]) flag(d.flags[brick], kMissing);
        }
    }

    // Exactly VolumeSampler's arithmetic on the level's voxels, read from its bricks.
    bool sampleLevel(Float3 u0, int level, bool request, Cursor& c, float& out) const {
        const LevelData& d = levels_[static_cast<std::size_t>(level)];
        Float3 u = u0;
        if (level > 0)
            u = {(u0.x + 0.5f) * d.scale - 0.5f, (u0.y + 0.5f) * d.scale - 0.5f,
                 (u0.z + 0.5f) * d.scale - 0.5f};
        const float x = clampf(u.x, 0.0f, static_cast<float>(d.nx - 1));
        const float y = clampf(u.y, 0.0f, static_cast<float>(d.ny - 1));
        const float z = clampf(u.z, 0.0f, static_cast<float>(d.nz - 1));
        const int x0 = static_cast<int>(x), y0 = static_cast<int>(y), z0 = static_cast<int>(z);
        const int sx = x0 + 1 < d.nx ? 1 : 0, sy = y0 + 1 < d.ny ? 1 : 0,
                  sz = z0 + 1 < d.nz ? 1 : 0;
        const float fx = Filter::weight(x - static_cast<float>(x0)),
                    fy = Filter::weight(y - static_cast<float>(y0)),
                    fz = Filter::weight(z - static_cast<float>(z0));
        if (!c.holds(level, x0, y0, z0)) {
            // Inside the missing brick met last: flagged already, and so are the bricks its
            // corners reach unless it straddles into them.
            if (request && level == c.missLevel && brickOf(x0) == c.mx && brickOf(y0) == c.my &&
                brickOf(z0) == c.mz) {
                if (brickOf(x0 + sx) != c.mx || brickOf(y0 + sy) != c.my ||
                    brickOf(z0 + sz) != c.mz)
                    requestCorners(d, x0, y0, z0, sx, sy, sz);
                return false;
            }
            if (!locate(d, level, x0, y0, z0, request, c)) {
                if (request) {
                    requestCorners(d, x0, y0, z0, sx, sy, sz);
                    c.missLevel = level;
                    c.mx = brickOf(x0), c.my = brickOf(y0), c.mz = brickOf(z0);
                }
                return false;
            }
        }
        const int lx = x0 - c.ox, ly = y0 - c.oy, lz = z0 - c.oz;
        float v[8];  // corner (i, j, k) at v[i + 2j + 4k]
        if (lx + sx < c.ex && ly + sy < c.ey && lz + sz < c.ez) {
            const std::ptrdiff_t strideY = c.ex, strideZ = std::ptrdiff_t{c.ex} * c.ey;
            const std::ptrdiff_t dy = sy * strideY, dz = sz * strideZ;
            const Voxel* p = c.page + lx + ly * strideY + lz * strideZ;
            v[0] = Filter::load(p), v[1] = Filter::load(p + sx);
            v[2] = Filter::load(p + dy), v[3] = Filter::load(p + dy + sx);
            v[4] = Filter::load(p + dz), v[5] = Filter::load(p + dz + sx);
            v[6] = Filter::load(p + dz + dy), v[7] = Filter::load(p + dz + dy + sx);
        } else {
            // The corners straddle bricks: each from its own (a cursor per corner lookup).
            for (int corner = 0; corner < 8; ++corner) {
                const auto [cx, cy, cz] = sampleCorner(corner, x0, y0, z0, sx, sy, sz);
                if (!locate(d, level, cx, cy, cz, request, c)) {
                    if (request) requestCorners(d, x0, y0, z0, sx, sy, sz);
                    return false;
                }
                const std::ptrdiff_t offset = (cx - c.ox) + (cy - c.oy) * std::ptrdiff_t{c.ex} +
                                              (cz - c.oz) * std::ptrdiff_t{c.ex} * c.ey;
                v[corner] = Filter::load(c.page + offset);
            }
        }
        out = trilinearCorners(v, fx, fy, fz);
        return true;
    }

    int brickSize_;
    int shift_ = -1;
    int maxLevel_ = 0;
    bool levelOfDetail_ = true;
    mutable std::vector<std::atomic<uint8_t>> flags_;
    std::vector<const void*> allPages_;
    std::vector<LevelData> levels_;
};

}  // namespace penumbra::render
