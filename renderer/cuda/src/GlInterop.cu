// CUDA-OpenGL interop for CudaRenderer's device images (DeviceImages.h): a GL pixel buffer object
// is registered with CUDA once, and each frame is copied into it device to device, with the GL
// context current (CUDA requires it for mapping). The widget then uploads the buffer into its
// texture on the GPU (glTexSubImage2D from the bound GL_PIXEL_UNPACK_BUFFER).
#include <cuda_runtime.h>
// cuda_gl_interop.h needs the GL types; GL/gl.h provides them.
#include <GL/gl.h>
#include <cuda_gl_interop.h>

#include <string>

#include "penumbra/render/CudaRenderer.h"

namespace penumbra::render {
namespace {

void check(cudaError_t status, const char* what) {
    if (status != cudaSuccess) {
        cudaGetLastError();  // not sticky: the next call must not report it again
        throw RenderError(std::string("CUDA-GL interop: ") + what + ": " +
                          cudaGetErrorName(status) + " (" + cudaGetErrorString(status) + ")");
    }
}

class RegisteredPixelBuffer final : public PixelBufferTarget {
  public:
    RegisteredPixelBuffer(unsigned int glBuffer, int width, int height)
        : width_(width), height_(height) {
        check(cudaGraphicsGLRegisterBuffer(&resource_, glBuffer,
                                           cudaGraphicsRegisterFlagsWriteDiscard),
              "registering the GL pixel buffer");
    }
    ~RegisteredPixelBuffer() override {
        if (resource_) cudaGraphicsUnregisterResource(resource_);
    }
    int width() const override { return width_; }
    int height() const override { return height_; }

    // Maps the buffer, copies `bytes` from `source` into it, unmaps it (GL may use it after).
    void copyFrom(const void* source, std::size_t bytes) {
        check(cudaGraphicsMapResources(1, &resource_), "mapping the GL pixel buffer");
        void* pointer = nullptr;
        std::size_t size = 0;
        cudaError_t status = cudaGraphicsResourceGetMappedPointer(&pointer, &size, resource_);
        if (status == cudaSuccess && size < bytes) status = cudaErrorInvalidValue;
        if (status == cudaSuccess)
            status = cudaMemcpy(pointer, source, bytes, cudaMemcpyDeviceToDevice);
        const cudaError_t unmapped = cudaGraphicsUnmapResources(1, &resource_);
        check(status, "copying the frame into the GL pixel buffer");
        check(unmapped, "unmapping the GL pixel buffer");
    }

  private:
    cudaGraphicsResource* resource_ = nullptr;
    int width_, height_;
};

}  // namespace

std::unique_ptr<PixelBufferTarget> CudaRenderer::registerPixelBuffer(unsigned int glBuffer,
                                                                     int width, int height) {
    return std::make_unique<RegisteredPixelBuffer>(glBuffer, width, height);
}

void CudaRenderer::copyToPixelBuffer(const DeviceImage& image, PixelBufferTarget& target) {
    auto* buffer = dynamic_cast<RegisteredPixelBuffer*>(&target);
    if (!buffer) throw RenderError("CUDA-GL interop: not a pixel buffer registered by CUDA");
    if (image.width() != target.width() || image.height() != target.height())
        throw RenderError("CUDA-GL interop: the frame and the pixel buffer differ in size");
    buffer->copyFrom(pixelsOf(image), static_cast<std::size_t>(image.width()) * image.height() * 4);
}

}  // namespace penumbra::render
