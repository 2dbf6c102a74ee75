#pragma once

// The CUDA backend. Its header exposes no CUDA type, so that the app and the UI include it
// without the CUDA toolkit's headers. It has one schedule for the occlusion intervals, the graph
// of interval kernels; the schedules it is measured against live in tests/gpu.
#include <memory>
#include <string>
#include <vector>

#include "penumbra/render/DeviceImages.h"
#include "penumbra/render/Renderer.h"

namespace penumbra::render {

// Whether a CUDA device can be used; `detail` gets its name and memory, or the reason not.
// Never throws: a machine without a driver or a device simply answers false.
bool cudaDeviceUsable(std::string* detail = nullptr);
// "CUDA runtime 13.0, driver 13.0" (driver "none" where there is no driver).
std::string cudaRuntimeDescription();

class CudaRenderer final : public Renderer, public DeviceImageRendering {
  public:
    explicit CudaRenderer(int device = 0);
    ~CudaRenderer() override;
    CudaRenderer(const CudaRenderer&) = delete;
    CudaRenderer& operator=(const CudaRenderer&) = delete;

    std::string name() const override { return "cuda"; }
    std::string deviceName() const;

    // Renders and copies the float image back to the host.
    RenderStats render(const Scene& scene, Image& image) override;
    // Renders into device memory holding width × height RGBA8 pixels (row pitch in bytes).
    RenderStats renderToDevice(const Scene& scene, void* deviceRgba8, int width, int height,
                               std::size_t pitch);
    // Renders and copies the RGBA8 image (over params.background) to the host.
    RenderStats renderRgba8(const Scene& scene, int width, int height, std::vector<uint8_t>& rgba);

    // Frames kept on the device and copied into a GL pixel buffer (DeviceImages.h). Registering
    // throws where the build has no CUDA-GL interop (no GL headers) or CUDA refuses the buffer.
    DeviceImageRendering* deviceImages() override { return this; }
    std::shared_ptr<const DeviceImage> renderDeviceImage(const Scene& scene, int width, int height,
                                                         RenderStats& stats) override;
    std::unique_ptr<PixelBufferTarget> registerPixelBuffer(unsigned int glBuffer, int width,
                                                           int height) override;
    void copyToPixelBuffer(const DeviceImage& image, PixelBufferTarget& target) override;

    // Caps the device memory the volume may take (0: the device's free memory), e.g. to leave
    // room for other work; a volume over the cap throws VolumeTooLargeError.
    void setDeviceMemoryLimit(std::size_t bytes) { memoryLimit_ = bytes; }

    // Streamed volumes (Scene::bricks) render from a pool of brick slots on the device, filled
    // by the rays' requests after each frame (ray-guided streaming; BrickUse::uploads counts
    // what the next frame will read). The pool takes `bytes` (0, the default: half of the
    // device's free memory when the volume's first frame comes); a new budget applies from the
    // next volume.
    bool rendersBricks() const override { return true; }
    void setBrickBudget(std::size_t bytes) override { brickBudget_ = bytes; }
    // Frees the device copies: the volume texture and the brick pool.
    void releaseVolumeCopies() override;

    // GPU time of the last frame's kernels (CUDA events), milliseconds.
    double lastGpuMilliseconds() const;
    // The occlusion buffer after the last interval of the last DO render (host copy, for tests).
    std::vector<float> lastOcclusionBuffer() const;

    struct Impl;

  private:
    // The device pointer of an image this renderer made (throws RenderError for any other).
    static const void* pixelsOf(const DeviceImage& image);
    RenderStats renderInternal(const Scene& scene, int width, int height, void* rgba8,
                               std::size_t pitch, Image* image);

    std::unique_ptr<Impl> impl_;
    std::size_t memoryLimit_ = 0;
    std::size_t brickBudget_ = 0;
};

std::unique_ptr<Renderer> createCudaRenderer();

}  // namespace penumbra::render
