#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include "penumbra/render/Export.h"

#include "penumbra/render/Image.h"
#include "penumbra/render/Scene.h"

namespace penumbra::render {

struct PENUMBRA_RENDER_EXPORT RenderStats {
    std::string backend;
    uint64_t samples = 0;       // volume samples taken (trilinear fetches)
    int intervals = 0;          // occlusion-buffer updates (barriers)
    float step = 0.0f;          // Δt the frame took, world units (streamed: its level's, Frame.h)
    double milliseconds = 0.0;  // wall time of the render call
    int width = 0, height = 0;
    bool cancelled = false;  // stopped early through the cancel flag: the image is partial
    BrickUse bricks;         // streamed volumes (Scene::bricks) only
};

class DeviceImageRendering;

// Renders a scene into an image of the image's current size (resize it first).
/// Every method but render throws nothing.
class PENUMBRA_RENDER_EXPORT Renderer {
  public:
    virtual ~Renderer() = default;
    virtual std::string name() const = 0;
    /// Renders `scene` into `image` (resized first). Throws RenderError for what prevents the
    /// frame, with a readable message: an image of no size, a scene that breaks the definition
    /// (no volume, a transfer table of the wrong size, a step, interval, cone angle or light out
    /// of range or not finite, too many planes or surfaces), streamed bricks for a renderer that
    /// does not render them, or a device failure; VolumeTooLargeError where the volume does not
    /// fit in device memory. A cancelled frame is no error (stats.cancelled).
    virtual RenderStats render(const Scene& scene, Image& image) = 0;

    // The optional capability of keeping frames in device memory and handing them to GL without
    // a copy through the host (DeviceImages.h); null for renderers without it (the CPU's).
    virtual DeviceImageRendering* deviceImages() { return nullptr; }

    // Whether it renders streamed volumes (Scene::bricks); others throw RenderError for them.
    virtual bool rendersBricks() const { return false; }
    // The device memory a renderer that keeps streamed bricks in a device pool gives them, in
    // bytes (0: its default); renderers without a pool ignore it.
    virtual void setBrickBudget(std::size_t) {}

    // Drops what the renderer derived from the volumes it rendered (the CPU's coarse level and
    // blocked copies, and its last frame's per-pixel state), so that a closed survey's copies do
    // not outlive it. Call with no frame in progress.
    virtual void releaseVolumeCopies() {}

    // A flag the caller may raise to abandon the frame in progress (checked between occlusion
    // intervals); the render then returns with stats.cancelled set.
    void setCancelFlag(const std::atomic<bool>* flag) { cancel_ = flag; }

  protected:
    bool cancelRequested() const { return cancel_ && cancel_->load(std::memory_order_relaxed); }
    const std::atomic<bool>* cancelFlag() const { return cancel_; }

  private:
    const std::atomic<bool>* cancel_ = nullptr;
};

// Thrown for anything that prevents a render (bad scene, device failure), with a readable message.
class PENUMBRA_RENDER_EXPORT RenderError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// The volume does not fit in a device renderer's memory. suggestedDownsample is the smallest
// integer factor per axis whose downsampled copy would fit. (Declared here, with no device type,
// so that callers catch it whatever backends were built.)
class PENUMBRA_RENDER_EXPORT VolumeTooLargeError : public RenderError {
  public:
    VolumeTooLargeError(const std::string& message, int suggestedDownsample)
        : RenderError(message), suggestedDownsample(suggestedDownsample) {}
    int suggestedDownsample;
};

}  // namespace penumbra::render
