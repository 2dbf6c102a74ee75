#pragma once

// Per-ray arithmetic of the directional-occlusion ray caster, shared verbatim by the CPU
// backend and the CUDA kernels (PENUMBRA_HD). The CPU output is the oracle for the CUDA one, so
// any change here changes both.
#include <type_traits>

#include "penumbra/render/Frame.h"

namespace penumbra::render {

struct RaySetup {
    Float3 originVoxel;     // voxel coordinates of the ray's near-plane point (step 0)
    Float3 stepVoxel;       // voxel-space displacement of one step Δt
    int kBegin, kEnd;       // the steps inside the volume box and before any slice plane
                            // (kBegin > kEnd: no volume sample)
    float zEye0, zEyeStep;  // eye-space z at step 0 and its change per step
    int kHit;               // the step slot of the first slice plane or surface hit (kNoHit: none)
    float hitStep;          // where exactly, in steps (t / Δt)
    int hitSurface;  // 1: the hit is a horizon surface (its colour comes from the surface pass)
};

inline constexpr int kNoHit = 0x7fffffff;
inline constexpr float kNoSurface = 3.0e38f;  // "no surface on this ray" as a ray parameter

// (Rounded products: these feed the ray setup, see roundedProduct.)
PENUMBRA_HD PENUMBRA_FORCEINLINE Float3 affinePoint(const float* m, Float3 p) {
    return {roundedDot({m[0], m[1], m[2]}, p) + m[3], roundedDot({m[4], m[5], m[6]}, p) + m[7],
            roundedDot({m[8], m[9], m[10]}, p) + m[11]};
}

PENUMBRA_HD PENUMBRA_FORCEINLINE Float3 affineVector(const float* m, Float3 v) {
    return {roundedDot({m[0], m[1], m[2]}, v), roundedDot({m[4], m[5], m[6]}, v),
            roundedDot({m[8], m[9], m[10]}, v)};
}

// The ray of pixel (px, py) in world space: r(t) = n + t·d, d = (f − n)/|f − n|, and its part
// inside the volume's box, [t0, t1] (t1 < t0: it misses), with the nearest slice plane in it.
struct RayGeometry {
    Float3 near, direction;  // world space
    Float3 originVoxel, directionVoxel;
    float t0, t1;
    float tPlane;  // > t1: no plane
};

PENUMBRA_HD PENUMBRA_FORCEINLINE RayGeometry rayGeometry(const FrameConstants& f, int px, int py) {
    const float x = static_cast<float>(px), y = static_cast<float>(py);
    // Every product rounded on its own (roundedProduct): t0, t1 and tPlane decide step indices.
    const Float3 n =
        f.nearOrigin + roundedScale(f.nearPerPixelX, x) + roundedScale(f.nearPerPixelY, y);
    const Float3 far =
        f.farOrigin + roundedScale(f.farPerPixelX, x) + roundedScale(f.farPerPixelY, y);
    Float3 d = far - n;
    const float length = sqrtf(roundedDot(d, d));
    d = roundedScale(d, 1.0f / length);
    RayGeometry g;
    g.near = n;
    g.direction = d;
    g.originVoxel = affinePoint(f.worldToVoxel, n);
    const Float3 dv = affineVector(f.worldToVoxel, d);
    g.directionVoxel = dv;
    // Slab test in voxel space; t is world distance along d (the affine map keeps it).
    float t0 = 0.0f, t1 = length;
    const float o[3] = {g.originVoxel.x, g.originVoxel.y, g.originVoxel.z};
    const float dir[3] = {dv.x, dv.y, dv.z};
    const float lo[3] = {f.boxMin.x, f.boxMin.y, f.boxMin.z};
    const float hi[3] = {f.boxMax.x, f.boxMax.y, f.boxMax.z};
    for (int a = 0; a < 3; ++a) {
        if (dir[a] == 0.0f) {
            if (o[a] < lo[a] || o[a] > hi[a]) t1 = -1.0f;
            continue;
        }
        const float inv = 1.0f / dir[a];
        float ta = roundedProduct(lo[a] - o[a], inv), tb = roundedProduct(hi[a] - o[a], inv);
        if (ta > tb) {
            const float s = ta;
            ta = tb;
            tb = s;
        }
        t0 = maxf(t0, ta);
        t1 = minf(t1, tb);
    }
    g.t0 = t0;
    g.t1 = t1;
    float tHit = t1 + 1.0f;
    if (t1 >= t0)
        for (int i = 0; i < f.planeCount; ++i) {
            const int a = f.planeAxis[i];
            if (dir[a] == 0.0f) continue;
            const float t = (f.planePosition[i] - o[a]) / dir[a];
            if (t >= t0 && t <= t1 && t < tHit) tHit = t;
        }
    // The curtain's walls: where the ray's (y, z) crosses the wall's segment, in 2D cross products
    // (each product rounded on its own, so that both backends find the same t).
    if (t1 >= t0)
        for (int i = 0; i < f.curtainCount; ++i) {
            const float* w = f.curtainWall[i];
            const float ey = w[2] - w[0], ez = w[3] - w[1];
            const float denominator = roundedProduct(dir[1], ez) - roundedProduct(dir[2], ey);
            if (denominator == 0.0f) continue;  // parallel to the wall
            const float py = w[0] - o[1], pz = w[1] - o[2];
            const float t = (roundedProduct(py, ez) - roundedProduct(pz, ey)) / denominator;
            const float s = (roundedProduct(py, dir[2]) - roundedProduct(pz, dir[1])) / denominator;
            if (s >= 0.0f && s <= 1.0f && t >= t0 && t <= t1 && t < tHit) tHit = t;
        }
    g.tPlane = tHit;
    return g;
}

// The ray of pixel (px, py), sampled at t = k·Δt over its part inside the box and before the
// first slice plane or horizon surface it meets (surfaceT: the ray parameter of the nearest
// surface hit from intersectSurfaces, kNoSurface for none). The ray composites that plane or
// surface as an opaque sample at step slot ⌈t/Δt⌉ and stops there.
PENUMBRA_HD PENUMBRA_FORCEINLINE RaySetup setupRay(const FrameConstants& f, int px, int py,
                                                   float surfaceT = kNoSurface) {
    const RayGeometry g = rayGeometry(f, px, py);
    const Float3 n = g.near, d = g.direction;
    RaySetup r;
    r.originVoxel = g.originVoxel;
    r.stepVoxel = roundedScale(g.directionVoxel, f.step);
    r.zEye0 = roundedDot({f.viewZ[0], f.viewZ[1], f.viewZ[2]}, n) + f.viewZ[3];
    r.zEyeStep = roundedProduct(roundedDot({f.viewZ[0], f.viewZ[1], f.viewZ[2]}, d), f.step);
    r.kHit = kNoHit;
    r.hitStep = 0.0f;
    r.hitSurface = 0;
    const float t0 = g.t0, t1 = g.t1;
    if (t1 < t0) {
        r.kBegin = 1;
        r.kEnd = 0;
        return r;
    }
    float tHit = g.tPlane;
    if (surfaceT >= t0 && surfaceT <= t1 && surfaceT < tHit) {
        tHit = surfaceT;
        r.hitSurface = 1;
    }
    r.kBegin = static_cast<int>(ceilf(t0 / f.step));
    r.kEnd = static_cast<int>(floorf(t1 / f.step));
    if (tHit <= t1) {
        r.hitStep = tHit / f.step;
        r.kHit = static_cast<int>(ceilf(r.hitStep));
        if (r.kEnd > r.kHit - 1) r.kEnd = r.kHit - 1;
    }
    return r;
}

// --- Horizon surfaces (height fields over storage axes 1 and 2, heights along axis 0) -----------

struct SurfaceView {
    const float* heights;          // width × height cells, axis 1 fastest; NaN: undefined
    const unsigned char* colours;  // RGB per cell
    int width, height;             // dims[1], dims[2]
    float minHeight, maxHeight;
};

struct SurfaceSet {
    int count;
    SurfaceView surface[kMaxSurfaces];
};

// Bilinear height at (u, v) in cell coordinates (cell centres at integers); NaN outside the grid
// or where a corner is undefined (holes are not bridged).
PENUMBRA_HD PENUMBRA_FORCEINLINE float surfaceHeight(const SurfaceView& s, float u, float v) {
    if (!(u >= 0.0f && v >= 0.0f && u <= static_cast<float>(s.width - 1) &&
          v <= static_cast<float>(s.height - 1)))
        return NAN;
    int u0 = static_cast<int>(u), v0 = static_cast<int>(v);
    if (u0 > s.width - 2) u0 = s.width - 2 < 0 ? 0 : s.width - 2;
    if (v0 > s.height - 2) v0 = s.height - 2 < 0 ? 0 : s.height - 2;
    const int u1 = u0 + 1 < s.width ? u0 + 1 : u0, v1 = v0 + 1 < s.height ? v0 + 1 : v0;
    const float fu = u - static_cast<float>(u0), fv = v - static_cast<float>(v0);
    const float* row0 = s.heights + static_cast<long long>(v0) * s.width;
    const float* row1 = s.heights + static_cast<long long>(v1) * s.width;
    const float a = row0[u0], b = row0[u1], c = row1[u0], e = row1[u1];
    // NaN if any corner is NaN. (Rounded products: the crossing search below decides a ray's
    // stopping step from these.)
    return roundedLerp(roundedLerp(a, b, fu), roundedLerp(c, e, fu), fv);
}

// Height-field crossing of one surface over ray parameters [ta, tb]: the ray is sampled every
// half step for a sign change of (axis-0 coordinate − height), then bisected to 1/256 of that.
PENUMBRA_HD PENUMBRA_FORCEINLINE float crossSurface(const SurfaceView& s, Float3 o, Float3 dv,
                                                    float ta, float tb, float delta) {
    // Only where the ray is within the surface's height range (plus a margin) can it cross it.
    const float lo = s.minHeight - 0.01f, hi = s.maxHeight + 0.01f;
    if (dv.x == 0.0f) {
        if (o.x < lo || o.x > hi) return kNoSurface;
    } else {
        float sa = (lo - o.x) / dv.x, sb = (hi - o.x) / dv.x;
        if (sa > sb) {
            const float t = sa;
            sa = sb;
            sb = t;
        }
        ta = maxf(ta, sa);
        tb = minf(tb, sb);
    }
    if (tb < ta) return kNoSurface;
    auto g = [&](float t) {
        return o.x + roundedProduct(dv.x, t) -
               surfaceHeight(s, o.y + roundedProduct(dv.y, t), o.z + roundedProduct(dv.z, t));
    };
    float tPrev = ta, gPrev = g(ta);
    const int steps = static_cast<int>(ceilf((tb - ta) / delta));
    for (int i = 1; i <= steps && i <= (1 << 20); ++i) {
        const float t = i == steps ? tb : ta + roundedProduct(delta, static_cast<float>(i));
        const float gt = g(t);
        if (gPrev == gPrev && gt == gt &&
            (gPrev <= 0.0f) != (gt <= 0.0f)) {  // both defined, sign change
            float a = tPrev, b = t, ga = gPrev;
            for (int j = 0; j < 8; ++j) {
                const float m = 0.5f * (a + b);
                const float gm = g(m);
                if (gm != gm) break;  // a hole inside the step: keep the bracket found so far
                if ((gm <= 0.0f) == (ga <= 0.0f)) {
                    a = m;
                    ga = gm;
                } else {
                    b = m;
                }
            }
            return 0.5f * (a + b);
        }
        tPrev = t;
        gPrev = gt;
    }
    return kNoSurface;
}

struct SurfaceHit {
    float t;        // kNoSurface: none
    Float3 colour;  // the cell's colour, shaded by a headlight (the light comes from the viewer)
};

// The nearest horizon surface on pixel (px, py)'s ray, inside the box and before any slice plane.
PENUMBRA_HD PENUMBRA_FORCEINLINE SurfaceHit intersectSurfaces(const FrameConstants& f,
                                                              const SurfaceSet& set, int px,
                                                              int py) {
    SurfaceHit hit{kNoSurface, {0.0f, 0.0f, 0.0f}};
    const RayGeometry g = rayGeometry(f, px, py);
    if (g.t1 < g.t0) return hit;
    const float tb = minf(g.t1, g.tPlane);
    int which = -1;
    for (int i = 0; i < set.count; ++i) {
        const float t = crossSurface(set.surface[i], g.originVoxel, g.directionVoxel, g.t0,
                                     minf(tb, hit.t), 0.5f * f.step);
        if (t < hit.t) {
            hit.t = t;
            which = i;
        }
    }
    if (which < 0) return hit;
    const SurfaceView& s = set.surface[which];
    const Float3 p = g.originVoxel + roundedScale(g.directionVoxel, hit.t);
    // Nearest cell's colour (clamped: the hit lies within the grid).
    int cu = static_cast<int>(p.y + 0.5f), cv = static_cast<int>(p.z + 0.5f);
    cu = cu < 0 ? 0 : (cu > s.width - 1 ? s.width - 1 : cu);
    cv = cv < 0 ? 0 : (cv > s.height - 1 ? s.height - 1 : cv);
    const unsigned char* c = s.colours + 3 * (static_cast<long long>(cv) * s.width + cu);
    // Normal of x = h(u, v) in voxel space, (1, −∂h/∂u, −∂h/∂v), to world space by the transpose
    // of worldToVoxel's linear part; a headlight term |n·d| shows the relief.
    float hu = surfaceHeight(s, p.y + 0.5f, p.z) - surfaceHeight(s, p.y - 0.5f, p.z);
    float hv = surfaceHeight(s, p.y, p.z + 0.5f) - surfaceHeight(s, p.y, p.z - 0.5f);
    if (hu != hu) hu = 0.0f;
    if (hv != hv) hv = 0.0f;
    const float* w = f.worldToVoxel;
    const Float3 nw = {w[0] - roundedProduct(w[4], hu) - roundedProduct(w[8], hv),
                       w[1] - roundedProduct(w[5], hu) - roundedProduct(w[9], hv),
                       w[2] - roundedProduct(w[6], hu) - roundedProduct(w[10], hv)};
    const float nl = sqrtf(roundedDot(nw, nw));
    const float facing = nl > 0.0f ? fabsf(roundedDot(nw, g.direction)) / nl : 1.0f;
    const float shade = 0.35f + roundedProduct(0.65f, facing);
    hit.colour = {c[0] * (shade / 255.0f), c[1] * (shade / 255.0f), c[2] * (shade / 255.0f)};
    return hit;
}

PENUMBRA_HD PENUMBRA_FORCEINLINE Float3 samplePosition(const RaySetup& r, int k) {
    const float kf = static_cast<float>(k);
    return {r.originVoxel.x + r.stepVoxel.x * kf, r.originVoxel.y + r.stepVoxel.y * kf,
            r.originVoxel.z + r.stepVoxel.z * kf};
}

// Whether a table coordinate comes from a sample with data: NaN and ±infinity (a non-finite
// voxel, or a trilinear sample with one among its corners) are "no data" (docs/renderer.md).
PENUMBRA_HD PENUMBRA_FORCEINLINE bool hasData(float x) {
    return x >= -3.402823466e38f && x <= 3.402823466e38f;
}

// Transfer-table lookup at table coordinate x, linear between entries, clamped at the ends; a
// sample without data is transparent. `table[i]` yields entry i (a pointer on the CPU, a 1D
// texture fetch on the GPU).
template <typename Table>
PENUMBRA_HD PENUMBRA_FORCEINLINE Float4 classify(const Table& table, int count, float x) {
    if (!hasData(x)) return {0.0f, 0.0f, 0.0f, 0.0f};
    x = clampf(x, 0.0f, static_cast<float>(count - 1));
    int i = static_cast<int>(x);
    if (i > count - 2) i = count - 2;
    const float t = x - static_cast<float>(i);
    const Float4 a = table[i], b = table[i + 1];
    return {lerp(a.x, b.x, t), lerp(a.y, b.y, t), lerp(a.z, b.z, t), lerp(a.w, b.w, t)};
}

// Accumulated state of one ray.
struct RayAccumulator {
    float r = 0.0f, g = 0.0f, b = 0.0f, a = 0.0f;
    bool terminated = false;
};

// Front-to-back "over" with the sample's colour · α · L_ambient · V. A terminated ray stops
// compositing but its caller keeps attenuating the occlusion buffer with the sample's α, so that
// neighbouring rays see the same occlusion as without early termination.
PENUMBRA_HD PENUMBRA_FORCEINLINE void composite(RayAccumulator& acc, Float4 s, float ambient,
                                                float visibility, int earlyTermination) {
    if (acc.terminated) return;
    const float w = (1.0f - acc.a) * s.w;
    const float light = w * ambient * visibility;
    acc.r += s.x * light;
    acc.g += s.y * light;
    acc.b += s.z * light;
    acc.a += w;
    if (earlyTermination && acc.a >= kTerminationAlpha) acc.terminated = true;
}

// The factor a ray's hit applies to its transmittance in the occlusion buffer: a horizon
// surface casts occlusion (0), a slice plane only receives it (1: see compositePlane).
inline constexpr float kPlaneTransmittance = 1.0f, kSurfaceTransmittance = 0.0f;
PENUMBRA_HD PENUMBRA_FORCEINLINE float hitTransmittance(const RaySetup& ray) {
    return ray.hitSurface ? kSurfaceTransmittance : kPlaneTransmittance;
}

// The grey of a slice plane where the volume has no data: the 2D views' no-data colour,
// RGB (70, 70, 74), as one grey.
constexpr float kNoDataGrey = 71.0f / 255.0f;

// The slice plane a ray stops at, composited as one fully opaque sample with the colour the
// transfer function gives the volume's value there (grey without data), under the visibility
// the volume in front leaves it. Returns the factor (1) it applies to the ray's transmittance in
// the occlusion buffer: a plane receives occlusion but casts none. As a caster it shadowed
// itself: neighbouring rays that reach a receding plane an interval earlier wrote their zero
// into the buffer that the later ones read, grey streaks along the interval boundaries of an
// opaque plane in an empty region (issue "Daily-use defects" 2.5).
template <typename Table>
PENUMBRA_HD PENUMBRA_FORCEINLINE float compositePlane(RayAccumulator& acc, const Table& table,
                                                      int count, float tableX, float ambient,
                                                      float visibility) {
    Float4 s = hasData(tableX) ? classify(table, count, tableX)
                               : Float4{kNoDataGrey, kNoDataGrey, kNoDataGrey, 1.0f};
    s.w = 1.0f;
    composite(acc, s, ambient, visibility, 0);
    acc.terminated = true;
    return kPlaneTransmittance;
}

// The surface a ray stops at, composited as one fully opaque sample of its (shaded) colour, then
// mixed with that colour under L_ambient alone by `reveal` (RenderParams::surfaceReveal; a ray
// that terminated in the volume in front still shows the surface by that share). Returns the
// factor (0) it applies to the ray's transmittance.
PENUMBRA_HD PENUMBRA_FORCEINLINE float compositeSurface(RayAccumulator& acc, Float3 colour,
                                                        float ambient, float visibility,
                                                        float reveal) {
    composite(acc, {colour.x, colour.y, colour.z, 1.0f}, ambient, visibility, 0);
    if (reveal > 0.0f) {
        const float keep = 1.0f - reveal;
        acc.r = acc.r * keep + reveal * colour.x * ambient;
        acc.g = acc.g * keep + reveal * colour.y * ambient;
        acc.b = acc.b * keep + reveal * colour.z * ambient;
        acc.a = acc.a * keep + reveal;
    }
    acc.terminated = true;
    return kSurfaceTransmittance;
}

PENUMBRA_HD PENUMBRA_FORCEINLINE Float3 positionAtStep(const RaySetup& r, float step) {
    return {r.originVoxel.x + r.stepVoxel.x * step, r.originVoxel.y + r.stepVoxel.y * step,
            r.originVoxel.z + r.stepVoxel.z * step};
}

// A W×H float buffer read at integer pixel (x, y): the whole image, or (OcclusionBatch.h) a
// window of it in on-chip memory, addressed in image coordinates either way.
struct ImageBuffer {
    const float* data;
    int width;
    PENUMBRA_HD PENUMBRA_FORCEINLINE float operator()(int x, int y) const {
        return data[y * width + x];
    }
};

// Bilinear lookup in a W×H float buffer at continuous pixel coordinates (pixel centres at
// integers), clamped to the edge.
// (Buffer: an accessor like ImageBuffer; plain pointers take the overloads below.)
template <typename Buffer, typename = std::enable_if_t<!std::is_pointer_v<Buffer>>>
PENUMBRA_HD PENUMBRA_FORCEINLINE float sampleBuffer(const Buffer& buffer, int w, int h, float x,
                                                    float y) {
    x = clampf(x, 0.0f, static_cast<float>(w - 1));
    y = clampf(y, 0.0f, static_cast<float>(h - 1));
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
    const int x1 = x0 + 1 < w ? x0 + 1 : x0, y1 = y0 + 1 < h ? y0 + 1 : y0;
    const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
    const float top = lerp(buffer(x0, y0), buffer(x1, y0), fx);
    const float bottom = lerp(buffer(x0, y1), buffer(x1, y1), fx);
    return lerp(top, bottom, fy);
}

PENUMBRA_HD PENUMBRA_FORCEINLINE float sampleBuffer(const float* buffer, int w, int h, float x,
                                                    float y) {
    return sampleBuffer(ImageBuffer{buffer, w}, w, h, x, y);
}

// sampleBuffer at (x, row) for an integer row inside the buffer, and at (column, y).
template <typename Buffer>
PENUMBRA_HD PENUMBRA_FORCEINLINE float sampleBufferRow(const Buffer& buffer, int w, float x,
                                                       int row) {
    x = clampf(x, 0.0f, static_cast<float>(w - 1));
    const int x0 = static_cast<int>(x);
    const int x1 = x0 + 1 < w ? x0 + 1 : x0;
    return lerp(buffer(x0, row), buffer(x1, row), x - static_cast<float>(x0));
}
template <typename Buffer>
PENUMBRA_HD PENUMBRA_FORCEINLINE float sampleBufferColumn(const Buffer& buffer, int h, int column,
                                                          float y) {
    y = clampf(y, 0.0f, static_cast<float>(h - 1));
    const int y0 = static_cast<int>(y);
    const int y1 = y0 + 1 < h ? y0 + 1 : y0;
    return lerp(buffer(column, y0), buffer(column, y1), y - static_cast<float>(y0));
}

// Perspective correction c = (x_d / w_d, y_d / w_d), (x_d, y_d, z_d, w_d) = P · (1, 1, z, 1),
// then the tap positions p_d = xy_d + c ⊗ p in pixels around pixel (px, py).
PENUMBRA_HD PENUMBRA_FORCEINLINE void tapScale(const FrameConstants& f, float zEye, float& sx,
                                               float& sy) {
    const float xd = f.projRow0[0] + f.projRow0[1] + f.projRow0[2] * zEye + f.projRow0[3];
    const float yd = f.projRow1[0] + f.projRow1[1] + f.projRow1[2] * zEye + f.projRow1[3];
    const float wd = f.projRow3[0] + f.projRow3[1] + f.projRow3[2] * zEye + f.projRow3[3];
    sx = xd / wd * f.halfWidth;
    sy = -(yd / wd) * f.halfHeight;  // image rows grow downwards
}

// The mean of the 8 bilinear taps as a 3×3 stencil, where every tap lies less than one pixel
// from the pixel's centre on both axes (the usual case: Δb = 1 and 2 on the benchmark view).
// With the axis taps at (±a, 0), (0, ±b) and the diagonal ones at (±c, ±d) pixels, each bilinear
// lookup spreads its tap over the pixel and the neighbours on its side, so the mean weighs
//   left and right      (a + 2c(1 − d)) / 8 each,
//   above and below     (b + 2(1 − c)d) / 8 each,
//   the four corners    c·d / 8 each,
// and the pixel itself what is left of 1. It is applied as the centre plus the weighted
// differences of the neighbours from it, so that a buffer that is exactly 1 around the pixel
// stays exactly 1, as with the taps (the occlusion windows and the batched schedule's all-ones
// exit rely on it). Otherwise it is the same value up to rounding, from 9 reads and ~30
// operations instead of 24 reads and ~200. Clamping the neighbours' indices at the image edge is
// clamping the taps' coordinates (an offset below one pixel cannot skip past the edge pixel).
struct OcclusionStencil {
    float horizontal, vertical, corner;
};

// The stencil for tap scale (sx, sy) (tapScale), or false where a tap reaches one pixel or more.
// The tap offsets are occlusionTapOffsets' layout: tap 0 on +x, tap 1 on the diagonal, tap 2 on
// +y, the others their mirror images.
PENUMBRA_HD PENUMBRA_FORCEINLINE bool occlusionStencil(const FrameConstants& f, float sx, float sy,
                                                       OcclusionStencil& s) {
    const float a = fabsf(sx * f.tapX[0]), b = fabsf(sy * f.tapY[2]);
    const float c = fabsf(sx * f.tapX[1]), d = fabsf(sy * f.tapY[1]);
    if (!(a < 1.0f && b < 1.0f && c < 1.0f && d < 1.0f)) return false;  // NaN: not within
    s.horizontal = (a + c * (1.0f - d) * 2.0f) * 0.125f;
    s.vertical = (b + (1.0f - c) * d * 2.0f) * 0.125f;
    s.corner = c * d * 0.125f;
    return true;
}

// The stencil applied around (x, y), whose neighbours are the columns xl, xr and the rows yu, yd
// (edge-clamped or not by the caller). One order of operations for every backend.
template <typename Buffer>
PENUMBRA_HD PENUMBRA_FORCEINLINE float applyOcclusionStencil(const OcclusionStencil& s,
                                                             const Buffer& b, int xl, int x, int xr,
                                                             int yu, int y, int yd,
                                                             float transmittance) {
    const float centre = b(x, y);
    const float sides = (b(xl, y) - centre) + (b(xr, y) - centre);
    const float ends = (b(x, yu) - centre) + (b(x, yd) - centre);
    const float corners = ((b(xl, yu) - centre) + (b(xr, yu) - centre)) +
                          ((b(xl, yd) - centre) + (b(xr, yd) - centre));
    const float sum = centre + ((s.horizontal * sides + s.vertical * ends) + s.corner * corners);
    return sum * transmittance;
}

// The tilted light's 3×3 stencil (occlusionStencil == 2): the same for taps that are not
// symmetric about the pixel. Write the taps' pixel offsets (sx · tapX_j, sy · tapY_j) as
// (a · x_j, b · y_j) with a = sx > 0, b = −sy > 0 (x right, y down: FrameConstants' stencil
// sums). Where every |a · x_j| and |b · y_j| is below 1, each bilinear lookup spreads its tap over
// the pixel and the neighbours on the tap's sides, so the mean weighs
//   the right neighbour     (a Σ|x_j| − ab Σ|x_j y_j|) / 8 over the taps on the right,
//   the left one, the one below and the one above likewise (b Σ|y_j| for the last two),
//   each corner             ab Σ|x_j y_j| / 8 over the taps in its quadrant,
// and the pixel itself what is left of 1, applied as differences from the centre as above.
struct ShiftedOcclusionStencil {
    float right, left, down, up, upLeft, upRight, downLeft, downRight;
};

// The shifted stencil for tap scale (sx, sy), or false where a tap reaches one pixel or more (or
// the projection is not in the orientation the sums assume).
PENUMBRA_HD PENUMBRA_FORCEINLINE bool shiftedOcclusionStencil(const FrameConstants& f, float sx,
                                                              float sy,
                                                              ShiftedOcclusionStencil& s) {
    const float a = sx, b = -sy;
    if (!(a > 0.0f && b > 0.0f && a * f.stencilReach[0] < 1.0f && b * f.stencilReach[1] < 1.0f))
        return false;  // NaN: not within
    const float ab = a * b;
    s.right = a * f.stencilSide[0] - ab * f.stencilSideCross[0];
    s.left = a * f.stencilSide[1] - ab * f.stencilSideCross[1];
    s.down = b * f.stencilSide[2] - ab * f.stencilSideCross[2];
    s.up = b * f.stencilSide[3] - ab * f.stencilSideCross[3];
    s.upLeft = ab * f.stencilCorner[0];
    s.upRight = ab * f.stencilCorner[1];
    s.downLeft = ab * f.stencilCorner[2];
    s.downRight = ab * f.stencilCorner[3];
    return true;
}

template <typename Buffer>
PENUMBRA_HD PENUMBRA_FORCEINLINE float applyShiftedOcclusionStencil(
    const ShiftedOcclusionStencil& s, const Buffer& b, int xl, int x, int xr, int yu, int y, int yd,
    float transmittance) {
    const float centre = b(x, y);
    const float sides = s.right * (b(xr, y) - centre) + s.left * (b(xl, y) - centre);
    const float ends = s.down * (b(x, yd) - centre) + s.up * (b(x, yu) - centre);
    const float corners = (s.upLeft * (b(xl, yu) - centre) + s.upRight * (b(xr, yu) - centre)) +
                          (s.downLeft * (b(xl, yd) - centre) + s.downRight * (b(xr, yd) - centre));
    const float sum = centre + ((sides + ends) + corners);
    return sum * transmittance;
}

// A tilted light's taps beyond the shifted stencil (occlusionStencil == 2) are read from their
// offsets o = s ⊗ tap_j as the cell ⌊o⌋ from the pixel and the fraction o − ⌊o⌋: the position
// x + o of the headlight's taps, without rounding o to the pixel index's ulp. Eight neighbouring
// pixels whose floors agree then read each tap at one offset, which the AVX2 code takes from a
// table of the frame's pieces of s instead of computing it per lane (tiltedTapPieces).
// `Clamp`: the edge clamps of sampleBuffer, which change nothing for a pixel whose taps lie
// strictly inside the buffer.
template <bool Clamp, typename Buffer>
PENUMBRA_HD PENUMBRA_FORCEINLINE float tiltedTapsMean(const FrameConstants& f,
                                                      const Buffer& current, int px, int py,
                                                      float sx, float sy) {
    auto column = [&](int x) {
        return Clamp ? (x < 0 ? 0 : x > f.width - 1 ? f.width - 1 : x) : x;
    };
    auto row = [&](int y) { return Clamp ? (y < 0 ? 0 : y > f.height - 1 ? f.height - 1 : y) : y; };
    float sum = 0.0f;
    for (int j = 0; j < kOcclusionTaps; ++j) {
        const float ox = sx * f.tapX[j], oy = sy * f.tapY[j];
        const float floorX = floorf(ox), floorY = floorf(oy);
        const int x0 = px + static_cast<int>(floorX), y0 = py + static_cast<int>(floorY);
        const int xa = column(x0), xb = column(x0 + 1), ya = row(y0), yb = row(y0 + 1);
        const float fx = ox - floorX, fy = oy - floorY;
        // A tap with a zero component (fraction 0) reads the next row or column too, with weight
        // 0: lerp(a, b, 0) is exactly a, so it is the one-dimensional lookup's value, and every
        // tap takes the same operations.
        sum += lerp(lerp(current(xa, ya), current(xb, ya), fx),
                    lerp(current(xa, yb), current(xb, yb), fx), fy);
    }
    return sum;
}

// The new occlusion value of pixel (px, py): the mean of the 8 taps of the current buffer around
// it, times the transmittance of the pixel's own samples over the interval.
template <typename Buffer, typename = std::enable_if_t<!std::is_pointer_v<Buffer>>>
PENUMBRA_HD PENUMBRA_FORCEINLINE float occlusionUpdate(const FrameConstants& f,
                                                       const Buffer& current, int px, int py,
                                                       float zEye, float transmittance) {
    float sx, sy;
    tapScale(f, zEye, sx, sy);
    OcclusionStencil stencil;
    if (f.occlusionStencil == 1 && occlusionStencil(f, sx, sy, stencil))
        return applyOcclusionStencil(stencil, current, px > 0 ? px - 1 : 0, px,
                                     px + 1 < f.width ? px + 1 : px, py > 0 ? py - 1 : 0, py,
                                     py + 1 < f.height ? py + 1 : py, transmittance);
    ShiftedOcclusionStencil shifted;
    if (f.occlusionStencil == 2 && shiftedOcclusionStencil(f, sx, sy, shifted))
        return applyShiftedOcclusionStencil(shifted, current, px > 0 ? px - 1 : 0, px,
                                            px + 1 < f.width ? px + 1 : px, py > 0 ? py - 1 : 0, py,
                                            py + 1 < f.height ? py + 1 : py, transmittance);
    if (f.occlusionStencil == 2)
        return tiltedTapsMean<true>(f, current, px, py, sx, sy) * (1.0f / kOcclusionTaps) *
               transmittance;
    const float x = static_cast<float>(px), y = static_cast<float>(py);
    float sum = 0.0f;
    for (int j = 0; j < kOcclusionTaps; ++j) {
        // The axis taps (an exact zero component) lie on the pixel's own row or column, where
        // the bilinear lookup's other weight is exactly 0 and lerp(a, b, 0) is exactly a: the
        // one-dimensional lookup is the same value with half the reads.
        if (f.tapY[j] == 0.0f)
            sum += sampleBufferRow(current, f.width, x + sx * f.tapX[j], py);
        else if (f.tapX[j] == 0.0f)
            sum += sampleBufferColumn(current, f.height, px, y + sy * f.tapY[j]);
        else
            sum += sampleBuffer(current, f.width, f.height, x + sx * f.tapX[j], y + sy * f.tapY[j]);
    }
    return sum * (1.0f / kOcclusionTaps) * transmittance;
}

PENUMBRA_HD PENUMBRA_FORCEINLINE float occlusionUpdate(const FrameConstants& f,
                                                       const float* current, int px, int py,
                                                       float zEye, float transmittance) {
    return occlusionUpdate(f, ImageBuffer{current, f.width}, px, py, zEye, transmittance);
}

// occlusionUpdate for a pixel whose taps all land strictly inside the buffer (at least `reach`
// pixels from every edge, see interiorPixel): the same arithmetic without the edge clamps and
// the neighbour selection, which change nothing there — bit for bit the same result (the stencil
// included: its neighbours are inside).
template <typename Buffer>
PENUMBRA_HD PENUMBRA_FORCEINLINE float interiorOcclusionUpdate(const FrameConstants& f,
                                                               const Buffer& current, int px,
                                                               int py, float zEye,
                                                               float transmittance) {
    float sx, sy;
    tapScale(f, zEye, sx, sy);
    OcclusionStencil stencil;
    if (f.occlusionStencil == 1 && occlusionStencil(f, sx, sy, stencil))
        return applyOcclusionStencil(stencil, current, px - 1, px, px + 1, py - 1, py, py + 1,
                                     transmittance);
    ShiftedOcclusionStencil shifted;
    if (f.occlusionStencil == 2 && shiftedOcclusionStencil(f, sx, sy, shifted))
        return applyShiftedOcclusionStencil(shifted, current, px - 1, px, px + 1, py - 1, py,
                                            py + 1, transmittance);
    if (f.occlusionStencil == 2)
        return tiltedTapsMean<false>(f, current, px, py, sx, sy) * (1.0f / kOcclusionTaps) *
               transmittance;
    const float x = static_cast<float>(px), y = static_cast<float>(py);
    float sum = 0.0f;
    for (int j = 0; j < kOcclusionTaps; ++j) {
        const float bx = x + sx * f.tapX[j], by = y + sy * f.tapY[j];
        const int x0 = static_cast<int>(bx), y0 = static_cast<int>(by);
        const float fx = bx - static_cast<float>(x0), fy = by - static_cast<float>(y0);
        float value;
        if (f.tapY[j] == 0.0f)
            value = lerp(current(x0, y0), current(x0 + 1, y0), fx);
        else if (f.tapX[j] == 0.0f)
            value = lerp(current(x0, y0), current(x0, y0 + 1), fy);
        else
            value = lerp(lerp(current(x0, y0), current(x0 + 1, y0), fx),
                         lerp(current(x0, y0 + 1), current(x0 + 1, y0 + 1), fx), fy);
        sum += value;
    }
    return sum * (1.0f / kOcclusionTaps) * transmittance;
}

// Whether every tap of pixel (x, y), reaching at most `reach` pixels (tapReachPixels), lands
// strictly inside the image, so that interiorOcclusionUpdate applies.
PENUMBRA_HD PENUMBRA_FORCEINLINE bool interiorPixel(const FrameConstants& f, int reach, int x,
                                                    int y) {
    return x >= reach && x < f.width - 1 - reach && y >= reach && y < f.height - 1 - reach;
}

// The last step of occlusion interval m (the point whose depth sets the tap footprint).
PENUMBRA_HD PENUMBRA_FORCEINLINE int intervalLastStep(const FrameConstants& f, int m) {
    return f.kFirst + (m + 1) * f.occlusionInterval - 1;
}

}  // namespace penumbra::render
