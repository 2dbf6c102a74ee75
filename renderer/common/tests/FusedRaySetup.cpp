#include "FusedRaySetup.h"

namespace penumbra::render::test {

bool fusedSetupCompiledWithFma() {
#if defined(__FMA__)
    return true;
#else
    return false;
#endif
}

RaySetup setupRayWithFusedMultiplyAdd(const FrameConstants& f, int px, int py) {
    return setupRay(f, px, py);
}

}  // namespace penumbra::render::test
