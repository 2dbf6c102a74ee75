#pragma once

// The shared ray setup compiled as a compiler that fuses multiply-adds compiles it
// (FusedRaySetup.cpp is built with -mfma -ffp-contract=fast where the compiler targets x86-64),
// standing in for nvcc, which fuses a·b + c into one FMA by default.
#include "penumbra/render/RayMath.h"

namespace penumbra::render::test {

// Whether FusedRaySetup.cpp was compiled with FMA instructions allowed.
bool fusedSetupCompiledWithFma();
RaySetup setupRayWithFusedMultiplyAdd(const FrameConstants& f, int px, int py,
                                      float surfaceT = kNoSurface);
SurfaceHit intersectSurfacesWithFusedMultiplyAdd(const FrameConstants& f, const SurfaceSet& set,
                                                 int px, int py);

}  // namespace penumbra::render::test
