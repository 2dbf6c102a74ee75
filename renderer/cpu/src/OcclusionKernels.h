#pragma once

// Vectorised inner loops of the CPU backend (AVX2, chosen at run time). Each computes exactly
// what the scalar code of RayMath.h computes, operation for operation, so the results are bit for
// bit the same (the tests check it); there is no FMA, which would round differently.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "penumbra/render/Frame.h"
#include "penumbra/render/RayMath.h"

namespace penumbra::render::cpu {

// Whether the running CPU has AVX2 (checked once).
bool haveAvx2();

// Whether marchRangeAvx2 can read an in-core volume of this shape: voxels in x-pairs (nx ≥ 2),
// indices in 32 bits. (Its exact trilinear weights and AVX2 are the caller's to check.)
inline bool vectorMarchReads(int nx, std::size_t voxelCount) {
    return nx >= 2 && voxelCount < (std::size_t{1} << 31);
}

// Every pixel's ray, structure of arrays (so that 8 neighbouring pixels load as one vector).
// Arrays are padded by 8 entries.
struct RayStates {
    std::vector<float> ox, oy, oz, sx, sy, sz;  // voxel-space origin and step
    std::vector<float> z0, zs;                  // eye z at step 0 and per step
    std::vector<int> kBegin, kEnd, kHit, hitSurface;
    std::vector<float> hitStep;
    std::vector<float> surfaceR, surfaceG, surfaceB;  // the shaded colour of the surface hit
    std::vector<float> r, g, b, a;
    std::vector<int> terminated;

