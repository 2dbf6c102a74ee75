#pragma once

// The schedules the product's CUDA renderer (graph) is measured against: the same device stages
// and resources (renderer/cuda/src/DeviceStages.cuh, FrameResources.cuh), with the occlusion
// intervals run another way. Benchmark peers only (gpu_bench, gpu_parity); the application never
// sees them. Every scheme runs the same per-pixel code as the graph, so the images are the graph's
// bit for bit (gpu_parity checks it).
#include <memory>
#include <vector>

#include "penumbra/render/Renderer.h"

namespace penumbra::render::gpu {

class PeerRenderer final : public Renderer {
  public:
    enum class Scheme {
        Graph,  // the product's: one launch per interval, captured in a CUDA graph
        Plain,  // one launch per interval, launched one by one
        // One cooperative launch for all intervals; grid.sync() is the barrier between them.
        // Falls back to Graph where cooperative launch is missing.
        Persistent,
        // Persistent, with each ray's colour and alpha kept in shared memory between intervals.
        Resident,
        // L intervals per launch (L = 8 where one interval's taps reach 1 pixel): each block keeps
        // its tile's occlusion buffer, grown by the L intervals' reach, and its rays'
        // accumulators in shared memory, and recomputes the margin rather than waiting for its
        // neighbours (OcclusionBatch.h). Falls back to Graph where the taps reach over 8 pixels.
        Batched,
    };

    explicit PeerRenderer(Scheme scheme = Scheme::Graph, int device = 0);
    ~PeerRenderer() override;

    std::string name() const override { return "cuda-peer"; }
    void setScheme(Scheme scheme) { scheme_ = scheme; }
    Scheme scheme() const { return scheme_; }
    // The scheme the last DO frame actually used (after any fall-back to Graph).
    Scheme lastScheme() const { return lastScheme_; }

    RenderStats render(const Scene& scene, Image& image) override;
    RenderStats renderRgba8(const Scene& scene, int width, int height, std::vector<uint8_t>& rgba);

    // Whether the interval kernels read each ray's 16-byte summary (the product does), and
    // whether occlusion updates within one pixel read the 3×3 stencil (the product does).
    void setRaySummaries(bool on);
    void setOcclusionStencil(bool on);
    // Plain scheme only, to separate the interval's costs: 1 runs only the rays' set-up, 2 also
    // fetches and classifies their samples, 3 also composites them; none updates the occlusion
    // (the image is not the product's). 0, the default: the full interval.
    void setStagesOnly(int stages);
    // Caps the shared memory a Resident block takes for accumulators (0: all it may opt in to).
    void setResidentSharedLimit(std::size_t bytes);
    double lastGpuMilliseconds() const;

    struct Impl;

  private:
    RenderStats renderInternal(const Scene& scene, int width, int height, void* rgba8,
                               std::size_t pitch, Image* image);
    std::unique_ptr<Impl> impl_;
    Scheme scheme_;
    Scheme lastScheme_ = Scheme::Graph;
};

}  // namespace penumbra::render::gpu
