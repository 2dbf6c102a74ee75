// Compiled with -mavx2 (and without FMA, which would change the rounding): called only when the
// CPU has AVX2.
#include <immintrin.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "OcclusionKernels.h"
#include "penumbra/render/Platform.h"

namespace penumbra::render::cpu {

namespace {

// What occlusionUpdate() needs of the frame, broadcast for 8 lanes: built once per row (or
// visit), so that the group function below is only the per-pixel work.
struct OcclusionConstants {
    __m256 row0Constant, row1Constant, row3Constant, row0z, row1z, row3z, row0w, row1w, row3w;
    __m256 halfWidth, halfHeight, signFlip, eighth, one, two;
    __m256 tapAxisX, tapAxisY, tapDiagonalX, tapDiagonalY, py;
    __m256 side[4], sideCross[4], corner[4], reachX, reachY, zero;  // the shifted stencil's
    __m256i width, lane;
    // The tilted light's pieces (or null), and the pieces the last group took on each axis.
    const TiltedTapPieces* pieces;
    mutable int pieceX = -1, pieceY = -1;
    OcclusionConstants(const FrameConstants& f, int y, const TiltedTapPieces* tapPieces)
        : pieces(f.occlusionStencil == 2 ? tapPieces : nullptr) {
        row0Constant = _mm256_set1_ps(f.projRow0[0] + f.projRow0[1]);
        row1Constant = _mm256_set1_ps(f.projRow1[0] + f.projRow1[1]);
        row3Constant = _mm256_set1_ps(f.projRow3[0] + f.projRow3[1]);
        row0z = _mm256_set1_ps(f.projRow0[2]), row1z = _mm256_set1_ps(f.projRow1[2]),
        row3z = _mm256_set1_ps(f.projRow3[2]);
        row0w = _mm256_set1_ps(f.projRow0[3]), row1w = _mm256_set1_ps(f.projRow1[3]),
        row3w = _mm256_set1_ps(f.projRow3[3]);
        halfWidth = _mm256_set1_ps(f.halfWidth), halfHeight = _mm256_set1_ps(f.halfHeight);
        signFlip = _mm256_set1_ps(-0.0f);
        eighth = _mm256_set1_ps(1.0f / kOcclusionTaps);
        one = _mm256_set1_ps(1.0f), two = _mm256_set1_ps(2.0f);
        tapAxisX = _mm256_set1_ps(f.tapX[0]), tapAxisY = _mm256_set1_ps(f.tapY[2]);
        tapDiagonalX = _mm256_set1_ps(f.tapX[1]), tapDiagonalY = _mm256_set1_ps(f.tapY[1]);
        py = _mm256_set1_ps(static_cast<float>(y));
        for (int i = 0; i < 4; ++i) {
            side[i] = _mm256_set1_ps(f.stencilSide[i]);
            sideCross[i] = _mm256_set1_ps(f.stencilSideCross[i]);
            corner[i] = _mm256_set1_ps(f.stencilCorner[i]);
        }
        reachX = _mm256_set1_ps(f.stencilReach[0]), reachY = _mm256_set1_ps(f.stencilReach[1]);
        zero = _mm256_setzero_ps();
        width = _mm256_set1_epi32(f.width);
        lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    }
};

inline __m256 lerpOcclusion(__m256 a, __m256 b, __m256 t) {
    return _mm256_add_ps(a, _mm256_mul_ps(t, _mm256_sub_ps(b, a)));
}

// One tap's cells for 8 lanes, at buffer entries `index` (plus an offset). Where the lanes' cells
// are 8 consecutive entries (as they mostly are: the tap offset changes slowly along a row), one
// load reads what the gather would.
struct TapCells {
    const float* buffer;
    __m256i index;
    const float* row;
    bool consecutive;
    TapCells(const OcclusionConstants& c, const float* current, __m256i at)
        : buffer(current), index(at) {
        const __m256i fromFirst = _mm256_sub_epi32(index, c.lane);
        consecutive =
            _mm256_movemask_epi8(_mm256_cmpeq_epi32(
                fromFirst, _mm256_permutevar8x32_epi32(fromFirst, _mm256_setzero_si256()))) == -1;
        row = buffer + _mm256_cvtsi256_si32(fromFirst);
    }
    __m256 operator()(int offset) const {
        return consecutive ? _mm256_loadu_ps(row + offset)
                           : _mm256_i32gather_ps(buffer + offset, index, 4);
    }
};

// The sum of the 8 bilinear taps of pixels x … x + 7 (lanes xs) at positions x + s ⊗ tap_j, as
// the 8-tap loop of interiorOcclusionUpdate() computes it.
inline __m256 tapsSum(const FrameConstants& f, const OcclusionConstants& c, const float* current,
                      __m256i xs, __m256 sx, __m256 sy) {
    const __m256 px = _mm256_cvtepi32_ps(xs);
    __m256 sum = _mm256_setzero_ps();
    for (int j = 0; j < kOcclusionTaps; ++j) {
        const __m256 bx = _mm256_add_ps(px, _mm256_mul_ps(sx, _mm256_set1_ps(f.tapX[j])));
        const __m256 by = _mm256_add_ps(c.py, _mm256_mul_ps(sy, _mm256_set1_ps(f.tapY[j])));
        const __m256i ix = _mm256_cvttps_epi32(bx), iy = _mm256_cvttps_epi32(by);
        const __m256 fx = _mm256_sub_ps(bx, _mm256_cvtepi32_ps(ix));
        const __m256 fy = _mm256_sub_ps(by, _mm256_cvtepi32_ps(iy));
        const TapCells at(c, current, _mm256_add_epi32(_mm256_mullo_epi32(iy, c.width), ix));
        const __m256 a = at(0);
        __m256 value;
        if (f.tapY[j] == 0.0f) {
            value = lerpOcclusion(a, at(1), fx);
        } else if (f.tapX[j] == 0.0f) {
            value = lerpOcclusion(a, at(f.width), fy);
        } else {
            const __m256 top = lerpOcclusion(a, at(1), fx);
            const __m256 bottom = lerpOcclusion(at(f.width), at(f.width + 1), fx);
            value = lerpOcclusion(top, bottom, fy);
        }
        sum = _mm256_add_ps(sum, value);
    }
    return sum;
}

// The 8 lanes' minimum and maximum.
inline float laneMin(__m256 v) {
    __m128 m = _mm_min_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
    m = _mm_min_ps(m, _mm_movehl_ps(m, m));
    return _mm_cvtss_f32(_mm_min_ss(m, _mm_shuffle_ps(m, m, 1)));
}
inline float laneMax(__m256 v) {
    __m128 m = _mm_max_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
    m = _mm_max_ps(m, _mm_movehl_ps(m, m));
    return _mm_cvtss_f32(_mm_max_ss(m, _mm_shuffle_ps(m, m, 1)));
}

// The sum of a tilted light's 8 taps of pixels x … x + 7 of row y (lanes xs), as tiltedTapsMean()
// computes it: each tap from the cell ⌊o⌋ at its offset o = s ⊗ tap_j, with the fraction o − ⌊o⌋.
// Where the lanes' scales lie in one of the frame's pieces (TiltedTapPieces), every lane has the
// same floors, so each tap is read with plain loads at one offset; otherwise per lane.
inline __m256 tiltedTapsSum(const FrameConstants& f, const OcclusionConstants& c,
                            const float* current, int y, int x, __m256i xs, __m256 sx, __m256 sy) {
    __m256 sum = _mm256_setzero_ps();
    int pieceX = -1, pieceY = -1;
    if (c.pieces) {
        pieceX = c.pieceX = c.pieces->x.find(laneMin(sx), laneMax(sx), c.pieceX);
        if (pieceX >= 0) pieceY = c.pieceY = c.pieces->y.find(laneMin(sy), laneMax(sy), c.pieceY);
    }
    // Every tap as a two-dimensional lookup (a zero component reads the next row or column with
    // weight 0, which is the one-dimensional value exactly, as tiltedTapsMean() has it).
    if (pieceX >= 0 && pieceY >= 0) {
        const float* floorsX = &c.pieces->x.floors[8 * pieceX];
        const float* floorsY = &c.pieces->y.floors[8 * pieceY];
        const std::ptrdiff_t* offsetsX = &c.pieces->x.offsets[8 * pieceX];
        const std::ptrdiff_t* offsetsY = &c.pieces->y.offsets[8 * pieceY];
        const float* here = current + static_cast<std::ptrdiff_t>(y) * f.width + x;
#pragma GCC unroll 8
        for (int j = 0; j < kOcclusionTaps; ++j) {
            const __m256 fx = _mm256_sub_ps(_mm256_mul_ps(sx, _mm256_set1_ps(f.tapX[j])),
                                            _mm256_set1_ps(floorsX[j]));
            const __m256 fy = _mm256_sub_ps(_mm256_mul_ps(sy, _mm256_set1_ps(f.tapY[j])),
                                            _mm256_set1_ps(floorsY[j]));
            const float* at = here + offsetsY[j] + offsetsX[j];
            const __m256 top = lerpOcclusion(_mm256_loadu_ps(at), _mm256_loadu_ps(at + 1), fx);
            const __m256 bottom =
                lerpOcclusion(_mm256_loadu_ps(at + f.width), _mm256_loadu_ps(at + f.width + 1), fx);
            sum = _mm256_add_ps(sum, lerpOcclusion(top, bottom, fy));
        }
        return sum;
    }
    const __m256i rowIndex = _mm256_set1_epi32(y);
    for (int j = 0; j < kOcclusionTaps; ++j) {
        const __m256 ox = _mm256_mul_ps(sx, _mm256_set1_ps(f.tapX[j]));
        const __m256 oy = _mm256_mul_ps(sy, _mm256_set1_ps(f.tapY[j]));
        const __m256 floorX = _mm256_floor_ps(ox), floorY = _mm256_floor_ps(oy);
        const __m256 fx = _mm256_sub_ps(ox, floorX), fy = _mm256_sub_ps(oy, floorY);
        const __m256i ix = _mm256_add_epi32(xs, _mm256_cvttps_epi32(floorX));
        const __m256i iy = _mm256_add_epi32(rowIndex, _mm256_cvttps_epi32(floorY));
        const TapCells at(c, current, _mm256_add_epi32(_mm256_mullo_epi32(iy, c.width), ix));
        const __m256 top = lerpOcclusion(at(0), at(1), fx);
        const __m256 bottom = lerpOcclusion(at(f.width), at(f.width + 1), fx);
        sum = _mm256_add_ps(sum, lerpOcclusion(top, bottom, fy));
    }
    return sum;
}

// occlusionUpdate() of pixels x … x + 7 of row c.py, whose taps lie strictly inside the buffer,
// at eye depth z, times transmittance t: the same operations, in the same order, as tapScale()
// and occlusionUpdate() (stencil included).
inline __m256 interiorOcclusionGroup(const FrameConstants& f, const OcclusionConstants& c,
                                     const float* current, int y, int x, __m256 z, __m256 t) {
    const __m256 xd =
        _mm256_add_ps(_mm256_add_ps(c.row0Constant, _mm256_mul_ps(c.row0z, z)), c.row0w);
    const __m256 yd =
        _mm256_add_ps(_mm256_add_ps(c.row1Constant, _mm256_mul_ps(c.row1z, z)), c.row1w);
    const __m256 wd =
        _mm256_add_ps(_mm256_add_ps(c.row3Constant, _mm256_mul_ps(c.row3z, z)), c.row3w);
    const __m256 sx = _mm256_mul_ps(_mm256_div_ps(xd, wd), c.halfWidth);
    const __m256 sy = _mm256_mul_ps(_mm256_xor_ps(_mm256_div_ps(yd, wd), c.signFlip), c.halfHeight);
    // occlusionStencil() and applyOcclusionStencil(), lane by lane; the 8 taps below for the
    // lanes (if any) whose taps reach a pixel or more.
    int stencilLanes = 0;
    __m256 stencilValue = _mm256_setzero_ps();
    if (f.occlusionStencil == 2) {
        // shiftedOcclusionStencil() and applyShiftedOcclusionStencil().
        const __m256 a = sx, b = _mm256_xor_ps(sy, c.signFlip);
        const __m256 within = _mm256_and_ps(
            _mm256_and_ps(_mm256_cmp_ps(a, c.zero, _CMP_GT_OQ),
                          _mm256_cmp_ps(b, c.zero, _CMP_GT_OQ)),
            _mm256_and_ps(_mm256_cmp_ps(_mm256_mul_ps(a, c.reachX), c.one, _CMP_LT_OQ),
                          _mm256_cmp_ps(_mm256_mul_ps(b, c.reachY), c.one, _CMP_LT_OQ)));
        stencilLanes = _mm256_movemask_ps(within);
        if (stencilLanes) {
            const __m256 ab = _mm256_mul_ps(a, b);
            auto weight = [&](__m256 scale, int i) {
                return _mm256_sub_ps(_mm256_mul_ps(scale, c.side[i]),
                                     _mm256_mul_ps(ab, c.sideCross[i]));
            };
            const __m256 right = weight(a, 0), left = weight(a, 1), down = weight(b, 2),
                         up = weight(b, 3);
            const float* above = current + static_cast<std::ptrdiff_t>(y - 1) * f.width + x;
            const float* here = above + f.width;
            const float* below = here + f.width;
            const __m256 centre = _mm256_loadu_ps(here);
            auto term = [&](__m256 w, const float* p) {
                return _mm256_mul_ps(w, _mm256_sub_ps(_mm256_loadu_ps(p), centre));
            };
            const __m256 sides = _mm256_add_ps(term(right, here + 1), term(left, here - 1));
            const __m256 ends = _mm256_add_ps(term(down, below), term(up, above));
            const __m256 corners =
                _mm256_add_ps(_mm256_add_ps(term(_mm256_mul_ps(ab, c.corner[0]), above - 1),
                                            term(_mm256_mul_ps(ab, c.corner[1]), above + 1)),
                              _mm256_add_ps(term(_mm256_mul_ps(ab, c.corner[2]), below - 1),
                                            term(_mm256_mul_ps(ab, c.corner[3]), below + 1)));
            const __m256 sum =
                _mm256_add_ps(centre, _mm256_add_ps(_mm256_add_ps(sides, ends), corners));
            stencilValue = _mm256_mul_ps(sum, t);
            if (stencilLanes == 0xff) return stencilValue;
        }
    } else if (f.occlusionStencil == 1) {
        const __m256 a = _mm256_andnot_ps(c.signFlip, _mm256_mul_ps(sx, c.tapAxisX));
        const __m256 b = _mm256_andnot_ps(c.signFlip, _mm256_mul_ps(sy, c.tapAxisY));
        const __m256 cx = _mm256_andnot_ps(c.signFlip, _mm256_mul_ps(sx, c.tapDiagonalX));
        const __m256 d = _mm256_andnot_ps(c.signFlip, _mm256_mul_ps(sy, c.tapDiagonalY));
        const __m256 within = _mm256_and_ps(
            _mm256_and_ps(_mm256_cmp_ps(a, c.one, _CMP_LT_OQ), _mm256_cmp_ps(b, c.one, _CMP_LT_OQ)),
            _mm256_and_ps(_mm256_cmp_ps(cx, c.one, _CMP_LT_OQ),
                          _mm256_cmp_ps(d, c.one, _CMP_LT_OQ)));
        stencilLanes = _mm256_movemask_ps(within);
        if (stencilLanes) {
            const __m256 horizontal = _mm256_mul_ps(
                _mm256_add_ps(a, _mm256_mul_ps(_mm256_mul_ps(cx, _mm256_sub_ps(c.one, d)), c.two)),
                c.eighth);
            const __m256 vertical = _mm256_mul_ps(
                _mm256_add_ps(b, _mm256_mul_ps(_mm256_mul_ps(_mm256_sub_ps(c.one, cx), d), c.two)),
                c.eighth);
            const __m256 corner = _mm256_mul_ps(_mm256_mul_ps(cx, d), c.eighth);
            const float* above = current + static_cast<std::ptrdiff_t>(y - 1) * f.width + x;
            const float* here = above + f.width;
            const float* below = here + f.width;
            const __m256 centre = _mm256_loadu_ps(here);
            auto from = [&](const float* p) { return _mm256_sub_ps(_mm256_loadu_ps(p), centre); };
            const __m256 sides = _mm256_add_ps(from(here - 1), from(here + 1));
            const __m256 ends = _mm256_add_ps(from(above), from(below));
            const __m256 corners = _mm256_add_ps(_mm256_add_ps(from(above - 1), from(above + 1)),
                                                 _mm256_add_ps(from(below - 1), from(below + 1)));
            const __m256 sum =
                _mm256_add_ps(centre, _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(horizontal, sides),
                                                                  _mm256_mul_ps(vertical, ends)),
                                                    _mm256_mul_ps(corner, corners)));
            stencilValue = _mm256_mul_ps(sum, t);
            if (stencilLanes == 0xff) return stencilValue;
        }
    }
    const __m256i xs = _mm256_add_epi32(_mm256_set1_epi32(x), c.lane);
    __m256 sum = _mm256_setzero_ps();
    if (f.occlusionStencil == 2)
        sum = tiltedTapsSum(f, c, current, y, x, xs, sx, sy);
    else
        sum = tapsSum(f, c, current, xs, sx, sy);
    __m256 result = _mm256_mul_ps(_mm256_mul_ps(sum, c.eighth), t);
    if (stencilLanes) {
        const __m256i laneBit = _mm256_sllv_epi32(_mm256_set1_epi32(1), c.lane);
        const __m256i chosen =
            _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(stencilLanes), laneBit), laneBit);
        result = _mm256_blendv_ps(result, stencilValue, _mm256_castsi256_ps(chosen));
    }
    return result;
}