    void resize(std::size_t pixels);
    void set(std::size_t i, const RaySetup& s) {
        ox[i] = s.originVoxel.x, oy[i] = s.originVoxel.y, oz[i] = s.originVoxel.z;
        sx[i] = s.stepVoxel.x, sy[i] = s.stepVoxel.y, sz[i] = s.stepVoxel.z;
        z0[i] = s.zEye0, zs[i] = s.zEyeStep;
        kBegin[i] = s.kBegin, kEnd[i] = s.kEnd;
        kHit[i] = s.kHit, hitStep[i] = s.hitStep, hitSurface[i] = s.hitSurface;
        r[i] = g[i] = b[i] = a[i] = 0.0f;
        terminated[i] = 0;
    }
    RaySetup setup(std::size_t i) const {
        RaySetup s;
        s.originVoxel = {ox[i], oy[i], oz[i]};
        s.stepVoxel = {sx[i], sy[i], sz[i]};
        s.zEye0 = z0[i];
        s.zEyeStep = zs[i];
        s.kBegin = kBegin[i];
        s.kEnd = kEnd[i];
        s.kHit = kHit[i];
        s.hitStep = hitStep[i];
        s.hitSurface = hitSurface[i];
        return s;
    }
    RayAccumulator accumulator(std::size_t i) const {
        RayAccumulator acc;
        acc.r = r[i], acc.g = g[i], acc.b = b[i], acc.a = a[i];
        acc.terminated = terminated[i] != 0;
        return acc;
    }
    void setAccumulator(std::size_t i, const RayAccumulator& acc) {
        r[i] = acc.r, g[i] = acc.g, b[i] = acc.b, a[i] = acc.a;
        terminated[i] = acc.terminated ? 1 : 0;
    }
};

// A copy of an in-core volume for the vector march, in blocks of kBlockCells³ cells, each
// stored with its far faces: (kBlockCells + 1)³ voxels, those past the volume's last voxel on an
// axis repeating it (the clamp to edge of VolumeSampler). A sample's 8 corners then lie in one
// block, a few cache lines, where in the volume's own order they lie in 4 lines a whole row or
// slice apart; neighbouring rays and steps share far more of them.
inline constexpr int kBlockCells = 8, kBlockEdge = kBlockCells + 1,
                     kBlockVoxels = kBlockEdge * kBlockEdge * kBlockEdge;
struct BlockedVolume {
    // Block (bx, by, bz) at ((bz · blocksY + by) · blocksX + bx) · kBlockVoxels voxels. Not
    // value-initialised: the copy writes every byte once.
    std::unique_ptr<unsigned char[]> bytes;
    int blocksX = 0, blocksY = 0, blocksZ = 0;
    // Per block, the least and greatest of its voxels as the sampler reads them (uint8 as
    // v / 255; a block holding a NaN: −∞ and +∞), so every sample whose cell lies in the block
    // lies in [lowest, highest] up to the rounding of its interpolation.
    std::vector<float> lowest, highest;
    bool allFinite = true;  // no voxel is NaN or infinite
    uint64_t serial = 0;    // a number no other copy made by this process has
    const void* voxels() const { return bytes.get(); }
    std::size_t blockOf(int x0, int y0, int z0) const {
        return (std::size_t(z0 / kBlockCells) * blocksY + std::size_t(y0 / kBlockCells)) * blocksX +
               std::size_t(x0 / kBlockCells);
    }
};
// Whether a volume's blocked copy indexes in 32 bits.
bool blockedCopyFits(int nx, int ny, int nz);
// The copy of the nx × ny × nz volume `voxels` (x fastest), on `threads` threads.
template <typename Voxel>
BlockedVolume blockVolume(const Voxel* voxels, int nx, int ny, int nz, int threads);

struct VolumeAccess {
    const void* voxels;
    int nx, ny, nz;
    int strideY, strideZ;  // in voxels; the whole volume must index in 32 bits
    // The same volume's blocked copy, which the vector march then reads instead (null: none).
    const void* blocked = nullptr;
    int blocksX = 0, blocksY = 0;
    // Every voxel is finite (uint8, or a float32 volume whose blocked copy found no NaN or
    // infinity): the march then skips its no-data test.
    bool allFinite = false;
};

struct TableAccess {
    const float* entries;  // RGBA floats, count entries
    int count;
    float scale, offset;  // table coordinate = sample · scale + offset
    // The longest run of entry pairs (ti, ti + 1), ti in [clearFrom, clearTo], whose opacities
    // are both 0 (clearFrom > clearTo: none; transparentPairs). A sample that reads such a pair
    // has α = 0 exactly: its composite adds 0 to every channel and its (1 − α) is 1.
    int clearFrom = 1, clearTo = 0;
};
// The longest run of ti in [0, count − 2] with entries ti and ti + 1 both of opacity 0 (RGBA
// floats), into table.clearFrom and table.clearTo.
void transparentPairs(TableAccess& table);
// Per block of `volume`, whether every sample in it reads a pair of that run (with a margin of
// one entry each side for the interpolation's rounding), so has α = 0 exactly: 1, else 0.
void clearBlocks(const BlockedVolume& volume, const TableAccess& table, std::vector<uint8_t>& out);

// Marches pixels [begin, begin + count) over their steps within [kA, kB] (clipped to each ray's
// [kBegin, kEnd]) as the scalar loop over classify(sampler(samplePosition(…))) and composite()
// does, with V = visibility[i − begin] (1 when null). Multiplies each pixel's Π(1 − α) into
// transmittance[i − begin] (if not null, which must hold 1 initially). With stopWhenTerminated
// (emission-absorption) a ray stops at termination; otherwise (DO) terminated rays keep sampling
// for their transmittance. Returns the samples taken. The volume needs nx ≥ 2 (voxels are read in
// x-pairs).
template <typename Voxel>
uint64_t marchRangeAvx2(const VolumeAccess& volume, const TableAccess& table, float ambient,
                        int earlyTermination, bool stopWhenTerminated, RayStates& rays,
                        std::size_t begin, int count, int kA, int kB, const float* visibility,
                        float* transmittance);

// A streamed volume's bricks as the vector march reads them (BrickedSampler.h describes them):
// every level's pages one level after another, a flag per page, and each level's shape. The
// vector code takes a lane's sample from one brick when its 8 corners lie in a resident one,
// retries one level coarser where that brick is missing, and leaves lanes whose corners
// straddle bricks to `fallback`, the scalar sampler, so that each value is what the scalar code
// computes.
inline constexpr int kMaxVectorLevels = 8;
struct BrickAccess {
    const void* const* pages;
    std::atomic<uint8_t>* usedFlags;     // set to 1 (from 0) for each page a lane reads
    std::atomic<uint8_t>* missingFlags;  // the same flags: 2 for a wanted page not resident
    uint64_t* coarserSamples;            // incremented per sample that misses its wanted brick
    int levels;                          // ≤ kMaxVectorLevels
    int brickShift;                      // log2 of the brick size
    int dims[kMaxVectorLevels][3];
    int bricks[kMaxVectorLevels][3];
    int pageOffset[kMaxVectorLevels];
    float scale[kMaxVectorLevels];  // 2^−k
    const float* footprintAt;       // per ray (null: level 0 everywhere)
    const float* footprintPerStep;
    // The scalar sample of ray `ray` at step k from `level` on (coarser where it must be):
    // wanted, it also flags the missing bricks and counts the sample as coarser, as the scalar
    // march does.
    float (*fallback)(void* context, std::size_t ray, int k, int level, bool wanted);
    void* context;
};

// marchRangeAvx2 for a streamed volume.
template <typename Voxel>
uint64_t marchBrickedRangeAvx2(const BrickAccess& bricks, const TableAccess& table, float ambient,
                               int earlyTermination, bool stopWhenTerminated, RayStates& rays,
                               std::size_t begin, int count, int kA, int kB,
                               const float* visibility, float* transmittance);

// Pixels [from, to] of a row; from > to: none.
struct PixelRange {
    int from = std::numeric_limits<int>::max(), to = std::numeric_limits<int>::min();
    bool empty() const { return from > to; }
    void add(int a, int b) { from = std::min(from, a), to = std::max(to, b); }
};

// Where an occlusion update may skip its arithmetic. If every entry of B_m within the taps'
// reach of a pixel is exactly 1 and its transmittance is 1, its B_{m+1} is exactly 1 (each tap
// reads 1 + w·0, as the occlusion windows assume too). `inputs`: the pixels of the row outside
// which every entry within reach is 1 (the extent of B_m's entries other than 1 in the rows
// within reach, widened by the reach). A group of 8 outside it whose transmittance is 1 in every
// lane is written as ones; every entry other than 1 that the update writes is added to
// `written`, the row's extent for the next update.
struct UpdateExtents {
    PixelRange inputs;
    PixelRange* written;
};

// The tilted light's taps beyond the shifted stencil read cell ⌊fl(s · tap_j)⌋ from the pixel on
// each axis (RayMath's tiltedTapsMean), s the pixel's tap scale. Those floors change only at a
// few values of s, so a frame's range of s falls into pieces in which all 8 are constant: a group
// of 8 pixels whose scales lie in one piece reads each tap at one offset, and the vector code
// takes the piece's floors instead of computing and comparing them lane by lane.
struct TapPieces {
    // Piece i: the floats s in [start[i], start[i + 1]), its floors floors[8i + j], and as
    // offsets in the buffer (the floors themselves across, times the row length down).
    std::vector<float> start, floors;
    std::vector<std::ptrdiff_t> offsets;
    // The piece that holds every float in [lo, hi] (trying `hint` first), or −1 (NaN: −1).
    int find(float lo, float hi, int hint) const {
        const int pieces = static_cast<int>(start.size()) - 1;
        if (pieces < 1) return -1;
        if (hint >= 0 && hint < pieces && start[hint] <= lo && hi < start[hint + 1]) return hint;
        if (!(lo >= start.front() && hi < start.back())) return -1;
        const int i =
            static_cast<int>(std::upper_bound(start.begin(), start.end(), lo) - start.begin()) - 1;
        return hi < start[i + 1] ? i : -1;
    }
};
// Both axes' pieces for the frame's tap table, over the scales whose taps reach at most `reach`
// pixels (tapReachPixels). The boundaries are the exact floats at which a floor changes, so a lane
// in a piece has exactly the piece's floors.
struct TiltedTapPieces {
    TapPieces x, y;
};
TiltedTapPieces tiltedTapPieces(const FrameConstants& f, int reach);

// The occlusion update between the two intervals of marchPairAvx2: row y of B_m (`current`, the
// whole image) and of B_{m+1} (`next`), interval m's last step (the update's depth).
struct PairUpdate {
    const FrameConstants* frame;
    const float* current;
    float* next;
    int y;
    float zStep;
    UpdateExtents extents;
    const TiltedTapPieces* pieces = nullptr;  // the frame's, with a tilted light (else null)
};

// Intervals m (steps [kA, kB]) and m + 1 (steps [kA2, kB2]) of pixels [begin, begin + count)
// (x0, … of row update.y) in one visit of each group of 8, for DO: marchRangeAvx2 for interval m
// with V = B_m, B_{m+1} = interiorOcclusionRowAvx2 of these pixels from that march's
// transmittance (written to update.next, for every pixel of the range: each must be one whose
// taps lie strictly inside the buffer, and whose entry either is needed or may be written),
// then marchRangeAvx2 for interval m + 1 with V = B_{m+1}, its transmittance written to
// transmittance[x − x0]. The same results as those three calls, bit for bit.
template <typename Voxel>
uint64_t marchPairAvx2(const VolumeAccess& volume, const TableAccess& table, float ambient,
                       int earlyTermination, RayStates& rays, std::size_t begin, int count, int kA,
                       int kB, int kA2, int kB2, const PairUpdate& update, int x0,
                       float* transmittance);

// next[x] for x in [x0, x0 + count), count a multiple of 8, row y: RayMath's occlusionUpdate()
// for pixels whose taps lie strictly inside the buffer, at eye depth z0[i] + zs[i] · zStep
// (i = x − x0), times transmittance[i].
// Groups that UpdateExtents leaves out are written as ones.
void interiorOcclusionRowAvx2(const FrameConstants& f, const float* current, float* next, int y,
                              int x0, int count, const float* z0, const float* zs, float zStep,
                              const float* transmittance, const UpdateExtents& extents,
                              const TiltedTapPieces* pieces);

}  // namespace penumbra::render::cpu
