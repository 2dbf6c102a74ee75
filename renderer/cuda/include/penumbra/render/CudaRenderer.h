#pragma once

// The CUDA backend. Its header exposes no CUDA type, so that the app and the UI include it
// without the CUDA toolkit's headers.
#include <memory>
#include <string>
#include <vector>

#include "penumbra/render/Renderer.h"

namespace penumbra::render {

// Whether a CUDA device can be used; `detail` gets its name and memory, or the reason not.
// Never throws: a machine without a driver or a device simply answers false.
bool cudaDeviceUsable(std::string* detail = nullptr);
// "CUDA runtime 13.0, driver 13.0" (driver "none" where there is no driver).
std::string cudaRuntimeDescription();

// The volume does not fit in device memory. suggestedDownsample is the smallest integer factor
// per axis whose downsampled copy would fit.
class VolumeTooLargeError : public RenderError {
  public:
    VolumeTooLargeError(const std::string& message, int suggestedDownsample)
        : RenderError(message), suggestedDownsample(suggestedDownsample) {}
    int suggestedDownsample;
};

class CudaRenderer final : public Renderer {
  public:
    // How the barrier between occlusion intervals is realised.
    enum class Scheme {
        Graph,  // one launch per interval, captured in a CUDA graph (default)
        Plain,  // one launch per interval, launched one by one
        Naive,  // one launch per sample step, ray setup recomputed each time, no graph: the peer
        // One cooperative launch for all intervals; grid.sync() is the barrier between them.
        // Every pixel runs the same per-interval code as Graph, so the image is bit for bit the
        // same (gpu_parity checks it); falls back to Graph where cooperative launch is missing.
        Persistent,
        // Persistent, with each ray's colour and alpha kept in shared memory between intervals
        // instead of global memory; same per-pixel code, so again bit for bit the Graph image.
        Resident,
        // L intervals per launch (L = 8 where one interval's taps reach 1 pixel): each block
        // keeps its tile's occlusion buffer, grown by the L intervals' reach, and its rays'
        // accumulators in shared memory, and recomputes the margin rather than waiting for its
        // neighbours (OcclusionBatch.h). Same per-pixel code, so the Graph image bit for bit;
        // falls back to Graph where the taps reach more than 8 pixels.
        Batched,
    };

    explicit CudaRenderer(Scheme scheme = Scheme::Graph, int device = 0);
    ~CudaRenderer() override;
    CudaRenderer(const CudaRenderer&) = delete;
    CudaRenderer& operator=(const CudaRenderer&) = delete;

    std::string name() const override { return "cuda"; }
    std::string deviceName() const;
    void setScheme(Scheme scheme) { scheme_ = scheme; }
    Scheme scheme() const { return scheme_; }
    // The scheme the last DO frame actually used (a scheme falls back to Graph where it can't
    // run; EA frames use none and leave it unchanged).
    Scheme lastScheme() const { return lastScheme_; }

    // Renders and copies the float image back to the host.
    RenderStats render(const Scene& scene, Image& image) override;
    // Renders into device memory holding width × height RGBA8 pixels (row pitch in bytes), e.g. a
    // GL pixel buffer mapped through interop; nothing crosses to the host.
    RenderStats renderToDevice(const Scene& scene, void* deviceRgba8, int width, int height,
                               std::size_t pitch);
    // Renders and copies the RGBA8 image (over params.background) to the host.
    RenderStats renderRgba8(const Scene& scene, int width, int height, std::vector<uint8_t>& rgba);

    // Whether the occlusion intervals read each ray's 16-byte summary (its active intervals and
    // eye depth, stored by the set-up kernel) and skip the ray set-up where it has no sample (on
    // by default; the image is the same bit for bit either way). The benchmark measures both.
    void setRaySummaries(bool on) { raySummaries_ = on; }
    bool raySummaries() const { return raySummaries_; }

    // Whether occlusion updates whose taps all lie within one pixel read them as the 3×3 stencil
    // (RayMath.h's occlusionStencil; on by default) or as 8 bilinear lookups. The two agree up to
    // float rounding; the benchmark measures both.
    void setOcclusionStencil(bool on) { occlusionStencil_ = on; }
    bool occlusionStencil() const { return occlusionStencil_; }

    // Caps the device memory the volume may take (0: the device's free memory). For tests of the
    // "does not fit" path without a huge volume.
    void setDeviceMemoryLimit(std::size_t bytes) { memoryLimit_ = bytes; }

    // Caps the shared memory a Resident block takes for accumulators (0: all it may opt in to).
    // Shared memory and L1 share one array per multiprocessor, so more of one is less of the
    // other; the benchmark measures both ends.
    void setResidentSharedLimit(std::size_t bytes);

    // GPU time of the last frame's kernels (CUDA events), milliseconds.
    double lastGpuMilliseconds() const { return lastGpuMs_; }
    // The occlusion buffer after the last interval of the last DO render (host copy, for tests).
    std::vector<float> lastOcclusionBuffer() const;

  private:
    struct Impl;
    RenderStats renderInternal(const Scene& scene, int width, int height, void* rgba8,
                               std::size_t pitch, Image* image);

    std::unique_ptr<Impl> impl_;
    Scheme scheme_;
    Scheme lastScheme_ = Scheme::Graph;
    double lastGpuMs_ = 0.0;
    std::size_t memoryLimit_ = 0;
    bool raySummaries_ = true;
    bool occlusionStencil_ = true;
};

std::unique_ptr<Renderer> createCudaRenderer();

}  // namespace penumbra::render