// The pixels' eye depth at the interval's last step, as the scalar code computes it.
inline __m256 depthAtStep(const float* z0, const float* zs, __m256 step) {
    return _mm256_add_ps(_mm256_loadu_ps(z0), _mm256_mul_ps(_mm256_loadu_ps(zs), step));
}

// Whether the group of pixels x … x + 7 is exactly 1 without computing it (UpdateExtents).
inline bool onesGroup(const UpdateExtents& e, int x, __m256 t, __m256 one) {
    return (x + 7 < e.inputs.from || x > e.inputs.to) &&
           _mm256_movemask_ps(_mm256_cmp_ps(t, one, _CMP_NEQ_UQ)) == 0;
}

// Adds the lanes of `value` (among `lanes`) other than 1, NaN included, to e.written.
inline void noteWritten(const UpdateExtents& e, int x, __m256 value, __m256 one, int lanes) {
    const int differ = _mm256_movemask_ps(_mm256_cmp_ps(value, one, _CMP_NEQ_UQ)) & lanes;
    if (differ) e.written->add(x + __builtin_ctz(differ), x + 31 - __builtin_clz(differ));
}

}  // namespace

void interiorOcclusionRowAvx2(const FrameConstants& f, const float* current, float* next, int y,
                              int x0, int count, const float* z0, const float* zs, float zStep,
                              const float* transmittance, const UpdateExtents& extents,
                              const TiltedTapPieces* pieces) {
    const OcclusionConstants c(f, y, pieces);
    const __m256 step = _mm256_set1_ps(zStep);
    for (int group = 0; group < count; group += 8) {
        const __m256 t = _mm256_loadu_ps(transmittance + group);
        const int x = x0 + group;
        if (onesGroup(extents, x, t, c.one)) {
            _mm256_storeu_ps(next + x, c.one);
            continue;
        }
        const __m256 z = depthAtStep(z0 + group, zs + group, step);
        const __m256 value = interiorOcclusionGroup(f, c, current, y, x, z, t);
        _mm256_storeu_ps(next + x, value);
        noteWritten(extents, x, value, c.one, 0xff);
    }
}

}  // namespace penumbra::render::cpu

