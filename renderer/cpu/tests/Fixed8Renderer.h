#pragma once

// The CPU renderer with the trilinear weights quantised to 8 fractional bits, as CUDA's texture
// units compute them (rounded down or to nearest): not a product renderer, but what explains the
// CPU–GPU difference in gpu_parity, gpu_view3d and the self-check's tests. The frame renderer's
// stages are instantiated for these weights in Fixed8Renderer.cpp, so the product's
// CpuRenderer carries only the exact ones.
#include "penumbra/render/CpuRenderer.h"

namespace penumbra::render::test {

class Fixed8Renderer final : public CpuRenderer {
  public:
    // Fixed8Truncate or Fixed8Round (Exact: the plain CpuRenderer).
    explicit Fixed8Renderer(Weights weights, int threads = 0);

  protected:
    Weights weights() const override { return weights_; }
    std::vector<float>* renderFrame(const cpu::FrameJob& job, bool uint8) override;

  private:
    Weights weights_;
};

}  // namespace penumbra::render::test
