#pragma once

// Per-ray arithmetic of the directional-occlusion ray caster, shared verbatim by the CPU
// backend and the CUDA kernels (PENUMBRA_HD). The CPU output is the oracle for the CUDA one, so
// any change here changes both.
#include "penumbra/render/Frame.h"

namespace penumbra::render {

struct RaySetup {
    Float3 originVoxel;  // voxel coordinates of the ray's near-plane point (step 0)
    Float3 stepVoxel;    // voxel-space displacement of one step Δt
    int kBegin, kEnd;    // the steps inside the volume box and before any slice plane
                         // (kBegin > kEnd: no volume sample)
    float zEye0, zEyeStep;  // eye-space z at step 0 and its change per step
    int kHit;            // the step slot of the first slice plane hit (kNoHit: none)
    float hitStep;       // where exactly, in steps (t / Δt)
};

inline constexpr int kNoHit = 0x7fffffff;

PENUMBRA_HD PENUMBRA_FORCEINLINE Float3 affinePoint(const float* m, Float3 p) {
    return {m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3], m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
            m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]};
}

PENUMBRA_HD PENUMBRA_FORCEINLINE Float3 affineVector(const float* m, Float3 v) {
    return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[4] * v.x + m[5] * v.y + m[6] * v.z,
            m[8] * v.x + m[9] * v.y + m[10] * v.z};
}