namespace penumbra::render::cpu {
namespace {

inline __m256 lerp8(__m256 a, __m256 b, __m256 t) {
    return _mm256_add_ps(a, _mm256_mul_ps(t, _mm256_sub_ps(b, a)));
}

// Eight lanes' x-neighbour pairs of float voxels as two vectors (first, second), from the pairs
// of lanes 0–3 in `low` and of lanes 4–7 in `high`, as (p0, p1 | p2, p3), each pair (first,
// second) in memory order.
inline void floatPairsFromHalves(__m256 low, __m256 high, __m256& first, __m256& second) {
    first = _mm256_castpd_ps(_mm256_permute4x64_pd(
        _mm256_castps_pd(_mm256_shuffle_ps(low, high, _MM_SHUFFLE(2, 0, 2, 0))),
        _MM_SHUFFLE(3, 1, 2, 0)));
    second = _mm256_castpd_ps(_mm256_permute4x64_pd(
        _mm256_castps_pd(_mm256_shuffle_ps(low, high, _MM_SHUFFLE(3, 1, 3, 1))),
        _MM_SHUFFLE(3, 1, 2, 0)));
}

// The two bytes at p as one word (first, second in memory order), for _mm_insert_epi16.
inline int bytePair(const uint8_t* p) {
    uint16_t v;
    std::memcpy(&v, p, sizeof v);
    return static_cast<int>(v);
}

// Eight lanes' x-neighbour pairs of uint8 voxels as two vectors of floats (first, second, each
// code / 255 as the sampler reads it), from 8 words (first, second) in memory order.
inline void bytePairsFromWords(__m128i words, __m256& first, __m256& second) {
    // The firsts to the low 8 bytes, the seconds to the high 8.
    const __m128i split = _mm_shuffle_epi8(
        words, _mm_setr_epi8(0, 2, 4, 6, 8, 10, 12, 14, 1, 3, 5, 7, 9, 11, 13, 15));
    const __m256 scale = _mm256_set1_ps(1.0f / 255.0f);
    first = _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(split)), scale);
    second = _mm256_mul_ps(
        _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_unpackhi_epi64(split, split))), scale);
}

// A pair read at q + dx − 1 (loadFloatPairs, loadBytePairs) is (q, q + 1) where dx = 1 and
// (q − 1, q) where dx = 0, whose second is then both corners.
inline __m256 lowerCorner(__m256 first, __m256 second, __m256i dx) {
    return _mm256_blendv_ps(second, first,
                            _mm256_castsi256_ps(_mm256_cmpeq_epi32(dx, _mm256_set1_epi32(1))));
}

// The x-neighbour pairs of float voxels: for each lane, the corner at index q and the one dx
// further on (dx = 1, or 0 at the volume's last x), as eight 64-bit loads instead of two 32-bit
// gathers of eight (an 8-lane gather costs more than eight loads on the CPUs measured,
// docs/performance.md). A pair is read at q + dx − 1, so that it never leaves the volume
// (nx ≥ 2). Same values as the voxels at q and q + dx.
// Each lane reads from base(lane): one volume, or each lane's brick.
template <typename Base>
inline void loadFloatPairs(const Base& base, __m256i q, __m256i dx, __m256& c0, __m256& c1) {
    const __m256i at = _mm256_sub_epi32(_mm256_add_epi32(q, dx), _mm256_set1_epi32(1));
    alignas(32) int index[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(index), at);
    auto two = [&](int lane) {  // the pairs of lanes `lane` and `lane` + 1
        const __m128d first = _mm_castsi128_pd(
            _mm_loadl_epi64(reinterpret_cast<const __m128i*>(base(lane) + index[lane])));
        return _mm_loadh_pd(first,
                            reinterpret_cast<const double*>(base(lane + 1) + index[lane + 1]));
    };
    __m256 first;
    floatPairsFromHalves(_mm256_castpd_ps(_mm256_set_m128d(two(2), two(0))),
                         _mm256_castpd_ps(_mm256_set_m128d(two(6), two(4))), first, c1);
    c0 = lowerCorner(first, c1, dx);
}

// The x-neighbour pairs of uint8 voxels, read as in loadFloatPairs (a pair at q + dx − 1, so that
// it never leaves the volume) but with eight 16-bit scalar loads inserted into one vector: on the
// CPUs measured (docs/performance.md) an 8-lane gather costs more than eight loads, and one load
// here brings two corners. Same values as the voxels at q and q + dx.
template <typename Base>
inline void loadBytePairs(const Base& base, __m256i q, __m256i dx, __m256& c0, __m256& c1) {
    alignas(32) int at[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(at),
                       _mm256_sub_epi32(_mm256_add_epi32(q, dx), _mm256_set1_epi32(1)));
    auto pair = [&](int lane) { return bytePair(base(lane) + at[lane]); };
    __m128i words = _mm_cvtsi32_si128(pair(0));
    words = _mm_insert_epi16(words, pair(1), 1);
    words = _mm_insert_epi16(words, pair(2), 2);
    words = _mm_insert_epi16(words, pair(3), 3);
    words = _mm_insert_epi16(words, pair(4), 4);
    words = _mm_insert_epi16(words, pair(5), 5);
    words = _mm_insert_epi16(words, pair(6), 6);
    words = _mm_insert_epi16(words, pair(7), 7);
    __m256 first;
    bytePairsFromWords(words, first, c1);
    c0 = lowerCorner(first, c1, dx);
}

// The trilinear value from the x-pairs (first[r], second[r]) of the cell's four rows r = (dy, dz)
// = (0, 0), (1, 0), (0, 1), (1, 1), interpolated in the scalar sampler's order: the one
// formulation of every vector sampler (in core, blocked, bricked).
inline __m256 trilinearFromRows(const __m256 (&first)[4], const __m256 (&second)[4], __m256 fx,
                                __m256 fy, __m256 fz) {
    const __m256 c00 = lerp8(first[0], second[0], fx), c10 = lerp8(first[1], second[1], fx);
    const __m256 c01 = lerp8(first[2], second[2], fx), c11 = lerp8(first[3], second[3], fx);
    return lerp8(lerp8(c00, c10, fy), lerp8(c01, c11, fy), fz);
}

// trilinearFromPairs on uint8 voxels of a blocked copy (dx = 1, dy = kBlockEdge, dz =
// kBlockEdge²): each lane's four pairs, at q, q + 9, q + 81 and q + 90, are read from one
// address, with the same values and interpolation. Inlined into the step, as marchStep is.
PENUMBRA_FORCEINLINE __m256 blockedByteTrilinear(const uint8_t* blocks, __m256i q, __m256 fx,
                                                 __m256 fy, __m256 fz) {
    constexpr int dy = kBlockEdge, dz = kBlockEdge * kBlockEdge;
    alignas(32) int at[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(at), q);
    const uint8_t* p = blocks + at[0];
    __m128i w00 = _mm_cvtsi32_si128(bytePair(p)), w10 = _mm_cvtsi32_si128(bytePair(p + dy)),
            w01 = _mm_cvtsi32_si128(bytePair(p + dz)),
            w11 = _mm_cvtsi32_si128(bytePair(p + dz + dy));
    auto insert = [&]<int lane>(std::integral_constant<int, lane>) {
        const uint8_t* l = blocks + at[lane];
        w00 = _mm_insert_epi16(w00, bytePair(l), lane);
        w10 = _mm_insert_epi16(w10, bytePair(l + dy), lane);
        w01 = _mm_insert_epi16(w01, bytePair(l + dz), lane);
        w11 = _mm_insert_epi16(w11, bytePair(l + dz + dy), lane);
    };
    insert(std::integral_constant<int, 1>{});
    insert(std::integral_constant<int, 2>{});
    insert(std::integral_constant<int, 3>{});
    insert(std::integral_constant<int, 4>{});
    insert(std::integral_constant<int, 5>{});
    insert(std::integral_constant<int, 6>{});
    insert(std::integral_constant<int, 7>{});
    __m256 first[4], second[4];
    bytePairsFromWords(w00, first[0], second[0]);
    bytePairsFromWords(w10, first[1], second[1]);
    bytePairsFromWords(w01, first[2], second[2]);
    bytePairsFromWords(w11, first[3], second[3]);
    return trilinearFromRows(first, second, fx, fy, fz);
}

// trilinearFromPairs on float voxels of a blocked copy, as blockedByteTrilinear: each lane's four
// pairs read with 64-bit loads from one address.
PENUMBRA_FORCEINLINE __m256 blockedFloatTrilinear(const float* blocks, __m256i q, __m256 fx,
                                                  __m256 fy, __m256 fz) {
    constexpr int dy = kBlockEdge, dz = kBlockEdge * kBlockEdge;
    alignas(32) int at[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(at), q);
    // Row `offset`'s pairs of lanes l and l + 1.
    auto two = [&](int l, int offset) {
        const __m128d first = _mm_castsi128_pd(
            _mm_loadl_epi64(reinterpret_cast<const __m128i*>(blocks + at[l] + offset)));
        return _mm_loadh_pd(first, reinterpret_cast<const double*>(blocks + at[l + 1] + offset));
    };
    __m256 first[4], second[4];
    constexpr int offsets[4] = {0, dy, dz, dz + dy};
    for (int r = 0; r < 4; ++r)
        floatPairsFromHalves(
            _mm256_castpd_ps(_mm256_set_m128d(two(2, offsets[r]), two(0, offsets[r]))),
            _mm256_castpd_ps(_mm256_set_m128d(two(6, offsets[r]), two(4, offsets[r]))), first[r],
            second[r]);
    return trilinearFromRows(first, second, fx, fy, fz);
}

