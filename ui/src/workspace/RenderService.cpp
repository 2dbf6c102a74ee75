#include "workspace/RenderService.h"

#include <cstring>

#include "penumbra/render/Backends.h"

namespace penumbra::ui {

RenderService::RenderService(std::unique_ptr<render::Renderer> renderer,
                             std::string backendDescription, QObject* parent)
    : QObject(parent), renderer_(std::move(renderer)), backend_(std::move(backendDescription)) {
    qRegisterMetaType<penumbra::render::RenderStats>("penumbra::render::RenderStats");
    qRegisterMetaType<penumbra::render::Quality>("penumbra::render::Quality");
    jobs_ = new JobRunner(this);
    renderer_->setCancelFlag(jobs_->cancelFlag());
    connect(jobs_, &JobRunner::failed, this, &RenderService::renderFailed);
}

RenderService::~RenderService() {
    delete jobs_;  // stops the frame in progress before the renderer goes
    jobs_ = nullptr;
}

render::Renderer& RenderService::rendererFor(const render::Scene& scene) {
    if (!scene.bricks || renderer_->rendersBricks()) return *renderer_;
    if (!brickRenderer_) {
        brickRenderer_ = render::createRenderer(render::Backend::Cpu);
        brickRenderer_->setCancelFlag(jobs_->cancelFlag());
    }
    return *brickRenderer_;
}

void RenderService::request(const render::Scene& scene, int width, int height,
                            FrameDestination destination,
                            std::shared_ptr<StreamedVolume> streamed) {
    ++requests_;
    width = std::max(width, 1);
    height = std::max(height, 1);
    JobRunner::Work work = [this, scene, width, height, destination,
                            streamed](const ProgressCallback&) -> std::function<void()> {
        const render::Quality quality = scene.params.quality;
        interactiveRunning_ = quality == render::Quality::Interactive;
        struct Done {
            std::atomic<bool>& flag;
            ~Done() { flag = false; }
        } done{interactiveRunning_};
        render::Renderer& renderer = rendererFor(scene);
        render::DeviceImageRendering* device = renderer.deviceImages();
        render::RenderStats stats;
        // A streamed frame's missing bricks go into the host cache, and the bricks its renderer
        // began copying to its device pool count too: either way the next frame has more.
        auto loadBricks = [&streamed](const render::RenderStats& st) -> std::size_t {
            if (!streamed) return 0;
            const std::size_t loaded =
                st.bricks.missing.empty() ? 0 : streamed->load(st.bricks).bricks;
            return loaded + st.bricks.uploads;
        };
        if (destination == FrameDestination::Device && device) {
            DeviceFrame frame = device->renderDeviceImage(scene, width, height, stats);
            if (stats.cancelled || !frame) return {};  // a newer request is waiting
            const std::size_t loaded = loadBricks(stats);
            ++delivered_;
            return [this, frame, stats, quality, loaded, streaming = streamed != nullptr] {
                if (streaming) emit bricksLoaded(quality, loaded);
                emit deviceFrameReady(frame, stats, quality);
            };
        }
        render::Image image;
        image.resize(width, height);
        stats = renderer.render(scene, image);
        if (stats.cancelled) return {};  // a newer request is waiting, or the volume is going
        const std::size_t loaded = loadBricks(stats);
        const auto rgba = image.toRgba8(scene.params.background);
        QImage frame(width, height, QImage::Format_RGBA8888);
        for (int y = 0; y < height; ++y)
            std::memcpy(frame.scanLine(y), rgba.data() + static_cast<std::size_t>(y) * width * 4,
                        static_cast<std::size_t>(width) * 4);
        ++delivered_;
        return [this, frame, stats, quality, loaded, streaming = streamed != nullptr] {
            if (streaming) emit bricksLoaded(quality, loaded);
            emit frameReady(frame, stats, quality);
        };
    };
    if (interactiveRunning_)
        jobs_->replaceQueued(std::move(work));
    else
        jobs_->replace(std::move(work));
}

void RenderService::cancelAndWait() {
    jobs_->cancel();
    jobs_->wait();
}

render::RenderStats RenderService::renderNow(const render::Scene& scene, render::Image& image) {
    cancelAndWait();
    render::RenderStats stats;
    std::exception_ptr failure;
    jobs_->start([&](const ProgressCallback&) -> std::function<void()> {
        try {
            stats = rendererFor(scene).render(scene, image);
        } catch (...) {
            failure = std::current_exception();
        }
        return {};
    });
    jobs_->wait();
    if (failure) std::rethrow_exception(failure);
    return stats;
}

}  // namespace penumbra::ui
