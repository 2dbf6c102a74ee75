// Compiled with -mavx2 (and without FMA, which would change the rounding): called only when the
// CPU has AVX2.
#include <immintrin.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "OcclusionKernels.h"

namespace penumbra::render::cpu {

void interiorOcclusionRowAvx2(const FrameConstants& f, const float* current, float* next, int y,
                              int x0, int count, const float* zEye, const float* transmittance) {
    // The same operations, in the same order, as tapScale() and occlusionUpdate() (stencil
    // included).
    const __m256 row0Constant = _mm256_set1_ps(f.projRow0[0] + f.projRow0[1]);
    const __m256 row1Constant = _mm256_set1_ps(f.projRow1[0] + f.projRow1[1]);
    const __m256 row3Constant = _mm256_set1_ps(f.projRow3[0] + f.projRow3[1]);
    const __m256 row0z = _mm256_set1_ps(f.projRow0[2]), row1z = _mm256_set1_ps(f.projRow1[2]),
                 row3z = _mm256_set1_ps(f.projRow3[2]);
    const __m256 row0w = _mm256_set1_ps(f.projRow0[3]), row1w = _mm256_set1_ps(f.projRow1[3]),
                 row3w = _mm256_set1_ps(f.projRow3[3]);
    const __m256 halfWidth = _mm256_set1_ps(f.halfWidth), halfHeight = _mm256_set1_ps(f.halfHeight);
    const __m256 signFlip = _mm256_set1_ps(-0.0f);
    const __m256 eighth = _mm256_set1_ps(1.0f / kOcclusionTaps);
    const __m256 one = _mm256_set1_ps(1.0f), two = _mm256_set1_ps(2.0f);
    const __m256 tapAxisX = _mm256_set1_ps(f.tapX[0]), tapAxisY = _mm256_set1_ps(f.tapY[2]);
    const __m256 tapDiagonalX = _mm256_set1_ps(f.tapX[1]), tapDiagonalY = _mm256_set1_ps(f.tapY[1]);
    const __m256 py = _mm256_set1_ps(static_cast<float>(y));
    const __m256i width = _mm256_set1_epi32(f.width);
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    auto lerp = [](__m256 a, __m256 b, __m256 t) {
        return _mm256_add_ps(a, _mm256_mul_ps(t, _mm256_sub_ps(b, a)));
    };
    for (int group = 0; group < count; group += 8) {
        const int x = x0 + group;
        const __m256 z = _mm256_loadu_ps(zEye + group);
        const __m256 xd =
            _mm256_add_ps(_mm256_add_ps(row0Constant, _mm256_mul_ps(row0z, z)), row0w);
        const __m256 yd =
            _mm256_add_ps(_mm256_add_ps(row1Constant, _mm256_mul_ps(row1z, z)), row1w);
        const __m256 wd =
            _mm256_add_ps(_mm256_add_ps(row3Constant, _mm256_mul_ps(row3z, z)), row3w);
        const __m256 sx = _mm256_mul_ps(_mm256_div_ps(xd, wd), halfWidth);
        const __m256 sy = _mm256_mul_ps(_mm256_xor_ps(_mm256_div_ps(yd, wd), signFlip), halfHeight);
        const __m256 t = _mm256_loadu_ps(transmittance + group);
        // occlusionStencil() and applyOcclusionStencil(), lane by lane; the 8 taps below for the
        // lanes (if any) whose taps reach a pixel or more.
        int stencilLanes = 0;
        __m256 stencilValue = _mm256_setzero_ps();
        if (f.occlusionStencil) {
            const __m256 a = _mm256_andnot_ps(signFlip, _mm256_mul_ps(sx, tapAxisX));
            const __m256 b = _mm256_andnot_ps(signFlip, _mm256_mul_ps(sy, tapAxisY));
            const __m256 c = _mm256_andnot_ps(signFlip, _mm256_mul_ps(sx, tapDiagonalX));
            const __m256 d = _mm256_andnot_ps(signFlip, _mm256_mul_ps(sy, tapDiagonalY));
            const __m256 within = _mm256_and_ps(
                _mm256_and_ps(_mm256_cmp_ps(a, one, _CMP_LT_OQ), _mm256_cmp_ps(b, one, _CMP_LT_OQ)),
                _mm256_and_ps(_mm256_cmp_ps(c, one, _CMP_LT_OQ),
                              _mm256_cmp_ps(d, one, _CMP_LT_OQ)));
            stencilLanes = _mm256_movemask_ps(within);
            if (stencilLanes) {
                const __m256 horizontal = _mm256_mul_ps(
                    _mm256_add_ps(a, _mm256_mul_ps(_mm256_mul_ps(c, _mm256_sub_ps(one, d)), two)),
                    eighth);
                const __m256 vertical = _mm256_mul_ps(
                    _mm256_add_ps(b, _mm256_mul_ps(_mm256_mul_ps(_mm256_sub_ps(one, c), d), two)),
                    eighth);
                const __m256 corner = _mm256_mul_ps(_mm256_mul_ps(c, d), eighth);
                const float* above = current + static_cast<std::ptrdiff_t>(y - 1) * f.width + x;
                const float* here = above + f.width;
                const float* below = here + f.width;
                const __m256 centre = _mm256_loadu_ps(here);
                auto from = [&](const float* p) {
                    return _mm256_sub_ps(_mm256_loadu_ps(p), centre);
                };
                const __m256 sides = _mm256_add_ps(from(here - 1), from(here + 1));
                const __m256 ends = _mm256_add_ps(from(above), from(below));
                const __m256 corners =
                    _mm256_add_ps(_mm256_add_ps(from(above - 1), from(above + 1)),
                                  _mm256_add_ps(from(below - 1), from(below + 1)));
                const __m256 sum = _mm256_add_ps(
                    centre, _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(horizontal, sides),
                                                        _mm256_mul_ps(vertical, ends)),
                                          _mm256_mul_ps(corner, corners)));
                stencilValue = _mm256_mul_ps(sum, t);
                if (stencilLanes == 0xff) {
                    _mm256_storeu_ps(next + x, stencilValue);
                    continue;
                }
            }
        }
        const __m256i xs = _mm256_add_epi32(_mm256_set1_epi32(x), lane);
        const __m256 px = _mm256_cvtepi32_ps(xs);
        __m256 sum = _mm256_setzero_ps();
        for (int j = 0; j < kOcclusionTaps; ++j) {
            const __m256 bx = _mm256_add_ps(px, _mm256_mul_ps(sx, _mm256_set1_ps(f.tapX[j])));
            const __m256 by = _mm256_add_ps(py, _mm256_mul_ps(sy, _mm256_set1_ps(f.tapY[j])));
            const __m256i ix = _mm256_cvttps_epi32(bx), iy = _mm256_cvttps_epi32(by);
            const __m256 fx = _mm256_sub_ps(bx, _mm256_cvtepi32_ps(ix));
            const __m256 fy = _mm256_sub_ps(by, _mm256_cvtepi32_ps(iy));
            const __m256i index = _mm256_add_epi32(_mm256_mullo_epi32(iy, width), ix);
            const __m256 a = _mm256_i32gather_ps(current, index, 4);
            __m256 value;
            if (f.tapY[j] == 0.0f) {
                value = lerp(a, _mm256_i32gather_ps(current + 1, index, 4), fx);
            } else if (f.tapX[j] == 0.0f) {
                value = lerp(a, _mm256_i32gather_ps(current + f.width, index, 4), fy);
            } else {
                const __m256 top = lerp(a, _mm256_i32gather_ps(current + 1, index, 4), fx);
                const __m256 bottom =
                    lerp(_mm256_i32gather_ps(current + f.width, index, 4),
                         _mm256_i32gather_ps(current + f.width + 1, index, 4), fx);
                value = lerp(top, bottom, fy);
            }
            sum = _mm256_add_ps(sum, value);
        }
        __m256 result = _mm256_mul_ps(_mm256_mul_ps(sum, eighth), t);
        if (stencilLanes) {
            const __m256i laneBit = _mm256_sllv_epi32(_mm256_set1_epi32(1), lane);
            const __m256i chosen = _mm256_cmpeq_epi32(
                _mm256_and_si256(_mm256_set1_epi32(stencilLanes), laneBit), laneBit);
            result = _mm256_blendv_ps(result, stencilValue, _mm256_castsi256_ps(chosen));
        }
        _mm256_storeu_ps(next + x, result);
    }
}

}  // namespace penumbra::render::cpu

