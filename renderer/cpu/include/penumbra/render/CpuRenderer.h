#pragma once

#include <cstddef>
#include <memory>

#include <vector>

#include "penumbra/render/Renderer.h"

namespace penumbra::render {

namespace cpu {
struct BlockedVolume;
struct FrameStorage;
struct FrameJob;
}  // namespace cpu

// The CPU backend: the definition of the algorithm, the fallback without CUDA and the oracle the
// CUDA backend is tested against. The rows are swept in skewed strips on a pool of threads, each
// strip waiting only for the one above it, so that every update still reads a complete previous
// buffer where it reads it (docs/renderer.md). Results do not depend on the number of threads.
// A renderer keeps its last frame's per-pixel state for the next one; one frame at a time.
class CpuRenderer : public Renderer {
  public:
    // How trilinear weights are computed. Exact, in float, is the renderer's. The emulations
    // quantise each weight to 8 fractional bits as CUDA's texture units do (CUDA C++ Programming
    // Guide, "Linear Filtering"), rounding down or to nearest; they exist only to explain the
    // CPU–GPU difference, so they are built with the tests (renderer/cpu/tests/Fixed8Renderer.h).
    enum class Weights { Exact, Fixed8Truncate, Fixed8Round };

    explicit CpuRenderer(int threads = 0);  // 0: all hardware threads

    std::string name() const override { return "cpu"; }
    bool rendersBricks() const override { return true; }
    RenderStats render(const Scene& scene, Image& image) override;

    // The occlusion buffer after the last interval of the last DO render (row-major, W×H). An
    // entry that no ray read again after some interval keeps the value it had then.
    const std::vector<float>& lastOcclusionBuffer() const { return *current_; }
    int threads() const { return threads_; }
    // The occlusion update runs 8 pixels at a time with AVX2 where the CPU has it, bit for bit
    // like the scalar code; off forces the scalar path (for tests that prove that).
    void setVectorised(bool on) { vectorised_ = on; }
    // Occlusion updates whose taps lie within one pixel read them as a 3×3 stencil (RayMath.h;
    // on by default) or, off, as 8 bilinear lookups: the same value up to float rounding.
    void setOcclusionStencil(bool on) { occlusionStencil_ = on; }
    // Interactive frames of a volume at least kCoarseLevelMinEdge voxels wide along storage axes 1
    // and 2 (inline and crossline; at most kCoarseLevelMaxVoxels in all) sample a copy that keeps
    // every other voxel along those two axes and every sample along axis 0 (time or depth, where
    // seismic reflectors are a few samples thick). It is built on the first such frame and kept
    // for the volume's identity and revision. A small frame's rays are sparse against the voxels
    // and miss the cache at nearly every sample; the copy is a quarter of the size. Final frames
    // always sample the volume itself. Off: interactive frames do too.
    void setInteractiveCoarseLevel(bool on) { coarseLevelOn_ = on; }
    bool holdsCoarseLevel() const { return coarse_ != nullptr; }
    // The vector march samples a blocked copy of the volume (and of its coarse level), in blocks
    // of 8³ cells stored with their far faces so that a sample's corners lie in one block: the
    // same values bit for bit, with far fewer cache misses. Each copy takes about 1.42× its
    // volume's memory; it is built on the first frame that samples the volume (at most
    // kBlockedCopyMaxVoxels voxels; larger volumes are sampled in place) and kept for the
    // volume's identity and revision. Off: the march samples the volume itself.
    void setBlockedCopies(bool on) { blockedCopiesOn_ = on; }
    bool holdsBlockedCopy() const { return blocked_[0] != nullptr || blocked_[1] != nullptr; }
    void releaseVolumeCopies() override {
        coarse_.reset();
        blocked_[0].reset();
        blocked_[1].reset();
        frameStorage_.reset();
    }
    static constexpr int kCoarseLevelMinEdge = 64;
    static constexpr std::size_t kCoarseLevelMaxVoxels = std::size_t{1} << 28;
    static constexpr std::size_t kBlockedCopyMaxVoxels = std::size_t{1} << 28;

  protected:
    // One frame by the frame renderer of the scene's voxel type and these weights: the exact ones
    // here; a test renderer derives the 8-bit ones.
    virtual Weights weights() const { return Weights::Exact; }
    virtual std::vector<float>* renderFrame(const cpu::FrameJob& job, bool uint8);

  private:
    struct VolumeKey;
    struct CoarseLevel;
    struct BlockedCopy;
    const VolumeView* coarseLevelFor(const Scene& scene);
    // The blocked copy of v (slot 0: the scene's volume, 1: its coarse level), built if need be;
    // null where the vector march cannot read one.
    const cpu::BlockedVolume* blockedCopyFor(const VolumeView& v, int slot);
    int threads_;
    bool vectorised_ = true;
    bool occlusionStencil_ = true;
    bool coarseLevelOn_ = true;
    bool blockedCopiesOn_ = true;
    std::shared_ptr<CoarseLevel> coarse_;
    std::shared_ptr<BlockedCopy> blocked_[2];
    std::vector<float> bufferA_, bufferB_;
    std::vector<float>* current_ = &bufferA_;
    // The frames' per-pixel state (rays, occlusion windows), kept for the next frame.
    std::shared_ptr<cpu::FrameStorage> frameStorage_;
    cpu::FrameStorage& frameStorage();
};

}  // namespace penumbra::render

#include "penumbra/render/Picking.h"
