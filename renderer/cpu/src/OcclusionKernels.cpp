#include "OcclusionKernels.h"

namespace penumbra::render::cpu {

bool haveAvx2() {
    static const bool available = __builtin_cpu_supports("avx2");
    return available;
}

void RayStates::resize(std::size_t pixels) {
    const std::size_t padded = pixels + 8;
    for (auto* v : {&ox, &oy, &oz, &sx, &sy, &sz, &z0, &zs, &hitStep, &r, &g, &b, &a, &surfaceR,
                    &surfaceG, &surfaceB})
        v->assign(padded, 0.0f);
    for (auto* v : {&kBegin, &kEnd, &terminated, &hitSurface}) v->assign(padded, 0);
    kHit.assign(padded, kNoHit);
}

}  // namespace penumbra::render::cpu