// The trilinear value from the corner pairs at q, q + dy, q + dz and q + dz + dy, each read
// with loadFloatPairs or loadBytePairs and dx (trilinearFromRows).
template <typename Voxel, typename Base>
inline __m256 trilinearFromPairs(const Base& base, __m256i q, __m256i dx, __m256i dy, __m256i dz,
                                 __m256 fx, __m256 fy, __m256 fz) {
    auto pairs = [&](__m256i at, __m256& a0, __m256& a1) {
        if constexpr (std::is_same_v<Voxel, float>)
            loadFloatPairs(base, at, dx, a0, a1);
        else
            loadBytePairs(base, at, dx, a0, a1);
    };
    const __m256i qdz = _mm256_add_epi32(q, dz);
    __m256 first[4], second[4];
    pairs(q, first[0], second[0]);
    pairs(_mm256_add_epi32(q, dy), first[1], second[1]);
    pairs(qdz, first[2], second[2]);
    pairs(_mm256_add_epi32(qdz, dy), first[3], second[3]);
    return trilinearFromRows(first, second, fx, fy, fz);
}

// Entries ti and ti + 1 of the RGBA table for each lane (8 consecutive floats from 4·ti), with 8
// loads and an 8 × 8 transpose instead of 8 gathers: out[c] holds channel c of entry ti (c < 4)
// and of entry ti + 1 (c ≥ 4). The same values the gathers would read. Inlined (as marchStep
// is) so that its loads and shuffles interleave with the other group's work.
PENUMBRA_FORCEINLINE void loadTablePairs(const float* entries, __m256i base, __m256 out[8]) {
    alignas(32) int index[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(index), base);
    __m256 row[8];
    for (int l = 0; l < 8; ++l) row[l] = _mm256_loadu_ps(entries + index[l]);
    __m256 t[8], u[8];
    for (int l = 0; l < 8; l += 2) {
        t[l] = _mm256_unpacklo_ps(row[l], row[l + 1]);
        t[l + 1] = _mm256_unpackhi_ps(row[l], row[l + 1]);
    }
    for (int l = 0; l < 8; l += 4) {
        u[l] = _mm256_shuffle_ps(t[l], t[l + 2], _MM_SHUFFLE(1, 0, 1, 0));
        u[l + 1] = _mm256_shuffle_ps(t[l], t[l + 2], _MM_SHUFFLE(3, 2, 3, 2));
        u[l + 2] = _mm256_shuffle_ps(t[l + 1], t[l + 3], _MM_SHUFFLE(1, 0, 1, 0));
        u[l + 3] = _mm256_shuffle_ps(t[l + 1], t[l + 3], _MM_SHUFFLE(3, 2, 3, 2));
    }
    for (int c = 0; c < 4; ++c) {
        out[c] = _mm256_permute2f128_ps(u[c], u[c + 4], 0x20);
        out[c + 4] = _mm256_permute2f128_ps(u[c], u[c + 4], 0x31);
    }
}

}  // namespace

