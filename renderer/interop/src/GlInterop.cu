#include <cuda_runtime.h>
// cuda_gl_interop.h needs the GL types; GL/gl.h provides them.
#include <GL/gl.h>
#include <cuda_gl_interop.h>

#include <string>

#include "penumbra/render/GlInterop.h"

namespace penumbra::render {
namespace {

void check(cudaError_t status, const char* what) {
    if (status != cudaSuccess)
        throw RenderError(std::string("CUDA-GL interop: ") + what + ": " +
                          cudaGetErrorName(status) + " (" + cudaGetErrorString(status) + ")");
}

}  // namespace

GlPixelBufferTarget::GlPixelBufferTarget(unsigned int glBuffer, int width, int height)
    : width_(width), height_(height) {
    std::string detail;
    if (!cudaDeviceUsable(&detail)) throw RenderError("CUDA-GL interop: " + detail);
    cudaGraphicsResource* resource = nullptr;
    check(cudaGraphicsGLRegisterBuffer(&resource, glBuffer, cudaGraphicsRegisterFlagsWriteDiscard),
          "registering the GL pixel buffer");
    resource_ = resource;
}

GlPixelBufferTarget::~GlPixelBufferTarget() {
    if (resource_) cudaGraphicsUnregisterResource(static_cast<cudaGraphicsResource*>(resource_));
}

RenderStats GlPixelBufferTarget::render(CudaRenderer& renderer, const Scene& scene) {
    auto* resource = static_cast<cudaGraphicsResource*>(resource_);
    check(cudaGraphicsMapResources(1, &resource), "mapping the GL pixel buffer");
    void* pointer = nullptr;
    std::size_t bytes = 0;
    RenderStats stats;
    try {
        check(cudaGraphicsResourceGetMappedPointer(&pointer, &bytes, resource),
              "getting the mapped pointer");
        if (bytes < static_cast<std::size_t>(width_) * height_ * 4)
            throw RenderError("CUDA-GL interop: the GL pixel buffer is smaller than the image");
        stats = renderer.renderToDevice(scene, pointer, width_, height_,
                                        static_cast<std::size_t>(width_) * 4);
    } catch (...) {
        cudaGraphicsUnmapResources(1, &resource);
        throw;
    }
    check(cudaGraphicsUnmapResources(1, &resource), "unmapping the GL pixel buffer");
    return stats;
}

}  // namespace penumbra::render
