#include "FusedRaySetup.h"

namespace penumbra::render::test {

bool fusedSetupCompiledWithFma() {
#if defined(__FMA__)
    return true;
#else
    return false;
#endif
}

RaySetup setupRayWithFusedMultiplyAdd(const FrameConstants& f, int px, int py, float surfaceT) {
    return setupRay(f, px, py, surfaceT);
}

SurfaceHit intersectSurfacesWithFusedMultiplyAdd(const FrameConstants& f, const SurfaceSet& set,
                                                 int px, int py) {
    return intersectSurfaces(f, set, px, py);
}

}  // namespace penumbra::render::test