namespace {

// What every group of a march shares: the volume, the table and the constants.
template <typename Voxel>
struct MarchContext {
    const Voxel* voxels;
    const float* entries;
    __m256 zero, one, maxX, maxY, maxZ, tfScale, tfOffset, tfMax, ambient, terminationAlpha;
    __m256i nx, ny, nz, strideY, strideZ, oneI, tfLastPair;
    __m256i clearFrom, clearTo;  // TableAccess's run of transparent entry pairs
    int earlyTermination;
    bool stopWhenTerminated;
    // Samples may lack data (a float32 volume not known to be finite): those lanes are
    // transparent, as classify() makes them.
    bool noData;
    __m256 magnitude, largest;  // |x| mask, and the largest finite float
};

// A sample position clamped to the volume (VolumeSampler's clamp to edge): its cell (x0, y0, z0)
// and the trilinear weights within it.
template <typename Voxel>
inline void clampedCell(const MarchContext<Voxel>& c, __m256 ux, __m256 uy, __m256 uz, __m256i& x0,
                        __m256i& y0, __m256i& z0, __m256& fx, __m256& fy, __m256& fz) {
    const __m256 x = _mm256_min_ps(_mm256_max_ps(ux, c.zero), c.maxX);
    const __m256 y = _mm256_min_ps(_mm256_max_ps(uy, c.zero), c.maxY);
    const __m256 z = _mm256_min_ps(_mm256_max_ps(uz, c.zero), c.maxZ);
    x0 = _mm256_cvttps_epi32(x), y0 = _mm256_cvttps_epi32(y), z0 = _mm256_cvttps_epi32(z);
    fx = _mm256_sub_ps(x, _mm256_cvtepi32_ps(x0));
    fy = _mm256_sub_ps(y, _mm256_cvtepi32_ps(y0));
    fz = _mm256_sub_ps(z, _mm256_cvtepi32_ps(z0));
}

// VolumeSampler on a volume in memory, for G groups at their sample positions.
template <typename Voxel>
struct InCoreVectorSampler {
    template <int G>
    void sample(const MarchContext<Voxel>& c, std::size_t, int, const __m256*, const __m256* uxs,
                const __m256* uys, const __m256* uzs, const __m256i*, __m256* sample) const {
        __m256i p[G], dx[G], dy[G], dz[G];
        __m256 fx[G], fy[G], fz[G];
        for (int u = 0; u < G; ++u) {
            __m256i x0, y0, z0;
            clampedCell(c, uxs[u], uys[u], uzs[u], x0, y0, z0, fx[u], fy[u], fz[u]);
            dx[u] =
                _mm256_and_si256(_mm256_cmpgt_epi32(c.nx, _mm256_add_epi32(x0, c.oneI)), c.oneI);
            dy[u] =
                _mm256_and_si256(_mm256_cmpgt_epi32(c.ny, _mm256_add_epi32(y0, c.oneI)), c.strideY);
            dz[u] =
                _mm256_and_si256(_mm256_cmpgt_epi32(c.nz, _mm256_add_epi32(z0, c.oneI)), c.strideZ);
            p[u] = _mm256_add_epi32(_mm256_add_epi32(x0, _mm256_mullo_epi32(y0, c.strideY)),
                                    _mm256_mullo_epi32(z0, c.strideZ));
        }
        const auto base = [&](int) { return c.voxels; };
        for (int u = 0; u < G; ++u)
            sample[u] =
                trilinearFromPairs<Voxel>(base, p[u], dx[u], dy[u], dz[u], fx[u], fy[u], fz[u]);
    }
};

// InCoreVectorSampler on the volume's blocked copy (BlockedVolume): the same clamped position,
// cell and weights, the corners from the cell's block (which holds the clamp to edge), the same
// interpolation; so the same values bit for bit.
template <typename Voxel>
struct BlockedVectorSampler {
    const Voxel* blocks;
    __m256i blocksX, blocksY, cellMask;
    template <int G>
    void sample(const MarchContext<Voxel>& c, std::size_t, int, const __m256*, const __m256* uxs,
                const __m256* uys, const __m256* uzs, const __m256i*, __m256* sample) const {
        constexpr int shift = 3;
        static_assert(kBlockCells == 1 << shift);
        __m256i q[G];
        __m256 fx[G], fy[G], fz[G];
        for (int u = 0; u < G; ++u) {
            __m256i x0, y0, z0;
            clampedCell(c, uxs[u], uys[u], uzs[u], x0, y0, z0, fx[u], fy[u], fz[u]);
            const __m256i block = _mm256_add_epi32(
                _mm256_mullo_epi32(
                    _mm256_add_epi32(_mm256_mullo_epi32(_mm256_srli_epi32(z0, shift), blocksY),
                                     _mm256_srli_epi32(y0, shift)),
                    blocksX),
                _mm256_srli_epi32(x0, shift));
            const __m256i lx = _mm256_and_si256(x0, cellMask), ly = _mm256_and_si256(y0, cellMask),
                          lz = _mm256_and_si256(z0, cellMask);
            // lx + 9·ly + 81·lz, 9 = 8 + 1 and 81 = 64 + 16 + 1
            const __m256i local = _mm256_add_epi32(
                _mm256_add_epi32(lx, _mm256_add_epi32(_mm256_slli_epi32(ly, 3), ly)),
                _mm256_add_epi32(
                    _mm256_add_epi32(_mm256_slli_epi32(lz, 6), _mm256_slli_epi32(lz, 4)), lz));
            q[u] =
                _mm256_add_epi32(_mm256_mullo_epi32(block, _mm256_set1_epi32(kBlockVoxels)), local);
        }
        // Every corner pair is (q, q + 1): the block holds the clamp to edge.
        for (int u = 0; u < G; ++u)
            if constexpr (std::is_same_v<Voxel, uint8_t>)
                sample[u] = blockedByteTrilinear(blocks, q[u], fx[u], fy[u], fz[u]);
            else
                sample[u] = blockedFloatTrilinear(blocks, q[u], fx[u], fy[u], fz[u]);
    }
};

// One sample of every lane of G groups at step k: samplePosition, the sampler (VolumeSampler or
// BrickedSampler), classify() and composite(), as the scalar code does them. The G groups'
// operations are independent and written stage by stage, so that the core overlaps one group's
// gathers with another's arithmetic: a single group's step is one long chain of dependent
// latencies. Always inlined into the interval loop, whose rays then stay in registers instead
// of passing through memory at every step (GCC 12 kept it out of line: 5 % more instructions
// in a frame at 256³, docs/performance.md).
template <typename Voxel, int G, typename Sampler>
PENUMBRA_FORCEINLINE void marchStep(const MarchContext<Voxel>& c, const Sampler& sampler,
                                    std::size_t i, int k, const __m256i* first, const __m256i* last,
                                    const __m256i* hasSteps, const __m256* ox, const __m256* oy,
                                    const __m256* oz, const __m256* sx, const __m256* sy,
                                    const __m256* sz, const __m256* visibility, __m256* r,
                                    __m256* g, __m256* b, __m256* a, __m256i* terminated,
                                    __m256* transmittance, uint64_t& samples) {
    const __m256i kv = _mm256_set1_epi32(k);
    const __m256 kf = _mm256_set1_ps(static_cast<float>(k));
    __m256i active[G];
    __m256 ux[G], uy[G], uz[G];
    for (int u = 0; u < G; ++u) {
        active[u] = _mm256_andnot_si256(
            _mm256_or_si256(_mm256_cmpgt_epi32(first[u], kv), _mm256_cmpgt_epi32(kv, last[u])),
            hasSteps[u]);
        // samplePosition
        ux[u] = _mm256_add_ps(ox[u], _mm256_mul_ps(sx[u], kf));
        uy[u] = _mm256_add_ps(oy[u], _mm256_mul_ps(sy[u], kf));
        uz[u] = _mm256_add_ps(oz[u], _mm256_mul_ps(sz[u], kf));
    }
    // The lanes whose sample is used: in emission-absorption a terminated ray has stopped (the
    // scalar loop breaks there), so a bricked sampler must neither read nor report for it.
    __m256i sampled[G];
    for (int u = 0; u < G; ++u)
        sampled[u] =
            c.stopWhenTerminated ? _mm256_andnot_si256(terminated[u], active[u]) : active[u];
    __m256 sample[G];
    sampler.template sample<G>(c, i, k, &kf, ux, uy, uz, sampled, sample);
    for (int u = 0; u < G; ++u) {
        // classify()
        __m256 tx = _mm256_add_ps(_mm256_mul_ps(sample[u], c.tfScale), c.tfOffset);
        __m256 lacking = c.zero;  // lanes whose sample has no data (hasData)
        if (c.noData) {
            lacking = _mm256_cmp_ps(_mm256_and_ps(tx, c.magnitude), c.largest, _CMP_NLE_UQ);
            tx = _mm256_andnot_ps(lacking, tx);
        }
        tx = _mm256_min_ps(_mm256_max_ps(tx, c.zero), c.tfMax);
        const __m256i ti = _mm256_min_epi32(_mm256_cvttps_epi32(tx), c.tfLastPair);
        // composite() for active lanes that have not terminated.
        const __m256 compositing =
            _mm256_castsi256_ps(_mm256_andnot_si256(terminated[u], active[u]));
        samples +=
            static_cast<uint64_t>(__builtin_popcount(static_cast<unsigned>(_mm256_movemask_ps(
                c.stopWhenTerminated ? compositing : _mm256_castsi256_ps(active[u])))));
        // Where every active lane reads a transparent pair (TableAccess), α = 0 exactly: the
        // composite adds 0 to each channel and (1 − α) is 1, so the table is not read. About half
        // of the groups' samples on bench_render's scene (docs/performance.md).
        const __m256i clear = _mm256_andnot_si256(
            _mm256_or_si256(_mm256_cmpgt_epi32(c.clearFrom, ti), _mm256_cmpgt_epi32(ti, c.clearTo)),
            active[u]);
        if (_mm256_movemask_ps(_mm256_castsi256_ps(clear)) ==
            _mm256_movemask_ps(_mm256_castsi256_ps(active[u])))
            continue;
        const __m256 t = _mm256_sub_ps(tx, _mm256_cvtepi32_ps(ti));
        __m256 entry[8];
        loadTablePairs(c.entries, _mm256_slli_epi32(ti, 2), entry);
        const __m256 sr = lerp8(entry[0], entry[4], t);
        const __m256 sg = lerp8(entry[1], entry[5], t);
        const __m256 sb = lerp8(entry[2], entry[6], t);
        const __m256 sa = _mm256_andnot_ps(lacking, lerp8(entry[3], entry[7], t));
        const __m256 w = _mm256_mul_ps(_mm256_sub_ps(c.one, a[u]), sa);
        const __m256 light = _mm256_mul_ps(_mm256_mul_ps(w, c.ambient), visibility[u]);
        r[u] = _mm256_blendv_ps(r[u], _mm256_add_ps(r[u], _mm256_mul_ps(sr, light)), compositing);
        g[u] = _mm256_blendv_ps(g[u], _mm256_add_ps(g[u], _mm256_mul_ps(sg, light)), compositing);
        b[u] = _mm256_blendv_ps(b[u], _mm256_add_ps(b[u], _mm256_mul_ps(sb, light)), compositing);
        a[u] = _mm256_blendv_ps(a[u], _mm256_add_ps(a[u], w), compositing);
        if (c.earlyTermination) {
            const __m256i reached =
                _mm256_castps_si256(_mm256_cmp_ps(a[u], c.terminationAlpha, _CMP_GE_OQ));
            terminated[u] = _mm256_or_si256(
                terminated[u], _mm256_and_si256(reached, _mm256_castps_si256(compositing)));
        }
        transmittance[u] = _mm256_blendv_ps(
            transmittance[u], _mm256_mul_ps(transmittance[u], _mm256_sub_ps(c.one, sa)),
            _mm256_castsi256_ps(active[u]));
    }
}

// Which lanes of G consecutive groups of 8 pixels from ray i (lanes at or past `count` masked
// out) have steps within [kA, kB], and the union of those steps.
template <int G>
struct IntervalLanes {
    __m256i first[G], last[G], hasSteps[G];
    int kMin = 0, kMax = -1;
    bool stepping = false;
};
template <int G>
inline void intervalLanes(const RayStates& rays, std::size_t i, const __m256i* valid, __m256i kAv,
                          __m256i kBv, IntervalLanes<G>& l) {
    int stepping = 0;
    for (int u = 0; u < G; ++u) {
        const std::size_t j = i + 8 * u;
        l.first[u] = _mm256_max_epi32(
            kAv, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(rays.kBegin.data() + j)));
        l.last[u] = _mm256_min_epi32(
            kBv, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(rays.kEnd.data() + j)));
        l.hasSteps[u] = _mm256_and_si256(
            valid[u],
            _mm256_andnot_si256(_mm256_cmpgt_epi32(l.first[u], l.last[u]), _mm256_set1_epi32(-1)));
        stepping |= _mm256_movemask_ps(_mm256_castsi256_ps(l.hasSteps[u])) << (8 * u);
    }
    l.stepping = stepping != 0;
    if (!l.stepping) return;
    // The union of the groups' steps: the lanes' earliest first and latest last step.
    const __m256i none = _mm256_set1_epi32(std::numeric_limits<int>::max());
    __m256i lowest = none, highest = _mm256_set1_epi32(std::numeric_limits<int>::min());
    for (int u = 0; u < G; ++u) {
        lowest = _mm256_min_epi32(lowest, _mm256_blendv_epi8(none, l.first[u], l.hasSteps[u]));
        highest = _mm256_max_epi32(
            highest, _mm256_blendv_epi8(_mm256_set1_epi32(std::numeric_limits<int>::min()),
                                        l.last[u], l.hasSteps[u]));
    }
    __m128i low =
        _mm_min_epi32(_mm256_castsi256_si128(lowest), _mm256_extracti128_si256(lowest, 1));
    low = _mm_min_epi32(low, _mm_shuffle_epi32(low, _MM_SHUFFLE(1, 0, 3, 2)));
    low = _mm_min_epi32(low, _mm_shuffle_epi32(low, _MM_SHUFFLE(2, 3, 0, 1)));
    __m128i high =
        _mm_max_epi32(_mm256_castsi256_si128(highest), _mm256_extracti128_si256(highest, 1));
    high = _mm_max_epi32(high, _mm_shuffle_epi32(high, _MM_SHUFFLE(1, 0, 3, 2)));
    high = _mm_max_epi32(high, _mm_shuffle_epi32(high, _MM_SHUFFLE(2, 3, 0, 1)));
    l.kMin = _mm_cvtsi128_si32(low), l.kMax = _mm_cvtsi128_si32(high);
}

