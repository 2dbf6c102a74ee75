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
