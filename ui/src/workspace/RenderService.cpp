#include "workspace/RenderService.h"

#include <QMetaObject>

namespace penumbra::ui {

RenderService::RenderService(std::unique_ptr<render::Renderer> renderer,
                             std::string backendDescription, QObject* parent)
    : QObject(parent), renderer_(std::move(renderer)), backend_(std::move(backendDescription)) {
    qRegisterMetaType<penumbra::render::RenderStats>("penumbra::render::RenderStats");
    qRegisterMetaType<penumbra::render::Quality>("penumbra::render::Quality");
    renderer_->setCancelFlag(&cancel_);
    worker_ = std::thread([this] { run(); });
}

RenderService::~RenderService() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
        cancel_ = true;
    }
    wake_.notify_all();
    worker_.join();
}

void RenderService::request(const render::Scene& scene, int width, int height,
                            FrameDestination destination) {
    {
        std::lock_guard lock(mutex_);
        pending_ = Request{scene, std::max(width, 1), std::max(height, 1), destination};
        cancel_ = true;  // the frame in progress is stale
    }
    ++requests_;
    wake_.notify_all();
}

void RenderService::cancelAndWait() {
    {
        std::lock_guard lock(mutex_);
        pending_.reset();
        cancel_ = true;
    }
    std::lock_guard wait(renderMutex_);  // the worker holds it while it renders
}

render::RenderStats RenderService::renderNow(const render::Scene& scene, render::Image& image) {
    std::lock_guard lock(renderMutex_);
    cancel_ = false;
    return renderer_->render(scene, image);
}

void RenderService::run() {
    for (;;) {
        Request request;
        std::unique_lock rendering(renderMutex_, std::defer_lock);
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [this] { return stopping_ || pending_.has_value(); });
            if (stopping_) return;
            // Held from taking the request to the end of the frame, so that cancelAndWait()
            // cannot return while this request's voxels are in use.
            rendering.lock();
            request = std::move(*pending_);
            pending_.reset();
            cancel_ = false;
        }
        const render::Quality quality = request.scene.params.quality;
        render::DeviceImageRendering* device = renderer_->deviceImages();
        if (request.destination == FrameDestination::Device && device) {
            render::RenderStats stats;
            DeviceFrame frame;
            try {
                frame =
                    device->renderDeviceImage(request.scene, request.width, request.height, stats);
                rendering.unlock();
            } catch (const std::exception& e) {
                rendering.unlock();
                const QString message = QString::fromStdString(e.what());
                QMetaObject::invokeMethod(
                    this, [this, message] { emit renderFailed(message); }, Qt::QueuedConnection);
                continue;
            }
            if (stats.cancelled || !frame) continue;
            ++delivered_;
            QMetaObject::invokeMethod(
                this,
                [this, frame, stats, quality] { emit deviceFrameReady(frame, stats, quality); },
                Qt::QueuedConnection);
            continue;
        }
        render::Image image;
        image.resize(request.width, request.height);
        render::RenderStats stats;
        try {
            stats = renderer_->render(request.scene, image);
            rendering.unlock();
        } catch (const std::exception& e) {
            rendering.unlock();
            const QString message = QString::fromStdString(e.what());
            QMetaObject::invokeMethod(
                this, [this, message] { emit renderFailed(message); }, Qt::QueuedConnection);
            continue;
        }
        if (stats.cancelled) continue;  // a newer request is waiting (or the volume is going away)
        const auto rgba = image.toRgba8(request.scene.params.background);
        QImage frame(request.width, request.height, QImage::Format_RGBA8888);
        for (int y = 0; y < request.height; ++y)
            std::memcpy(frame.scanLine(y),
                        rgba.data() + static_cast<std::size_t>(y) * request.width * 4,
                        static_cast<std::size_t>(request.width) * 4);
        ++delivered_;
        QMetaObject::invokeMethod(
            this, [this, frame, stats, quality] { emit frameReady(frame, stats, quality); },
            Qt::QueuedConnection);
    }
}

}  // namespace penumbra::ui