// The rays of G consecutive groups: what a march reads and composites, in registers.
template <int G>
struct GroupRays {
    __m256 ox[G], oy[G], oz[G], sx[G], sy[G], sz[G], r[G], g[G], b[G], a[G];
    __m256i terminated[G];
};
template <int G>
inline void loadRays(const RayStates& rays, std::size_t i, GroupRays<G>& s) {
    for (int u = 0; u < G; ++u) {
        const std::size_t j = i + 8 * u;
        s.ox[u] = _mm256_loadu_ps(rays.ox.data() + j),
        s.oy[u] = _mm256_loadu_ps(rays.oy.data() + j),
        s.oz[u] = _mm256_loadu_ps(rays.oz.data() + j);
        s.sx[u] = _mm256_loadu_ps(rays.sx.data() + j),
        s.sy[u] = _mm256_loadu_ps(rays.sy.data() + j),
        s.sz[u] = _mm256_loadu_ps(rays.sz.data() + j);
        s.r[u] = _mm256_loadu_ps(rays.r.data() + j), s.g[u] = _mm256_loadu_ps(rays.g.data() + j),
        s.b[u] = _mm256_loadu_ps(rays.b.data() + j), s.a[u] = _mm256_loadu_ps(rays.a.data() + j);
        s.terminated[u] = _mm256_cmpgt_epi32(
            _mm256_loadu_si256(reinterpret_cast<const __m256i*>(rays.terminated.data() + j)),
            _mm256_setzero_si256());
    }
}
// Stores the accumulators of group u (whole: plain stores, which cost many times less than
// masked ones on some CPUs; else the valid lanes only), and `out`, if not null, from `values`.
template <int G>
inline void storeGroup(RayStates& rays, std::size_t i, int u, bool whole, __m256i valid,
                       const GroupRays<G>& s, float* out, __m256 values) {
    const std::size_t j = i + 8 * u;
    const __m256i terminatedOut = _mm256_and_si256(s.terminated[u], _mm256_set1_epi32(1));
    if (whole) {
        _mm256_storeu_ps(rays.r.data() + j, s.r[u]);
        _mm256_storeu_ps(rays.g.data() + j, s.g[u]);
        _mm256_storeu_ps(rays.b.data() + j, s.b[u]);
        _mm256_storeu_ps(rays.a.data() + j, s.a[u]);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(rays.terminated.data() + j), terminatedOut);
        if (out) _mm256_storeu_ps(out, values);
    } else {
        _mm256_maskstore_ps(rays.r.data() + j, valid, s.r[u]);
        _mm256_maskstore_ps(rays.g.data() + j, valid, s.g[u]);
        _mm256_maskstore_ps(rays.b.data() + j, valid, s.b[u]);
        _mm256_maskstore_ps(rays.a.data() + j, valid, s.a[u]);
        _mm256_maskstore_epi32(rays.terminated.data() + j, valid, terminatedOut);
        if (out) _mm256_maskstore_ps(out, valid, values);
    }
}

// The steps of l (one interval's) for G groups whose rays are in s, with V = visibility;
// multiplies each lane's Π(1 − α) into transmittance.
template <typename Voxel, int G, typename Sampler>
inline uint64_t marchLanes(const MarchContext<Voxel>& c, const Sampler& sampler, std::size_t i,
                           const IntervalLanes<G>& l, GroupRays<G>& s, const __m256* visibility,
                           __m256* transmittance) {
    uint64_t samples = 0;
    for (int k = l.kMin; k <= l.kMax; ++k) {
        marchStep<Voxel, G>(c, sampler, i, k, l.first, l.last, l.hasSteps, s.ox, s.oy, s.oz, s.sx,
                            s.sy, s.sz, visibility, s.r, s.g, s.b, s.a, s.terminated, transmittance,
                            samples);
        // EA: the groups are done once each lane has terminated or passed its last step.
        if (c.stopWhenTerminated && (k & 7) == 7) {
            const __m256i kv = _mm256_set1_epi32(k);
            __m256i pending = _mm256_setzero_si256();
            for (int u = 0; u < G; ++u)
                pending = _mm256_or_si256(
                    pending,
                    _mm256_and_si256(
                        _mm256_andnot_si256(s.terminated[u], _mm256_cmpgt_epi32(l.last[u], kv)),
                        l.hasSteps[u]));
            if (_mm256_testz_si256(pending, pending)) break;
        }
    }
    return samples;
}

template <int G>
inline void validLanes(int count, __m256i* valid) {
    const __m256i laneIndex = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    // Lanes beyond the range belong to someone else: masked out of every step and store.
    for (int u = 0; u < G; ++u)
        valid[u] = _mm256_cmpgt_epi32(_mm256_set1_epi32(count - 8 * u), laneIndex);
}

// G consecutive groups of 8 pixels from ray i (lanes at or past `count` masked out), marched
// over the union of their steps within [kA, kB].
template <typename Voxel, int G, typename Sampler>
inline uint64_t marchGroups(const MarchContext<Voxel>& c, const Sampler& sampler, RayStates& rays,
                            std::size_t i, int count, __m256i kAv, __m256i kBv,
                            const float* visibilityIn, float* transmittanceOut) {
    __m256i valid[G];
    validLanes<G>(count, valid);
    IntervalLanes<G> lanes;
    intervalLanes<G>(rays, i, valid, kAv, kBv, lanes);
    if (!lanes.stepping) return 0;
    GroupRays<G> s;
    loadRays<G>(rays, i, s);
    __m256 visibility[G], transmittance[G];
    for (int u = 0; u < G; ++u) {
        visibility[u] = visibilityIn ? _mm256_loadu_ps(visibilityIn + 8 * u) : c.one;
        transmittance[u] = c.one;
    }
    const uint64_t samples =
        marchLanes<Voxel, G>(c, sampler, i, lanes, s, visibility, transmittance);
    for (int u = 0; u < G; ++u)
        storeGroup<G>(rays, i, u, count - 8 * u >= 8, valid[u], s,
                      transmittanceOut ? transmittanceOut + 8 * u : nullptr, transmittance[u]);
    return samples;
}

// Intervals m and m + 1 of G consecutive groups of 8 pixels from ray i (x, row y) in one visit:
// the march of interval m (steps [kA, kB], V = B_m), the occlusion update B_{m+1} of these pixels
// from B_m and that march's transmittance, written to B_{m+1}, and the march of interval m + 1
// (steps [kA2, kB2]) with V = the entries just computed. Writes interval m + 1's transmittance.
template <typename Voxel, int G, typename Sampler>
inline uint64_t marchPairGroups(const MarchContext<Voxel>& c, const Sampler& sampler,
                                RayStates& rays, std::size_t i, int count, __m256i kAv, __m256i kBv,
                                __m256i kA2v, __m256i kB2v, const PairUpdate& p,
                                const OcclusionConstants& oc, __m256 zStep, int x,
                                float* transmittanceOut) {
    __m256i valid[G];
    validLanes<G>(count, valid);
    IntervalLanes<G> lanesM, lanesM1;
    intervalLanes<G>(rays, i, valid, kAv, kBv, lanesM);
    intervalLanes<G>(rays, i, valid, kA2v, kB2v, lanesM1);
    GroupRays<G> s;
    const bool marching = lanesM.stepping || lanesM1.stepping;
    if (marching) loadRays<G>(rays, i, s);
    const std::size_t row = static_cast<std::size_t>(p.y) * p.frame->width;
    __m256 visibility[G], transmittance[G];
    for (int u = 0; u < G; ++u) {
        visibility[u] = _mm256_loadu_ps(p.current + row + x + 8 * u);
        transmittance[u] = c.one;
    }
    uint64_t samples = 0;
    if (lanesM.stepping)
        samples += marchLanes<Voxel, G>(c, sampler, i, lanesM, s, visibility, transmittance);
    for (int u = 0; u < G; ++u) {
        const int gx = x + 8 * u;
        if (onesGroup(p.extents, gx, transmittance[u], c.one)) {
            visibility[u] = c.one;
        } else {
            const __m256 z =
                depthAtStep(rays.z0.data() + i + 8 * u, rays.zs.data() + i + 8 * u, zStep);
            visibility[u] =
                interiorOcclusionGroup(*p.frame, oc, p.current, p.y, gx, z, transmittance[u]);
            noteWritten(p.extents, gx, visibility[u], c.one,
                        _mm256_movemask_ps(_mm256_castsi256_ps(valid[u])));
        }
        float* out = p.next + row + gx;
        if (count - 8 * u >= 8)
            _mm256_storeu_ps(out, visibility[u]);
        else
            _mm256_maskstore_ps(out, valid[u], visibility[u]);
        transmittance[u] = c.one;
    }
    if (lanesM1.stepping)
        samples += marchLanes<Voxel, G>(c, sampler, i, lanesM1, s, visibility, transmittance);
    for (int u = 0; u < G; ++u) {
        const bool whole = count - 8 * u >= 8;
        if (marching)
            storeGroup<G>(rays, i, u, whole, valid[u], s, transmittanceOut + 8 * u,
                          transmittance[u]);
        else if (whole)
            _mm256_storeu_ps(transmittanceOut + 8 * u, transmittance[u]);
        else
            _mm256_maskstore_ps(transmittanceOut + 8 * u, valid[u], transmittance[u]);
    }
    return samples;
}

// BrickedSampler for G groups: per lane, the wanted level from the pixel footprint, the level's
// coordinates, clamp to edge and trilinear weights as the scalar code computes them, and the 8
// corners from the brick that holds them. A lane whose brick is missing is flagged and tried
// again one level coarser, as the scalar sampler does; a lane whose corners straddle bricks, or
// whose x-pair read would start before its brick (a brick one voxel wide at the level's far
// edge), takes the scalar sampler's value from that level on.
template <typename Voxel>
class BrickedVectorSampler {
  public:
    explicit BrickedVectorSampler(const BrickAccess& b) : b_(b) {
        alignas(32) int nx[8] = {}, ny[8] = {}, nz[8] = {}, bx[8] = {}, by[8] = {}, offset[8] = {};
        alignas(32) float mx[8] = {}, my[8] = {}, mz[8] = {}, scale[8] = {};
        for (int k = 0; k < b.levels; ++k) {
            nx[k] = b.dims[k][0], ny[k] = b.dims[k][1], nz[k] = b.dims[k][2];
            mx[k] = static_cast<float>(nx[k] - 1), my[k] = static_cast<float>(ny[k] - 1),
            mz[k] = static_cast<float>(nz[k] - 1);
            bx[k] = b.bricks[k][0], by[k] = b.bricks[k][1], offset[k] = b.pageOffset[k];
            scale[k] = b.scale[k];
        }
        auto ints = [](const int* v) {
            return _mm256_load_si256(reinterpret_cast<const __m256i*>(v));
        };
        nx_ = ints(nx), ny_ = ints(ny), nz_ = ints(nz), bricksX_ = ints(bx), bricksY_ = ints(by);
        offset_ = ints(offset);
        maxX_ = _mm256_load_ps(mx), maxY_ = _mm256_load_ps(my), maxZ_ = _mm256_load_ps(mz);
        scale_ = _mm256_load_ps(scale);
        maxLevel_ = _mm256_set1_epi32(b.levels - 1);
        shift_ = _mm_cvtsi32_si128(b.brickShift);
        brickSize_ = _mm256_set1_epi32(1 << b.brickShift);
    }

