#include "Fixed8Renderer.h"

#include "frame/FrameRenderer.h"
#include "frame/MarchComposite.h"
#include "frame/OcclusionWindows.h"
#include "frame/RaySetup.h"
#include "frame/StripScheduler.h"

namespace penumbra::render {

namespace cpu {
template class FrameRenderer<uint8_t, CpuRenderer::Weights::Fixed8Truncate>;
template class FrameRenderer<float, CpuRenderer::Weights::Fixed8Truncate>;
template class FrameRenderer<uint8_t, CpuRenderer::Weights::Fixed8Round>;
template class FrameRenderer<float, CpuRenderer::Weights::Fixed8Round>;
}  // namespace cpu

namespace test {

Fixed8Renderer::Fixed8Renderer(Weights weights, int threads)
    : CpuRenderer(threads), weights_(weights) {}

std::vector<float>* Fixed8Renderer::renderFrame(const cpu::FrameJob& job, bool uint8) {
    using W = CpuRenderer::Weights;
    if (weights_ == W::Fixed8Round)
        return uint8 ? cpu::renderFrameWith<uint8_t, W::Fixed8Round>(job)
                     : cpu::renderFrameWith<float, W::Fixed8Round>(job);
    if (weights_ == W::Fixed8Truncate)
        return uint8 ? cpu::renderFrameWith<uint8_t, W::Fixed8Truncate>(job)
                     : cpu::renderFrameWith<float, W::Fixed8Truncate>(job);
    return CpuRenderer::renderFrame(job, uint8);
}

}  // namespace test
}  // namespace penumbra::render
