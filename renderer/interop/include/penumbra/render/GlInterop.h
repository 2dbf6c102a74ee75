#pragma once

// CUDA-OpenGL interop: the CUDA renderer writes its final 8-bit image straight into a GL pixel
// buffer object; the widget then uploads that buffer into its texture on the GPU
// (glTexSubImage2D from a bound GL_PIXEL_UNPACK_BUFFER), so the image never visits host memory.
// No CUDA or GL type appears here.
#include <memory>
#include <string>

#include "penumbra/render/CudaRenderer.h"

namespace penumbra::render {

class GlPixelBufferTarget {
  public:
    // Registers an existing GL buffer object of at least width × height × 4 bytes; the GL context
    // that owns it must be current. Throws RenderError when CUDA refuses (e.g. a software GL
    // context such as llvmpipe, or no CUDA device): callers then fall back to copying.
    GlPixelBufferTarget(unsigned int glBuffer, int width, int height);
    ~GlPixelBufferTarget();
    GlPixelBufferTarget(const GlPixelBufferTarget&) = delete;
    GlPixelBufferTarget& operator=(const GlPixelBufferTarget&) = delete;

    int width() const { return width_; }
    int height() const { return height_; }
    // Maps the buffer, renders into it, unmaps it (GL may use it once this returns).
    RenderStats render(CudaRenderer& renderer, const Scene& scene);

  private:
    void* resource_ = nullptr;  // cudaGraphicsResource*
    int width_, height_;
};

}  // namespace penumbra::render
