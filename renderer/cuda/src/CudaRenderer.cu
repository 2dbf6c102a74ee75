// The CUDA backend of the directional-occlusion ray caster: the stages of DeviceStages.cuh on the
// resources of FrameResources.cuh, with the occlusion intervals run as one CUDA graph of interval
// kernels, the kernel boundary being the barrier between intervals (docs/renderer.md).
#include <cuda_runtime.h>

#include <cstring>
#include <string>

#include "FrameResources.cuh"
#include "penumbra/render/CudaRenderer.h"

namespace penumbra::render {

bool cudaDeviceUsable(std::string* detail) {
    int count = 0;
    const cudaError_t status = cudaGetDeviceCount(&count);
    if (status != cudaSuccess || count == 0) {
        if (detail)
            *detail = status == cudaSuccess
                          ? "no CUDA device"
                          : std::string("no CUDA device (") + cudaGetErrorString(status) + ")";
        cudaGetLastError();  // clear the sticky-free error
        return false;
    }
    cudaDeviceProp props{};
    if (cudaGetDeviceProperties(&props, 0) != cudaSuccess) {
        if (detail) *detail = "CUDA device 0 cannot be queried";
        return false;
    }
    if (detail)
        *detail = std::string(props.name) + ", " + std::to_string(props.totalGlobalMem >> 20) +
                  " MiB, compute capability " + std::to_string(props.major) + "." +
                  std::to_string(props.minor);
    return true;
}

std::string cudaRuntimeDescription() {
    int runtime = 0, driver = 0;
    cudaRuntimeGetVersion(&runtime);
    const bool hasDriver = cudaDriverGetVersion(&driver) == cudaSuccess && driver > 0;
    cudaGetLastError();
    auto version = [](int v) {
        return std::to_string(v / 1000) + "." + std::to_string(v % 1000 / 10);
    };
    return "CUDA runtime " + version(runtime) + ", driver " +
           (hasDriver ? version(driver) : std::string("none"));
}

namespace {

// A frame kept on the device (DeviceImages.h): RGBA8 rows, tightly packed.
struct CudaDeviceImage final : DeviceImage {
    DeviceArray<uchar4> pixels;
    int w = 0, h = 0;
    int width() const override { return w; }
    int height() const override { return h; }
};

}  // namespace

struct CudaRenderer::Impl : FrameResources {
    // Device images handed out; one nobody else holds any more is reused for the next frame.
    std::vector<std::shared_ptr<CudaDeviceImage>> images;

    std::shared_ptr<CudaDeviceImage> freeImage(int width, int height) {
        for (auto& image : images)
            if (image.use_count() == 1 && image->w == width && image->h == height) return image;
        images.erase(std::remove_if(images.begin(), images.end(),
                                    [](const auto& image) { return image.use_count() == 1; }),
                     images.end());
        auto image = std::make_shared<CudaDeviceImage>();
        image->pixels.ensure(static_cast<std::size_t>(width) * height, "cudaMalloc (device frame)");
        image->w = width;
        image->h = height;
        images.push_back(image);
        return image;
    }
};

CudaRenderer::CudaRenderer(int device) : impl_(std::make_unique<Impl>()) {
    std::string detail;
    if (!cudaDeviceUsable(&detail))
        throw RenderError("the CUDA backend is not available: " + detail);
    impl_->device = device;
    PENUMBRA_CUDA(cudaSetDevice(device));
    cudaDeviceProp props{};
    PENUMBRA_CUDA(cudaGetDeviceProperties(&props, device));
    impl_->deviceName = props.name;
    PENUMBRA_CUDA(cudaStreamCreateWithFlags(&impl_->stream, cudaStreamNonBlocking));
    PENUMBRA_CUDA(cudaEventCreate(&impl_->start));
    PENUMBRA_CUDA(cudaEventCreate(&impl_->stop));
}

CudaRenderer::~CudaRenderer() = default;

std::string CudaRenderer::deviceName() const {
    return impl_->deviceName;
}

double CudaRenderer::lastGpuMilliseconds() const {
    return impl_->lastGpuMs;
}

RenderStats CudaRenderer::render(const Scene& scene, Image& image) {
    if (image.width <= 0 || image.height <= 0)
        throw RenderError("render: resize the image before rendering");
    return renderInternal(scene, image.width, image.height, nullptr, 0, &image);
}

RenderStats CudaRenderer::renderToDevice(const Scene& scene, void* deviceRgba8, int width,
                                         int height, std::size_t pitch) {
    if (!deviceRgba8) throw RenderError("render: no device image to render into");
    return renderInternal(scene, width, height, deviceRgba8, pitch, nullptr);
}

RenderStats CudaRenderer::renderRgba8(const Scene& scene, int width, int height,
                                      std::vector<uint8_t>& out) {
    impl_->rgba.ensure(static_cast<std::size_t>(width) * height, "cudaMalloc (RGBA image)");
    RenderStats stats = renderInternal(scene, width, height, impl_->rgba.data,
                                       static_cast<std::size_t>(width) * 4, nullptr);
    out.resize(static_cast<std::size_t>(width) * height * 4);
    PENUMBRA_CUDA(cudaMemcpy(out.data(), impl_->rgba.data, out.size(), cudaMemcpyDeviceToHost));
    return stats;
}

std::shared_ptr<const DeviceImage> CudaRenderer::renderDeviceImage(const Scene& scene, int width,
                                                                   int height, RenderStats& stats) {
    auto image = impl_->freeImage(width, height);
    stats = renderInternal(scene, width, height, image->pixels.data,
                           static_cast<std::size_t>(width) * 4, nullptr);
    if (stats.cancelled) return nullptr;
    return image;
}

const void* CudaRenderer::pixelsOf(const DeviceImage& image) {
    const auto* ours = dynamic_cast<const CudaDeviceImage*>(&image);
    if (!ours) throw RenderError("CUDA renderer: not a device image of the CUDA renderer");
    return ours->pixels.data;
}

void CudaRenderer::releaseVolumeCopies() {
    std::lock_guard lock(g_frameMutex);
    impl_->releaseBrickPool();
    impl_->releaseVolume();
}

std::vector<float> CudaRenderer::lastOcclusionBuffer() const {
    return impl_->occlusionBufferCopy();
}

RenderStats CudaRenderer::renderInternal(const Scene& scene, int width, int height, void* rgba8,
                                         std::size_t pitch, Image* image) {
    Impl& d = *impl_;
    d.brickBudget = brickBudget_;
    return d.renderFrame(scene, width, height, rgba8, pitch, image, memoryLimit_, cancelFlag(),
                         [&](const FrameConstants& f, dim3 grid, dim3 block) {
                             return d.runGraphSchedule(f, grid, block);
                         });
}

#if !PENUMBRA_HAVE_GL_INTEROP
// Built without GL headers: no interop (GlInterop.cu defines these where they exist).
std::unique_ptr<PixelBufferTarget> CudaRenderer::registerPixelBuffer(unsigned int, int, int) {
    throw RenderError("CUDA-GL interop: this build has none (no GL headers at build time)");
}
void CudaRenderer::copyToPixelBuffer(const DeviceImage&, PixelBufferTarget&) {
    throw RenderError("CUDA-GL interop: this build has none (no GL headers at build time)");
}
#endif

std::unique_ptr<Renderer> createCudaRenderer() {
    return std::make_unique<CudaRenderer>();
}

}  // namespace penumbra::render