namespace penumbra::render::cpu {
namespace {

inline __m256 lerp8(__m256 a, __m256 b, __m256 t) {
    return _mm256_add_ps(a, _mm256_mul_ps(t, _mm256_sub_ps(b, a)));
}

template <typename Voxel>
inline __m256 loadVoxels(const Voxel* base, __m256i index) {
    if constexpr (std::is_same_v<Voxel, float>) {
        return _mm256_i32gather_ps(base, index, 4);
    } else {
        // The aligned 32-bit word holding each byte, then the byte: (word >> 8·(address & 3)) &
        // 0xff.
        const auto address = reinterpret_cast<std::uintptr_t>(base);
        const __m256i misalignment = _mm256_set1_epi32(static_cast<int>(address & 3u));
        const __m256i byteOffset = _mm256_add_epi32(index, misalignment);
        const __m256i wordIndex = _mm256_srli_epi32(byteOffset, 2);
        const auto* words = reinterpret_cast<const int*>(address & ~std::uintptr_t{3});
        const __m256i word = _mm256_i32gather_epi32(words, wordIndex, 4);
        const __m256i shift =
            _mm256_slli_epi32(_mm256_and_si256(byteOffset, _mm256_set1_epi32(3)), 3);
        const __m256i code =
            _mm256_and_si256(_mm256_srlv_epi32(word, shift), _mm256_set1_epi32(0xff));
        return _mm256_mul_ps(_mm256_cvtepi32_ps(code), _mm256_set1_ps(1.0f / 255.0f));
    }
}

}  // namespace

template <typename Voxel>
uint64_t marchRangeAvx2(const VolumeAccess& volume, const TableAccess& table, float ambient,
                        int earlyTermination, bool stopWhenTerminated, RayStates& rays,
                        std::size_t begin, int count, int kA, int kB, const float* visibilityIn,
                        float* transmittanceOut) {
    const Voxel* voxels = static_cast<const Voxel*>(volume.voxels);
    const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
    const __m256 maxX = _mm256_set1_ps(static_cast<float>(volume.nx - 1));
    const __m256 maxY = _mm256_set1_ps(static_cast<float>(volume.ny - 1));
    const __m256 maxZ = _mm256_set1_ps(static_cast<float>(volume.nz - 1));
    const __m256i nx = _mm256_set1_epi32(volume.nx), ny = _mm256_set1_epi32(volume.ny),
                  nz = _mm256_set1_epi32(volume.nz);
    const __m256i strideY = _mm256_set1_epi32(volume.strideY),
                  strideZ = _mm256_set1_epi32(volume.strideZ);
    const __m256i oneI = _mm256_set1_epi32(1);
    const __m256 tfScale = _mm256_set1_ps(table.scale), tfOffset = _mm256_set1_ps(table.offset);
    const __m256 tfMax = _mm256_set1_ps(static_cast<float>(table.count - 1));
    const __m256i tfLastPair = _mm256_set1_epi32(table.count - 2);
    const __m256 ambientV = _mm256_set1_ps(ambient);
    const __m256 terminationAlpha = _mm256_set1_ps(kTerminationAlpha);
    const __m256i laneIndex = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __m256i kAv = _mm256_set1_epi32(kA), kBv = _mm256_set1_epi32(kB);
    uint64_t samples = 0;
    for (int group = 0; group < count; group += 8) {
        const std::size_t i = begin + static_cast<std::size_t>(group);
        // Lanes beyond the range belong to someone else: masked out of every step and store.
        const __m256i valid = _mm256_cmpgt_epi32(_mm256_set1_epi32(count - group), laneIndex);
        const __m256i first = _mm256_max_epi32(
            kAv, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(&rays.kBegin[i])));
        const __m256i last = _mm256_min_epi32(
            kBv, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(&rays.kEnd[i])));
        const __m256i hasSteps = _mm256_and_si256(
            valid, _mm256_andnot_si256(_mm256_cmpgt_epi32(first, last), _mm256_set1_epi32(-1)));
        const int stepping = _mm256_movemask_ps(_mm256_castsi256_ps(hasSteps));
        if (!stepping) continue;
        int kMin = std::numeric_limits<int>::max(), kMax = std::numeric_limits<int>::min();
        alignas(32) int firsts[8], lasts[8];
        _mm256_store_si256(reinterpret_cast<__m256i*>(firsts), first);
        _mm256_store_si256(reinterpret_cast<__m256i*>(lasts), last);
        for (int l = 0; l < 8; ++l)
            if (stepping & (1 << l))
                kMin = std::min(kMin, firsts[l]), kMax = std::max(kMax, lasts[l]);
        const __m256 ox = _mm256_loadu_ps(&rays.ox[i]), oy = _mm256_loadu_ps(&rays.oy[i]),
                     oz = _mm256_loadu_ps(&rays.oz[i]);
        const __m256 sx = _mm256_loadu_ps(&rays.sx[i]), sy = _mm256_loadu_ps(&rays.sy[i]),
                     sz = _mm256_loadu_ps(&rays.sz[i]);
        __m256 r = _mm256_loadu_ps(&rays.r[i]), g = _mm256_loadu_ps(&rays.g[i]),
               b = _mm256_loadu_ps(&rays.b[i]);
        __m256 a = _mm256_loadu_ps(&rays.a[i]);
        __m256i terminated = _mm256_cmpgt_epi32(
            _mm256_loadu_si256(reinterpret_cast<const __m256i*>(&rays.terminated[i])),
            _mm256_setzero_si256());
        const __m256 visibility = visibilityIn ? _mm256_loadu_ps(visibilityIn + group) : one;
        __m256 transmittance = one;
        for (int k = kMin; k <= kMax; ++k) {
            const __m256i kv = _mm256_set1_epi32(k);
            const __m256i active = _mm256_andnot_si256(
                _mm256_or_si256(_mm256_cmpgt_epi32(first, kv), _mm256_cmpgt_epi32(kv, last)),
                hasSteps);
            const __m256 kf = _mm256_set1_ps(static_cast<float>(k));
            // samplePosition, then VolumeSampler (clamp to edge, trilinear in this order).
            const __m256 ux = _mm256_add_ps(ox, _mm256_mul_ps(sx, kf));
            const __m256 uy = _mm256_add_ps(oy, _mm256_mul_ps(sy, kf));
            const __m256 uz = _mm256_add_ps(oz, _mm256_mul_ps(sz, kf));
            const __m256 x = _mm256_min_ps(_mm256_max_ps(ux, zero), maxX);
            const __m256 y = _mm256_min_ps(_mm256_max_ps(uy, zero), maxY);
            const __m256 z = _mm256_min_ps(_mm256_max_ps(uz, zero), maxZ);
            const __m256i x0 = _mm256_cvttps_epi32(x), y0 = _mm256_cvttps_epi32(y),
                          z0 = _mm256_cvttps_epi32(z);
            const __m256i dx =
                _mm256_and_si256(_mm256_cmpgt_epi32(nx, _mm256_add_epi32(x0, oneI)), oneI);
            const __m256i dy =
                _mm256_and_si256(_mm256_cmpgt_epi32(ny, _mm256_add_epi32(y0, oneI)), strideY);
            const __m256i dz =
                _mm256_and_si256(_mm256_cmpgt_epi32(nz, _mm256_add_epi32(z0, oneI)), strideZ);
            const __m256 fx = _mm256_sub_ps(x, _mm256_cvtepi32_ps(x0));
            const __m256 fy = _mm256_sub_ps(y, _mm256_cvtepi32_ps(y0));
            const __m256 fz = _mm256_sub_ps(z, _mm256_cvtepi32_ps(z0));
            const __m256i p =
                _mm256_add_epi32(_mm256_add_epi32(x0, _mm256_mullo_epi32(y0, strideY)),
                                 _mm256_mullo_epi32(z0, strideZ));
            const __m256i pdy = _mm256_add_epi32(p, dy), pdz = _mm256_add_epi32(p, dz),
                          pdzy = _mm256_add_epi32(pdz, dy);
            const __m256 c00 =
                lerp8(loadVoxels(voxels, p), loadVoxels(voxels, _mm256_add_epi32(p, dx)), fx);
            const __m256 c10 =
                lerp8(loadVoxels(voxels, pdy), loadVoxels(voxels, _mm256_add_epi32(pdy, dx)), fx);
            const __m256 c01 =
                lerp8(loadVoxels(voxels, pdz), loadVoxels(voxels, _mm256_add_epi32(pdz, dx)), fx);
            const __m256 c11 =
                lerp8(loadVoxels(voxels, pdzy), loadVoxels(voxels, _mm256_add_epi32(pdzy, dx)), fx);
            const __m256 sample = lerp8(lerp8(c00, c10, fy), lerp8(c01, c11, fy), fz);
            // classify()
            __m256 tx = _mm256_add_ps(_mm256_mul_ps(sample, tfScale), tfOffset);
            tx = _mm256_min_ps(_mm256_max_ps(tx, zero), tfMax);
            const __m256i ti = _mm256_min_epi32(_mm256_cvttps_epi32(tx), tfLastPair);
            const __m256 t = _mm256_sub_ps(tx, _mm256_cvtepi32_ps(ti));
            const __m256i base = _mm256_slli_epi32(ti, 2);
            const __m256 sr = lerp8(_mm256_i32gather_ps(table.entries, base, 4),
                                    _mm256_i32gather_ps(table.entries + 4, base, 4), t);
            const __m256 sg = lerp8(_mm256_i32gather_ps(table.entries + 1, base, 4),
                                    _mm256_i32gather_ps(table.entries + 5, base, 4), t);
            const __m256 sb = lerp8(_mm256_i32gather_ps(table.entries + 2, base, 4),
                                    _mm256_i32gather_ps(table.entries + 6, base, 4), t);
            const __m256 sa = lerp8(_mm256_i32gather_ps(table.entries + 3, base, 4),
                                    _mm256_i32gather_ps(table.entries + 7, base, 4), t);
            // composite() for active lanes that have not terminated.
            const __m256 compositing = _mm256_castsi256_ps(_mm256_andnot_si256(terminated, active));
            samples +=
                static_cast<uint64_t>(__builtin_popcount(static_cast<unsigned>(_mm256_movemask_ps(
                    stopWhenTerminated ? compositing : _mm256_castsi256_ps(active)))));
            const __m256 w = _mm256_mul_ps(_mm256_sub_ps(one, a), sa);
            const __m256 light = _mm256_mul_ps(_mm256_mul_ps(w, ambientV), visibility);
            r = _mm256_blendv_ps(r, _mm256_add_ps(r, _mm256_mul_ps(sr, light)), compositing);
            g = _mm256_blendv_ps(g, _mm256_add_ps(g, _mm256_mul_ps(sg, light)), compositing);
            b = _mm256_blendv_ps(b, _mm256_add_ps(b, _mm256_mul_ps(sb, light)), compositing);
            a = _mm256_blendv_ps(a, _mm256_add_ps(a, w), compositing);
            if (earlyTermination) {
                const __m256i reached =
                    _mm256_castps_si256(_mm256_cmp_ps(a, terminationAlpha, _CMP_GE_OQ));
                terminated = _mm256_or_si256(
                    terminated, _mm256_and_si256(reached, _mm256_castps_si256(compositing)));
            }
            transmittance = _mm256_blendv_ps(transmittance,
                                             _mm256_mul_ps(transmittance, _mm256_sub_ps(one, sa)),
                                             _mm256_castsi256_ps(active));
            // EA: a group is done once each lane has terminated or passed its last step.
            if (stopWhenTerminated && (k & 7) == 7) {
                const __m256i pending = _mm256_and_si256(
                    _mm256_andnot_si256(terminated, _mm256_cmpgt_epi32(last, kv)), hasSteps);
                if (_mm256_testz_si256(pending, pending)) break;
            }
        }
        _mm256_maskstore_ps(&rays.r[i], valid, r);
        _mm256_maskstore_ps(&rays.g[i], valid, g);
        _mm256_maskstore_ps(&rays.b[i], valid, b);
        _mm256_maskstore_ps(&rays.a[i], valid, a);
        _mm256_maskstore_epi32(&rays.terminated[i], valid, _mm256_and_si256(terminated, oneI));
        if (transmittanceOut) _mm256_maskstore_ps(transmittanceOut + group, valid, transmittance);
    }
    return samples;
}

template uint64_t marchRangeAvx2<uint8_t>(const VolumeAccess&, const TableAccess&, float, int, bool,
                                          RayStates&, std::size_t, int, int, int, const float*,
                                          float*);
template uint64_t marchRangeAvx2<float>(const VolumeAccess&, const TableAccess&, float, int, bool,
                                        RayStates&, std::size_t, int, int, int, const float*,
                                        float*);

}  // namespace penumbra::render::cpu