    template <int G>
    void sample(const MarchContext<Voxel>& c, std::size_t i, int k, const __m256* kf,
                const __m256* uxs, const __m256* uys, const __m256* uzs, const __m256i* active,
                __m256* sample) const {
        for (int u = 0; u < G; ++u) {
            const std::size_t j = i + 8 * static_cast<std::size_t>(u);
            // levelFor(footprintAt + footprintPerStep · k)
            __m256i level = _mm256_setzero_si256();
            if (b_.footprintAt) {
                const __m256 footprint =
                    _mm256_add_ps(_mm256_loadu_ps(b_.footprintAt + j),
                                  _mm256_mul_ps(_mm256_loadu_ps(b_.footprintPerStep + j), *kf));
                const __m256i exponent = _mm256_sub_epi32(
                    _mm256_srli_epi32(_mm256_castps_si256(footprint), 23), _mm256_set1_epi32(127));
                const __m256 coarse = _mm256_cmp_ps(footprint, _mm256_set1_ps(2.0f), _CMP_GE_OQ);
                level = _mm256_and_si256(_mm256_min_epi32(exponent, maxLevel_),
                                         _mm256_castps_si256(coarse));
            }
            alignas(32) float values[8] = {};
            int pending = _mm256_movemask_ps(_mm256_castsi256_ps(active[u]));
            for (bool wanted = true; pending; wanted = false) {
                const Lookup at = lookup(c, uxs[u], uys[u], uzs[u], level);
                alignas(32) int pageIndex[8];
                _mm256_store_si256(reinterpret_cast<__m256i*>(pageIndex), at.page);
                const int good = _mm256_movemask_ps(_mm256_castsi256_ps(at.good));
                alignas(32) int levels[8];
                _mm256_store_si256(reinterpret_cast<__m256i*>(levels), level);
                int vectorMask = 0, missing = 0;
                const Voxel* base[8];
                for (int lane = 0; lane < 8; ++lane) {
                    base[lane] = kDummy;
                    if (!(pending >> lane & 1)) continue;
                    if (!(good >> lane & 1)) {  // corners in several bricks: the scalar code
                        values[lane] = b_.fallback(b_.context, j + static_cast<std::size_t>(lane),
                                                   k, levels[lane], wanted);
                        continue;
                    }
                    const void* p = b_.pages[pageIndex[lane]];
                    if (!p) {
                        if (wanted) {
                            std::atomic<uint8_t>& flag = b_.missingFlags[pageIndex[lane]];
                            if (flag.load(std::memory_order_relaxed) == 0)
                                flag.store(2, std::memory_order_relaxed);
                            ++*b_.coarserSamples;
                        }
                        missing |= 1 << lane;
                        continue;
                    }
                    base[lane] = static_cast<const Voxel*>(p);
                    vectorMask |= 1 << lane;
                    std::atomic<uint8_t>& used = b_.usedFlags[pageIndex[lane]];
                    if (used.load(std::memory_order_relaxed) == 0)
                        used.store(1, std::memory_order_relaxed);
                }
                if (vectorMask) {
                    const __m256 v = trilinear(c, at, vectorMask, base);
                    const __m256 chosen = _mm256_castsi256_ps(laneMask(vectorMask));
                    _mm256_store_ps(values, _mm256_blendv_ps(_mm256_load_ps(values), v, chosen));
                }
                pending = missing;  // one level coarser (the coarsest is resident whole)
                level = _mm256_min_epi32(_mm256_add_epi32(level, c.oneI), maxLevel_);
            }
            sample[u] = _mm256_load_ps(values);
        }
    }

  private:
    static inline const Voxel kDummy[8] = {};  // what lanes left out read (and then discard)

    static __m256i laneMask(int mask) {
        return _mm256_cmpgt_epi32(_mm256_and_si256(_mm256_set1_epi32(mask),
                                                   _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128)),
                                  _mm256_setzero_si256());
    }

    // Where each lane's sample lies at its level: weights, the brick's page and local offset,
    // and whether one brick holds all 8 corners (with a safe x-pair read).
    struct Lookup {
        __m256 fx, fy, fz;
        __m256i page, offset, sx, dy, dz, good;
    };

    Lookup lookup(const MarchContext<Voxel>& c, __m256 ux, __m256 uy, __m256 uz,
                  __m256i level) const {
        const __m256 half = _mm256_set1_ps(0.5f);
        const __m256 coarser =
            _mm256_castsi256_ps(_mm256_cmpgt_epi32(level, _mm256_setzero_si256()));
        const __m256 scale = _mm256_permutevar8x32_ps(scale_, level);
        auto toLevel = [&](__m256 v) {
            return _mm256_blendv_ps(
                v, _mm256_sub_ps(_mm256_mul_ps(_mm256_add_ps(v, half), scale), half), coarser);
        };
        const __m256 x = _mm256_min_ps(_mm256_max_ps(toLevel(ux), c.zero),
                                       _mm256_permutevar8x32_ps(maxX_, level));
        const __m256 y = _mm256_min_ps(_mm256_max_ps(toLevel(uy), c.zero),
                                       _mm256_permutevar8x32_ps(maxY_, level));
        const __m256 z = _mm256_min_ps(_mm256_max_ps(toLevel(uz), c.zero),
                                       _mm256_permutevar8x32_ps(maxZ_, level));
        const __m256i x0 = _mm256_cvttps_epi32(x), y0 = _mm256_cvttps_epi32(y),
                      z0 = _mm256_cvttps_epi32(z);
        const __m256i nx = _mm256_permutevar8x32_epi32(nx_, level),
                      ny = _mm256_permutevar8x32_epi32(ny_, level),
                      nz = _mm256_permutevar8x32_epi32(nz_, level);
        const __m256i hasX = _mm256_cmpgt_epi32(nx, _mm256_add_epi32(x0, c.oneI)),
                      hasY = _mm256_cmpgt_epi32(ny, _mm256_add_epi32(y0, c.oneI)),
                      hasZ = _mm256_cmpgt_epi32(nz, _mm256_add_epi32(z0, c.oneI));
        Lookup at;
        at.fx = _mm256_sub_ps(x, _mm256_cvtepi32_ps(x0));
        at.fy = _mm256_sub_ps(y, _mm256_cvtepi32_ps(y0));
        at.fz = _mm256_sub_ps(z, _mm256_cvtepi32_ps(z0));
        // The brick of corner (x0, y0, z0), and whether the far corners share it.
        const __m256i bx = _mm256_srl_epi32(x0, shift_), by = _mm256_srl_epi32(y0, shift_),
                      bz = _mm256_srl_epi32(z0, shift_);
        at.sx = _mm256_and_si256(hasX, c.oneI);
        const __m256i sy = _mm256_and_si256(hasY, c.oneI), sz = _mm256_and_si256(hasZ, c.oneI);
        const __m256i sameBrick = _mm256_and_si256(
            _mm256_and_si256(
                _mm256_cmpeq_epi32(bx, _mm256_srl_epi32(_mm256_add_epi32(x0, at.sx), shift_)),
                _mm256_cmpeq_epi32(by, _mm256_srl_epi32(_mm256_add_epi32(y0, sy), shift_))),
            _mm256_cmpeq_epi32(bz, _mm256_srl_epi32(_mm256_add_epi32(z0, sz), shift_)));
        at.page = _mm256_add_epi32(
            _mm256_permutevar8x32_epi32(offset_, level),
            _mm256_add_epi32(
                _mm256_mullo_epi32(
                    _mm256_add_epi32(
                        _mm256_mullo_epi32(bz, _mm256_permutevar8x32_epi32(bricksY_, level)), by),
                    _mm256_permutevar8x32_epi32(bricksX_, level)),
                bx));
        // Local coordinates and the brick's extent (smaller at the level's far edges).
        const __m256i lx = _mm256_sub_epi32(x0, _mm256_sll_epi32(bx, shift_)),
                      ly = _mm256_sub_epi32(y0, _mm256_sll_epi32(by, shift_)),
                      lz = _mm256_sub_epi32(z0, _mm256_sll_epi32(bz, shift_));
        const __m256i ex =
            _mm256_min_epi32(brickSize_, _mm256_sub_epi32(nx, _mm256_sll_epi32(bx, shift_)));
        const __m256i ey =
            _mm256_min_epi32(brickSize_, _mm256_sub_epi32(ny, _mm256_sll_epi32(by, shift_)));
        const __m256i strideY = ex, strideZ = _mm256_mullo_epi32(ex, ey);
        at.offset = _mm256_add_epi32(_mm256_add_epi32(lx, _mm256_mullo_epi32(ly, strideY)),
                                     _mm256_mullo_epi32(lz, strideZ));
        at.dy = _mm256_and_si256(hasY, strideY);
        at.dz = _mm256_and_si256(hasZ, strideZ);
        // A pair is read at q + dx − 1: before the brick where dx = 0 and lx = 0.
        const __m256i safePair =
            _mm256_or_si256(hasX, _mm256_cmpgt_epi32(lx, _mm256_setzero_si256()));
        at.good = _mm256_and_si256(sameBrick, safePair);
        return at;
    }

    // The trilinear value of the lanes in `mask` from their bricks `base`; the other lanes read
    // kDummy.
    __m256 trilinear(const MarchContext<Voxel>& c, const Lookup& at, int mask,
                     const Voxel* const* base) const {
        const __m256i read = laneMask(mask);
        const __m256i p = _mm256_blendv_epi8(c.oneI, at.offset, read);
        const __m256i dx = _mm256_blendv_epi8(c.oneI, at.sx, read);
        const __m256i dy = _mm256_and_si256(at.dy, read), dz = _mm256_and_si256(at.dz, read);
        const auto laneBase = [&](int lane) { return base[lane]; };
        return trilinearFromPairs<Voxel>(laneBase, p, dx, dy, dz, at.fx, at.fy, at.fz);
    }

    const BrickAccess& b_;
    __m256i nx_, ny_, nz_, bricksX_, bricksY_, offset_, maxLevel_, brickSize_;
    __m256 maxX_, maxY_, maxZ_, scale_;
    __m128i shift_;
};

