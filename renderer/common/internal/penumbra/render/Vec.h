#pragma once

// A minimal float vector for code shared with the CUDA kernels (GLM stays on the host side).
#include <cmath>

#include "penumbra/render/Platform.h"

namespace penumbra::render {

struct Float3 {
    float x, y, z;
};

struct Float4 {
    float x, y, z, w;
};

PENUMBRA_HD PENUMBRA_FORCEINLINE Float3 make3(float x, float y, float z) {
    return {x, y, z};
}
PENUMBRA_HD PENUMBRA_FORCEINLINE Float3 operator+(Float3 a, Float3 b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
PENUMBRA_HD PENUMBRA_FORCEINLINE Float3 operator-(Float3 a, Float3 b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
PENUMBRA_HD PENUMBRA_FORCEINLINE Float3 operator*(Float3 a, float s) {
    return {a.x * s, a.y * s, a.z * s};
}
PENUMBRA_HD PENUMBRA_FORCEINLINE float dot(Float3 a, Float3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

// a·b rounded to float on its own, never fused with a following addition into one FMA (which
// nvcc does by default, and a host compiler may where the CPU has FMA). The ray setup and the
// horizon crossing search use it: their results decide whole step indices (a ray's first and
// last sample, where it stops), and a product fused on one backend and not on the other moved a
// ray's first sample by one step in about one pixel in a million (docs/gpu.md).
PENUMBRA_HD PENUMBRA_FORCEINLINE float roundedProduct(float a, float b) {
#if defined(__CUDA_ARCH__)
    return __fmul_rn(a, b);
#else
    float p = a * b;
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
    __asm__("" : "+x"(p));  // the product exists as a rounded float before any addition
#elif defined(__GNUC__) && defined(__aarch64__)
    __asm__("" : "+w"(p));
#endif
    return p;
#endif
}
PENUMBRA_HD PENUMBRA_FORCEINLINE Float3 roundedScale(Float3 a, float s) {
    return {roundedProduct(a.x, s), roundedProduct(a.y, s), roundedProduct(a.z, s)};
}
PENUMBRA_HD PENUMBRA_FORCEINLINE float roundedDot(Float3 a, Float3 b) {
    return roundedProduct(a.x, b.x) + roundedProduct(a.y, b.y) + roundedProduct(a.z, b.z);
}
PENUMBRA_HD PENUMBRA_FORCEINLINE float roundedLerp(float a, float b, float t) {
    return a + roundedProduct(t, b - a);
}

// a + t·(b − a): exact when a == b, which keeps an all-ones occlusion buffer exactly one.
PENUMBRA_HD PENUMBRA_FORCEINLINE float lerp(float a, float b, float t) {
    return a + t * (b - a);
}
PENUMBRA_HD PENUMBRA_FORCEINLINE float clampf(float v, float lo, float hi) {
    return v < lo ? lo : (v > hi ? hi : v);
}
PENUMBRA_HD PENUMBRA_FORCEINLINE float minf(float a, float b) {
    return a < b ? a : b;
}
PENUMBRA_HD PENUMBRA_FORCEINLINE float maxf(float a, float b) {
    return a > b ? a : b;
}

}  // namespace penumbra::render
