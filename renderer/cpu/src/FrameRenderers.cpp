// The CPU frame renderer's instances: its class (frame/FrameRenderer.h) with the definitions of
// its stages, for each voxel type, with exact trilinear weights (the GPU-like 8-bit ones are
// instantiated with the tests, renderer/cpu/tests/Fixed8Renderer.cpp).
#include "frame/FrameRenderer.h"
#include "frame/MarchComposite.h"
#include "frame/OcclusionWindows.h"
#include "frame/RaySetup.h"
#include "frame/StripScheduler.h"

namespace penumbra::render::cpu {

template class FrameRenderer<uint8_t, CpuRenderer::Weights::Exact>;
template class FrameRenderer<float, CpuRenderer::Weights::Exact>;

}  // namespace penumbra::render::cpu