// The ray of pixel (px, py): r(t) = n + t·d, d = (f − n)/|f − n|, sampled at t = k·Δt and
// clipped to the volume's box.
PENUMBRA_HD PENUMBRA_FORCEINLINE RaySetup setupRay(const FrameConstants& f, int px, int py) {
    const float x = static_cast<float>(px), y = static_cast<float>(py);
    const Float3 n = f.nearOrigin + f.nearPerPixelX * x + f.nearPerPixelY * y;
    const Float3 far = f.farOrigin + f.farPerPixelX * x + f.farPerPixelY * y;
    Float3 d = far - n;
    const float length = sqrtf(dot(d, d));
    d = d * (1.0f / length);
    RaySetup r;
    r.originVoxel = affinePoint(f.worldToVoxel, n);
    const Float3 dv = affineVector(f.worldToVoxel, d);
    r.stepVoxel = dv * f.step;
    r.zEye0 = f.viewZ[0] * n.x + f.viewZ[1] * n.y + f.viewZ[2] * n.z + f.viewZ[3];
    r.zEyeStep = (f.viewZ[0] * d.x + f.viewZ[1] * d.y + f.viewZ[2] * d.z) * f.step;
    // Slab test in voxel space; t is world distance along d (the affine map keeps it).
    float t0 = 0.0f, t1 = length;
    const float o[3] = {r.originVoxel.x, r.originVoxel.y, r.originVoxel.z};
    const float dir[3] = {dv.x, dv.y, dv.z};
    const float lo[3] = {f.boxMin.x, f.boxMin.y, f.boxMin.z};
    const float hi[3] = {f.boxMax.x, f.boxMax.y, f.boxMax.z};
    for (int a = 0; a < 3; ++a) {
        if (dir[a] == 0.0f) {
            if (o[a] < lo[a] || o[a] > hi[a]) t1 = -1.0f;
            continue;
        }
        const float inv = 1.0f / dir[a];
        float ta = (lo[a] - o[a]) * inv, tb = (hi[a] - o[a]) * inv;
        if (ta > tb) {
            const float s = ta;
            ta = tb;
            tb = s;
        }
        t0 = maxf(t0, ta);
        t1 = minf(t1, tb);
    }
    r.kHit = kNoHit;
    r.hitStep = 0.0f;
    if (t1 < t0) {
        r.kBegin = 1;
        r.kEnd = 0;
        return r;
    }
    // The first slice plane inside [t0, t1]: the ray composites it as an opaque sample at step
    // slot ⌈t/Δt⌉ and stops there.
    float tHit = t1 + 1.0f;
    for (int i = 0; i < f.planeCount; ++i) {
        const int a = f.planeAxis[i];
        if (dir[a] == 0.0f) continue;
        const float t = (f.planePosition[i] - o[a]) / dir[a];
        if (t >= t0 && t <= t1 && t < tHit) tHit = t;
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

PENUMBRA_HD PENUMBRA_FORCEINLINE Float3 samplePosition(const RaySetup& r, int k) {
    const float kf = static_cast<float>(k);
    return {r.originVoxel.x + r.stepVoxel.x * kf, r.originVoxel.y + r.stepVoxel.y * kf,
            r.originVoxel.z + r.stepVoxel.z * kf};
}

// Transfer-table lookup at table coordinate x, linear between entries, clamped at the ends.
// `table[i]` yields entry i (a pointer on the CPU, a 1D texture fetch on the GPU).
template <typename Table>
PENUMBRA_HD PENUMBRA_FORCEINLINE Float4 classify(const Table& table, int count, float x) {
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
PENUMBRA_HD PENUMBRA_FORCEINLINE void composite(RayAccumulator& acc, Float4 s, float ambient, float visibility,
                                                int earlyTermination) {
    if (acc.terminated) return;
    const float w = (1.0f - acc.a) * s.w;
    const float light = w * ambient * visibility;
    acc.r += s.x * light;
    acc.g += s.y * light;
    acc.b += s.z * light;
    acc.a += w;
    if (earlyTermination && acc.a >= kTerminationAlpha) acc.terminated = true;
}

// The slice plane a ray stops at, composited as one fully opaque sample with the colour the
// transfer function gives the volume's value there. Returns the factor (0) it applies to the
// ray's transmittance. `value` is the volume sampled at samplePosition(ray, hitStep).
template <typename Table>
PENUMBRA_HD PENUMBRA_FORCEINLINE float compositePlane(RayAccumulator& acc, const Table& table, int count, float tableX,
                                                      float ambient, float visibility) {
    Float4 s = classify(table, count, tableX);
    s.w = 1.0f;
    composite(acc, s, ambient, visibility, 0);
    acc.terminated = true;
    return 0.0f;
}

PENUMBRA_HD PENUMBRA_FORCEINLINE Float3 positionAtStep(const RaySetup& r, float step) {
    return {r.originVoxel.x + r.stepVoxel.x * step, r.originVoxel.y + r.stepVoxel.y * step,
            r.originVoxel.z + r.stepVoxel.z * step};
}

// Bilinear lookup in a W×H float buffer at continuous pixel coordinates (pixel centres at
// integers), clamped to the edge.
PENUMBRA_HD PENUMBRA_FORCEINLINE float sampleBuffer(const float* buffer, int w, int h, float x, float y) {
    x = clampf(x, 0.0f, static_cast<float>(w - 1));
    y = clampf(y, 0.0f, static_cast<float>(h - 1));
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
    const int x1 = x0 + 1 < w ? x0 + 1 : x0, y1 = y0 + 1 < h ? y0 + 1 : y0;
    const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
    const float top = lerp(buffer[y0 * w + x0], buffer[y0 * w + x1], fx);
    const float bottom = lerp(buffer[y1 * w + x0], buffer[y1 * w + x1], fx);
    return lerp(top, bottom, fy);
}

// Perspective correction c = (x_d / w_d, y_d / w_d), (x_d, y_d, z_d, w_d) = P · (1, 1, z, 1),
// then the tap positions p_d = xy_d + c ⊗ p in pixels around pixel (px, py).
PENUMBRA_HD PENUMBRA_FORCEINLINE void tapScale(const FrameConstants& f, float zEye, float& sx, float& sy) {
    const float xd = f.projRow0[0] + f.projRow0[1] + f.projRow0[2] * zEye + f.projRow0[3];
    const float yd = f.projRow1[0] + f.projRow1[1] + f.projRow1[2] * zEye + f.projRow1[3];
    const float wd = f.projRow3[0] + f.projRow3[1] + f.projRow3[2] * zEye + f.projRow3[3];
    sx = xd / wd * f.halfWidth;
    sy = -(yd / wd) * f.halfHeight;  // image rows grow downwards
}

// The new occlusion value of pixel (px, py): the mean of the 8 taps of the current buffer around
// it, times the transmittance of the pixel's own samples over the interval.
PENUMBRA_HD PENUMBRA_FORCEINLINE float occlusionUpdate(const FrameConstants& f, const float* current, int px,
                                                       int py, float zEye, float transmittance) {
    float sx, sy;
    tapScale(f, zEye, sx, sy);
    const float x = static_cast<float>(px), y = static_cast<float>(py);
    float sum = 0.0f;
    for (int j = 0; j < kOcclusionTaps; ++j)
        sum += sampleBuffer(current, f.width, f.height, x + sx * f.tapX[j], y + sy * f.tapY[j]);
    return sum * (1.0f / kOcclusionTaps) * transmittance;
}

// The last step of occlusion interval m (the point whose depth sets the tap footprint).
PENUMBRA_HD PENUMBRA_FORCEINLINE int intervalLastStep(const FrameConstants& f, int m) {
    return f.kFirst + (m + 1) * f.occlusionInterval - 1;
}

}  // namespace penumbra::render