template <typename Voxel>
MarchContext<Voxel> marchContext(const VolumeAccess& volume, const TableAccess& table,
                                 float ambient, int earlyTermination, bool stopWhenTerminated) {
    MarchContext<Voxel> c;
    c.voxels = static_cast<const Voxel*>(volume.voxels);
    c.entries = table.entries;
    c.zero = _mm256_setzero_ps(), c.one = _mm256_set1_ps(1.0f);
    c.maxX = _mm256_set1_ps(static_cast<float>(volume.nx - 1));
    c.maxY = _mm256_set1_ps(static_cast<float>(volume.ny - 1));
    c.maxZ = _mm256_set1_ps(static_cast<float>(volume.nz - 1));
    c.nx = _mm256_set1_epi32(volume.nx), c.ny = _mm256_set1_epi32(volume.ny),
    c.nz = _mm256_set1_epi32(volume.nz);
    c.strideY = _mm256_set1_epi32(volume.strideY), c.strideZ = _mm256_set1_epi32(volume.strideZ);
    c.oneI = _mm256_set1_epi32(1);
    c.tfScale = _mm256_set1_ps(table.scale), c.tfOffset = _mm256_set1_ps(table.offset);
    c.tfMax = _mm256_set1_ps(static_cast<float>(table.count - 1));
    c.tfLastPair = _mm256_set1_epi32(table.count - 2);
    c.clearFrom = _mm256_set1_epi32(table.clearFrom), c.clearTo = _mm256_set1_epi32(table.clearTo);
    c.ambient = _mm256_set1_ps(ambient);
    c.terminationAlpha = _mm256_set1_ps(kTerminationAlpha);
    c.earlyTermination = earlyTermination;
    c.stopWhenTerminated = stopWhenTerminated;
    c.noData = std::is_same_v<Voxel, float> && !volume.allFinite;
    c.magnitude = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
    c.largest = _mm256_set1_ps(std::numeric_limits<float>::max());
    return c;
}

// The groups of pixels [begin, begin + count): two at a time while both are whole, then one.
template <typename Voxel, typename Sampler>
uint64_t marchRange(const MarchContext<Voxel>& c, const Sampler& sampler, RayStates& rays,
                    std::size_t begin, int count, int kA, int kB, const float* visibilityIn,
                    float* transmittanceOut) {
    const __m256i kAv = _mm256_set1_epi32(kA), kBv = _mm256_set1_epi32(kB);
    auto visibility = [&](int group) { return visibilityIn ? visibilityIn + group : nullptr; };
    auto transmittance = [&](int group) {
        return transmittanceOut ? transmittanceOut + group : nullptr;
    };
    uint64_t samples = 0;
    int group = 0;
    for (; group + 16 <= count; group += 16)
        samples +=
            marchGroups<Voxel, 2>(c, sampler, rays, begin + static_cast<std::size_t>(group),
                                  count - group, kAv, kBv, visibility(group), transmittance(group));
    for (; group < count; group += 8)
        samples +=
            marchGroups<Voxel, 1>(c, sampler, rays, begin + static_cast<std::size_t>(group),
                                  count - group, kAv, kBv, visibility(group), transmittance(group));
    return samples;
}

// marchPairGroups over pixels [begin, begin + count) (x from x0): two groups at a time while both
// are whole, then one.
template <typename Voxel, typename Sampler>
uint64_t marchPairRange(const MarchContext<Voxel>& c, const Sampler& sampler, RayStates& rays,
                        std::size_t begin, int count, int kA, int kB, int kA2, int kB2,
                        const PairUpdate& p, int x0, float* transmittanceOut) {
    const __m256i kAv = _mm256_set1_epi32(kA), kBv = _mm256_set1_epi32(kB),
                  kA2v = _mm256_set1_epi32(kA2), kB2v = _mm256_set1_epi32(kB2);
    const OcclusionConstants oc(*p.frame, p.y, p.pieces);
    const __m256 zStep = _mm256_set1_ps(p.zStep);
    uint64_t samples = 0;
    int group = 0;
    for (; group + 16 <= count; group += 16)
        samples += marchPairGroups<Voxel, 2>(c, sampler, rays, begin + group, count - group, kAv,
                                             kBv, kA2v, kB2v, p, oc, zStep, x0 + group,
                                             transmittanceOut + group);
    for (; group < count; group += 8)
        samples += marchPairGroups<Voxel, 1>(c, sampler, rays, begin + group, count - group, kAv,
                                             kBv, kA2v, kB2v, p, oc, zStep, x0 + group,
                                             transmittanceOut + group);
    return samples;
}

// march(sampler) with the vector sampler of an in-core volume: its blocked copy's where it has
// one, else the volume's own.
template <typename Voxel, typename March>
uint64_t withInCoreSampler(const VolumeAccess& volume, March&& march) {
    if (volume.blocked)
        return march(BlockedVectorSampler<Voxel>{
            static_cast<const Voxel*>(volume.blocked), _mm256_set1_epi32(volume.blocksX),
            _mm256_set1_epi32(volume.blocksY), _mm256_set1_epi32(kBlockCells - 1)});
    return march(InCoreVectorSampler<Voxel>{});
}

}  // namespace

template <typename Voxel>
uint64_t marchPairAvx2(const VolumeAccess& volume, const TableAccess& table, float ambient,
                       int earlyTermination, RayStates& rays, std::size_t begin, int count, int kA,
                       int kB, int kA2, int kB2, const PairUpdate& update, int x0,
                       float* transmittance) {
    const MarchContext<Voxel> c =
        marchContext<Voxel>(volume, table, ambient, earlyTermination, false);
    return withInCoreSampler<Voxel>(volume, [&](const auto& sampler) {
        return marchPairRange(c, sampler, rays, begin, count, kA, kB, kA2, kB2, update, x0,
                              transmittance);
    });
}
template uint64_t marchPairAvx2<uint8_t>(const VolumeAccess&, const TableAccess&, float, int,
                                         RayStates&, std::size_t, int, int, int, int, int,
                                         const PairUpdate&, int, float*);
template uint64_t marchPairAvx2<float>(const VolumeAccess&, const TableAccess&, float, int,
                                       RayStates&, std::size_t, int, int, int, int, int,
                                       const PairUpdate&, int, float*);

template <typename Voxel>
uint64_t marchRangeAvx2(const VolumeAccess& volume, const TableAccess& table, float ambient,
                        int earlyTermination, bool stopWhenTerminated, RayStates& rays,
                        std::size_t begin, int count, int kA, int kB, const float* visibilityIn,
                        float* transmittanceOut) {
    const MarchContext<Voxel> c =
        marchContext<Voxel>(volume, table, ambient, earlyTermination, stopWhenTerminated);
    return withInCoreSampler<Voxel>(volume, [&](const auto& sampler) {
        return marchRange(c, sampler, rays, begin, count, kA, kB, visibilityIn, transmittanceOut);
    });
}

template <typename Voxel>
uint64_t marchBrickedRangeAvx2(const BrickAccess& bricks, const TableAccess& table, float ambient,
                               int earlyTermination, bool stopWhenTerminated, RayStates& rays,
                               std::size_t begin, int count, int kA, int kB,
                               const float* visibilityIn, float* transmittanceOut) {
    const VolumeAccess none{nullptr, 2, 2, 2, 2, 4};
    const MarchContext<Voxel> c =
        marchContext<Voxel>(none, table, ambient, earlyTermination, stopWhenTerminated);
    return marchRange(c, BrickedVectorSampler<Voxel>(bricks), rays, begin, count, kA, kB,
                      visibilityIn, transmittanceOut);
}

template uint64_t marchBrickedRangeAvx2<uint8_t>(const BrickAccess&, const TableAccess&, float, int,
                                                 bool, RayStates&, std::size_t, int, int, int,
                                                 const float*, float*);
template uint64_t marchBrickedRangeAvx2<float>(const BrickAccess&, const TableAccess&, float, int,
                                               bool, RayStates&, std::size_t, int, int, int,
                                               const float*, float*);
template uint64_t marchRangeAvx2<uint8_t>(const VolumeAccess&, const TableAccess&, float, int, bool,
                                          RayStates&, std::size_t, int, int, int, const float*,
                                          float*);
template uint64_t marchRangeAvx2<float>(const VolumeAccess&, const TableAccess&, float, int, bool,
                                        RayStates&, std::size_t, int, int, int, const float*,
                                        float*);

}  // namespace penumbra::render::cpu
