#pragma once

#include <QImage>
#include <QObject>

#include <atomic>
#include <memory>
#include <string>

#include "jobs/JobRunner.h"
#include "penumbra/render/DeviceImages.h"
#include "penumbra/render/Renderer.h"
#include "penumbra/scene/StreamedVolume.h"

namespace penumbra::ui {

// A frame that stayed in device memory (the renderer's DeviceImages capability).
using DeviceFrame = std::shared_ptr<const render::DeviceImage>;

// Where a requested frame goes: to host memory as an image, or kept on the device for the view
// to copy into its GL pixel buffer (only for a renderer with the DeviceImages capability).
enum class FrameDestination { Host, Device };

// Renders the 3D view off the GUI thread (JobRunner), with the one renderer the application
// chose and checked. request() replaces any pending request, so a drag never queues up stale
// frames. A final frame in progress is cancelled (a CPU frame stops at its next occlusion
// interval); an interactive one is left to finish, because a drag whose moves come faster than
// its frames would otherwise cancel every frame and show none until the mouse rests.
// Finished frames arrive on the GUI thread: frameReady for host frames, deviceFrameReady for
// device frames.
class RenderService : public QObject {
    Q_OBJECT
  public:
    explicit RenderService(std::unique_ptr<render::Renderer> renderer,
                           std::string backendDescription, QObject* parent = nullptr);
    ~RenderService() override;

    const std::string& backendDescription() const { return backend_; }
    render::Renderer& renderer() { return *renderer_; }

    // Asks for a frame of `width` × `height` (already scaled for the quality level). A Device
    // frame from a renderer without the capability is rendered to the host instead.
    // A streamed scene (Scene::bricks from `streamed`) renders on a renderer that samples bricks
    // (the CPU's or the CUDA one's; a CPU renderer where the chosen one does not); after the
    // frame, the bricks it found missing are loaded into `streamed`, and bricksLoaded says that a
    // new frame would show more (those, or those the renderer began copying to its device pool).
    void request(const render::Scene& scene, int width, int height,
                 FrameDestination destination = FrameDestination::Host,
                 std::shared_ptr<StreamedVolume> streamed = nullptr);
    // Renders on the render thread and waits for it (e.g. for an export).
    render::RenderStats renderNow(const render::Scene& scene, render::Image& image);
    // Drops any pending request, cancels the frame in progress and waits until the renderer no
    // longer touches the scene's voxels (call before the volume goes away).
    void cancelAndWait();
    // After cancelAndWait, when the volume goes for good: the renderer drops its copies of it.
    // The device memory for a streamed survey's bricks (Renderer::setBrickBudget; 0: the
    // renderer's default). Before the first frame.
    void setBrickBudget(std::size_t bytes) { renderer_->setBrickBudget(bytes); }
    void releaseVolumeCopies() {
        renderer_->releaseVolumeCopies();
        if (brickRenderer_) brickRenderer_->releaseVolumeCopies();
    }
    // Frames requested so far (tests wait on it).
    uint64_t requestsMade() const { return requests_; }
    uint64_t framesDelivered() const { return delivered_; }

  signals:
    // The composited 8-bit image, its stats and the quality it was rendered at.
    void frameReady(const QImage& image, const penumbra::render::RenderStats& stats,
                    penumbra::render::Quality quality);
    void deviceFrameReady(const penumbra::ui::DeviceFrame& frame,
                          const penumbra::render::RenderStats& stats,
                          penumbra::render::Quality quality);
    void renderFailed(const QString& message);
    // A streamed frame of `quality` is done and the bricks it found missing are loaded or on
    // their way to the renderer's device pool (`bricks` of them; 0: nothing more to show, or the
    // budgets are full). Just before its frameReady or deviceFrameReady.
    void bricksLoaded(penumbra::render::Quality quality, std::size_t bricks);

  private:
    // The renderer for a scene: the chosen one, or for a streamed scene it cannot render, a CPU
    // renderer made on first use (render thread only).
    render::Renderer& rendererFor(const render::Scene& scene);

    std::unique_ptr<render::Renderer> renderer_;
    std::unique_ptr<render::Renderer> brickRenderer_;
    std::string backend_;
    std::atomic<uint64_t> requests_{0}, delivered_{0};
    std::atomic<bool> interactiveRunning_{false};  // set by the render thread
    JobRunner* jobs_;  // a child: destroyed (and its work stopped) before renderer_
};

}  // namespace penumbra::ui
