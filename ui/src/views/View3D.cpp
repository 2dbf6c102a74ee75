#include "views/View3D.h"

#include <QGuiApplication>
#include <QLoggingCategory>
#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QOpenGLTexture>
#include <QOpenGLTextureBlitter>
#include <QPainter>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "models/AxisTicks.h"
#include "penumbra/render/DeviceImages.h"
#include "penumbra/render/Picking.h"

Q_LOGGING_CATEGORY(lcView3D, "penumbra.view3d")

namespace penumbra::ui {

// The device-frame path (see View3D's comment): a GL pixel buffer registered with the renderer,
// resized (and registered again) when the frame size changes.
struct DeviceFramePath {
    render::DeviceImageRendering* renderer = nullptr;
    GLuint buffer = 0;
    std::unique_ptr<render::PixelBufferTarget> target;

    // With the buffer's GL context current. Throws render::RenderError.
    void ensureSize(QOpenGLFunctions* gl, int width, int height) {
        if (target && target->width() == width && target->height() == height) return;
        target.reset();  // registered storage is about to be replaced
        if (!buffer) gl->glGenBuffers(1, &buffer);
        gl->glBindBuffer(GL_PIXEL_UNPACK_BUFFER, buffer);
        gl->glBufferData(GL_PIXEL_UNPACK_BUFFER, static_cast<GLsizeiptr>(width) * height * 4,
                         nullptr, GL_STREAM_DRAW);
        gl->glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
        target = renderer->registerPixelBuffer(buffer, width, height);
    }
    void release(QOpenGLFunctions* gl) {
        target.reset();
        if (buffer) gl->glDeleteBuffers(1, &buffer);
        buffer = 0;
    }
};

// The OpenGL surface inside the view: draws the frame's texture and the overlay; the view keeps
// the state and gets the mouse.
class GlCanvas : public QOpenGLWidget, protected QOpenGLFunctions {
  public:
    explicit GlCanvas(View3D* view) : QOpenGLWidget(view), view_(view) {
        setAttribute(Qt::WA_TransparentForMouseEvents);
    }
    ~GlCanvas() override {
        if (!context()) return;
        makeCurrent();
        if (view_->deviceFrames_) view_->deviceFrames_->release(this);
        view_->deviceFrames_.reset();
        view_->texture_.reset();
        if (view_->blitter_) view_->blitter_->destroy();
        view_->blitter_.reset();
        doneCurrent();
    }

  protected:
    void initializeGL() override {
        initializeOpenGLFunctions();
        view_->initializeGl(
            this, QString::fromLatin1(reinterpret_cast<const char*>(glGetString(GL_RENDERER))));
    }
    void paintGL() override {
        view_->paintGl(this);  // the interop frame's texture, if any
        QPainter painter(this);
        view_->paintFrame(painter);  // the copied frame and the overlay
    }

  private:
    View3D* view_;
};

bool View3D::openGlAvailable() {
    static const bool available = [] {
        // Qt 6.4's offscreen platform can create a GL context (through GLX when a display is
        // there) but crashes flushing a QOpenGLWidget's backing store: paint with QPainter there.
        if (QGuiApplication::platformName() == QLatin1String("offscreen")) return false;
        QOpenGLContext context;
        QOffscreenSurface surface;
        surface.create();
        return context.create() && context.makeCurrent(&surface);
    }();
    return available;
}

View3D::View3D(RenderService* service, QWidget* parent) : QWidget(parent), service_(service) {
    setObjectName(QStringLiteral("view3D"));
    setMouseTracking(true);
    setFocusPolicy(Qt::StrongFocus);
    setMinimumSize(200, 150);
    idle_.setSingleShot(true);
    idle_.setInterval(kMaxFinalDelayMs);
    connect(&idle_, &QTimer::timeout, this, [this] { requestQuality(render::Quality::Final); });
    connect(service_, &RenderService::frameReady, this, &View3D::onFrame);
    connect(service_, &RenderService::bricksLoaded, this,
            [this](render::Quality quality, std::size_t bricks) {
                // A streamed survey refines: the final frame again with the bricks it lacked,
                // until it lacks none the budget can hold (an interactive frame's are in the
                // cache for the final one that follows it).
                refining_ = quality == render::Quality::Final && bricks > 0;
                if (refining_ && !idle_.isActive()) requestQuality(render::Quality::Final);
            });
    connect(service_, &RenderService::deviceFrameReady, this, &View3D::onDeviceFrame);
    connect(service_, &RenderService::renderFailed, this, [this](const QString& message) {
        qCWarning(lcView3D) << "render failed:" << message;
        path_ = QStringLiteral("render failed: %1").arg(message);
        // Said on the view until a frame succeeds: no "interactive" label, no refining, for a
        // frame that will not come (a damaged brick of a streamed survey).
        failure_ = message;
        refining_ = false;
        emit renderFailed(message);
        refresh();
    });
    // Only device frames need GL. A QOpenGLWidget makes Qt composite the whole window through GL
    // at every repaint (its backing store copied and uploaded as a texture): with frames in host
    // memory that is pure cost, about a core while dragging on a 2-core machine with Mesa
    // llvmpipe (docs/performance.md), taken from the CPU renderer's threads.
    if (!service_->renderer().deviceImages()) {
        path_ = QStringLiteral("QPainter (frames in host memory)");
        qCInfo(lcView3D).noquote() << "3D view image path:" << path_;
    } else if (openGlAvailable()) {
        glCanvas_ = new GlCanvas(this);
        glCanvas_->setGeometry(rect());
    } else {
        path_ = QStringLiteral("QPainter (no OpenGL on this display)");
        qCInfo(lcView3D).noquote() << "3D view image path:" << path_;
    }
}

void View3D::setSession(SurveySession* session) {
    if (session_) disconnect(session_, nullptr, this, nullptr);
    idle_.stop();
    session_ = session;
    refining_ = false;
    lastFinalMs_ = -1.0;                       // another survey, another cost
    interactiveScale_ = kMaxInteractiveScale;  // another survey, another cost
    // Nothing of the old survey stays on screen; frames of it still on their way are dropped.
    frame_ = QImage();
    textureStale_ = true;
    if (!session_) {
        refresh();
        return;
    }
    auto changed = [this] { requestRender(); };
    connect(session_, &SurveySession::transferFunctionChanged, this, changed);
    connect(session_, &SurveySession::renderParamsChanged, this, changed);
    connect(session_, &SurveySession::lightChanged, this, changed);
    connect(session_, &SurveySession::cameraChanged, this, changed);
    connect(session_, &SurveySession::positionChanged, this, changed);
    connect(session_, &SurveySession::slicePlanesShownChanged, this, changed);
    connect(session_, &SurveySession::horizonsChanged, this, changed);
    connect(session_, &SurveySession::horizonChanged, this, changed);
    connect(session_, &SurveySession::activeHorizonChanged, this, changed);
    connect(session_, &SurveySession::horizonDisplayChanged, this, changed);
    connect(session_, &SurveySession::sectionDisplayChanged, this, changed);  // plane colours
    connect(session_, &SurveySession::verticalScaleChanged, this, changed);
    connect(session_, &SurveySession::linesChanged, this, changed);  // the active line's curtain
    connect(session_, &SurveySession::activeLineChanged, this, changed);
    connect(session_, &SurveySession::cursorChanged, this, [this](QObject* source) {
        if (source != this) refresh();  // the cursor marker moved
    });
    requestRender();
}

void View3D::refresh() {
    update();
    if (glCanvas_) glCanvas_->update();
}

View3D::~View3D() {
    delete glCanvas_;
}

void View3D::initializeGl(QOpenGLFunctions* gl, const QString& glRenderer) {
    glReady_ = true;
    blitter_ = std::make_unique<QOpenGLTextureBlitter>();
    blitter_->create();
    // Frames stay on the device when the service's renderer can keep them there and register
    // this context's pixel buffer (a CUDA device driving this GL); otherwise they come through
    // host memory. Only the renderer the application chose and checked is asked.
    if (render::DeviceImageRendering* device = service_->renderer().deviceImages()) {
        auto path = std::make_unique<DeviceFramePath>();
        path->renderer = device;
        try {
            path->ensureSize(gl, std::max(1, width()), std::max(1, height()));
            deviceFrames_ = std::move(path);
            path_ = QStringLiteral("device frames into a GL pixel buffer (GL: %1)").arg(glRenderer);
        } catch (const std::exception& e) {
            path->release(gl);
            path_ = QStringLiteral("copy from host memory (GL: %1; device frames unavailable: %2)")
                        .arg(glRenderer, QString::fromLocal8Bit(e.what()));
        }
    } else {
        path_ = QStringLiteral("copy from host memory (GL: %1)").arg(glRenderer);
    }
    qCInfo(lcView3D).noquote() << "3D view image path:" << path_ << "| renderer:"
                               << QString::fromStdString(service_->backendDescription());
    requestRender();
}

void View3D::resizeEvent(QResizeEvent*) {
    if (glCanvas_) glCanvas_->setGeometry(rect());
    requestRender();
}

render::Scene View3D::sceneAt(render::Quality quality) const {
    return session_->scene(quality);
}

void View3D::requestRender() {
    requestQuality(render::Quality::Interactive);
    startIdleWait();
}

int View3D::finalFrameDelay() const {
    if (fixedFinalDelayMs_ >= 0) return fixedFinalDelayMs_;
    if (lastFinalMs_ < 0.0) return kMaxFinalDelayMs;
    return static_cast<int>(std::clamp(std::lround(2.0 * lastFinalMs_), long(kMinFinalDelayMs),
                                       long(kMaxFinalDelayMs)));
}

void View3D::startIdleWait() {
    idle_.start(finalFrameDelay());
}

void View3D::requestQuality(render::Quality quality) {
    if (!session_ || (glCanvas_ && !glReady_) || width() <= 0 || height() <= 0) return;
    const render::Scene scene = sceneAt(quality);
    const qreal ratio = devicePixelRatioF();
    const float scale = quality == render::Quality::Interactive ? interactiveScale_ : 1.0f;
    const int w = std::max(1, static_cast<int>(width() * ratio * scale));
    const int h = std::max(1, static_cast<int>(height() * ratio * scale));
    service_->request(scene, w, h,
                      deviceFrames_ ? FrameDestination::Device : FrameDestination::Host,
                      session_->streamedVolume());
}

void View3D::adaptInteractiveScale(render::Quality quality, double milliseconds) {
    if (quality == render::Quality::Final && milliseconds > 0.0) lastFinalMs_ = milliseconds;
    if (quality != render::Quality::Interactive || milliseconds <= 0.0) return;
    // The cost of a frame goes with its pixels, i.e. with the scale squared. Only well outside
    // the budget does the scale move, and then to a little under it, so that it settles.
    if (milliseconds > kInteractiveBudgetMs * 1.15 ||
        (milliseconds < kInteractiveBudgetMs * 0.6 && interactiveScale_ < kMaxInteractiveScale)) {
        const double wanted =
            interactiveScale_ * std::sqrt(kInteractiveBudgetMs * 0.85 / milliseconds);
        interactiveScale_ = static_cast<float>(
            std::clamp(wanted, double(kMinInteractiveScale), double(kMaxInteractiveScale)));
    }
}

void View3D::onFrame(const QImage& image, const render::RenderStats& stats,
                     render::Quality quality) {
    adaptInteractiveScale(quality, stats.milliseconds);
    failure_.clear();
    frame_ = image;
    stats_ = stats;
    quality_ = quality;
    textureStale_ = true;
    ++framesShown_;
    emit frameShown(quality, stats.milliseconds, QString::fromStdString(stats.backend));
    refresh();
}

void View3D::onDeviceFrame(const DeviceFrame& frame, const render::RenderStats& stats,
                           render::Quality quality) {
    if (!deviceFrames_ || !glCanvas_ || !frame) return;
    adaptInteractiveScale(quality, stats.milliseconds);
    failure_.clear();
    glCanvas_->makeCurrent();
    QOpenGLFunctions* gl = glCanvas_->context()->functions();
    const int w = frame->width(), h = frame->height();
    try {
        deviceFrames_->ensureSize(gl, w, h);
        deviceFrames_->renderer->copyToPixelBuffer(*frame, *deviceFrames_->target);
    } catch (const std::exception& e) {
        // From now on through host memory; this frame is asked for again that way.
        qCWarning(lcView3D) << "device frame failed, copying from host from now on:" << e.what();
        deviceFrames_->release(gl);
        deviceFrames_.reset();
        path_ = QStringLiteral("copy from host memory (device frames failed: %1)")
                    .arg(QString::fromLocal8Bit(e.what()));
        glCanvas_->doneCurrent();
        requestQuality(quality);
        return;
    }
    if (!texture_ || texture_->width() != w || texture_->height() != h) {
        texture_ = std::make_unique<QOpenGLTexture>(QOpenGLTexture::Target2D);
        texture_->setSize(w, h);
        texture_->setFormat(QOpenGLTexture::RGBA8_UNorm);
        texture_->allocateStorage(QOpenGLTexture::RGBA, QOpenGLTexture::UInt8);
        texture_->setMinificationFilter(QOpenGLTexture::Linear);
        texture_->setMagnificationFilter(QOpenGLTexture::Linear);
    }
    gl->glBindBuffer(GL_PIXEL_UNPACK_BUFFER, deviceFrames_->buffer);
    texture_->bind();
    gl->glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    gl->glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
    glCanvas_->doneCurrent();
    frame_ = QImage();  // the frame is in the texture, not in host memory
    stats_ = stats;
    quality_ = quality;
    textureStale_ = false;
    ++framesShown_;
    emit frameShown(quality, stats.milliseconds, QString::fromStdString(stats.backend));
    refresh();
}

QImage View3D::shownFrame() {
    if (!deviceFrames_ || !glCanvas_ || !deviceFrames_->target || framesShown_ == 0) return frame_;
    const int w = deviceFrames_->target->width(), h = deviceFrames_->target->height();
    glCanvas_->makeCurrent();
    QOpenGLExtraFunctions* gl = glCanvas_->context()->extraFunctions();
    QImage image(w, h, QImage::Format_RGBA8888);
    gl->glBindBuffer(GL_PIXEL_UNPACK_BUFFER, deviceFrames_->buffer);
    const auto bytes = static_cast<GLsizeiptr>(w) * h * 4;
    if (const void* mapped =
            gl->glMapBufferRange(GL_PIXEL_UNPACK_BUFFER, 0, bytes, GL_MAP_READ_BIT)) {
        std::memcpy(image.bits(), mapped, static_cast<std::size_t>(bytes));
        gl->glUnmapBuffer(GL_PIXEL_UNPACK_BUFFER);
    } else {
        image = QImage();
    }
    gl->glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
    glCanvas_->doneCurrent();
    return image;
}

void View3D::paintEvent(QPaintEvent*) {
    if (glCanvas_) return;  // the GL canvas covers the view
    QPainter painter(this);
    painter.fillRect(rect(), QColor(20, 23, 28));
    paintFrame(painter);
}

void View3D::paintGl(QOpenGLFunctions* gl) {
    gl->glClearColor(0.08f, 0.09f, 0.11f, 1.0f);
    gl->glClear(GL_COLOR_BUFFER_BIT);
    // Only device frames are in a GL texture already; the copy path hands the host image to
    // QPainter (paintFrame), which uploads it.
    if (!deviceFrames_ || !texture_ || !blitter_) return;
    blitter_->bind();
    const QMatrix4x4 target = QOpenGLTextureBlitter::targetTransform(
        QRectF(QPointF(0, 0), QSizeF(size()) * devicePixelRatioF()),
        QRect(QPoint(0, 0), size() * devicePixelRatioF()));
    // The device frame's rows are top-down, as a QImage's: GL sees them upside down.
    blitter_->blit(texture_->textureId(), target, QOpenGLTextureBlitter::OriginTopLeft);
    blitter_->release();
}

void View3D::paintFrame(QPainter& painter) {
    // Interactive frames are smaller than the view: filtered, a soft preview rather than blocks
    // (as the GL texture of device frames is).
    painter.setRenderHint(QPainter::SmoothPixmapTransform);
    if (!deviceFrames_ && !frame_.isNull()) painter.drawImage(QRectF(rect()), frame_);
    painter.setRenderHint(QPainter::Antialiasing);
    drawOverlay(painter);
}

std::vector<View3D::BoxTick> View3D::boxTicks() const {
    std::vector<BoxTick> ticks;
    if (!session_ || width() <= 0 || height() <= 0) return ticks;
    const render::VolumeView& volume = session_->volumeView();
    const render::Camera& camera = session_->camera();
    const glm::mat4 vp =
        camera.projection(static_cast<float>(width()) / std::max(1, height())) * camera.view();
    auto project = [&](glm::vec3 voxel, QPointF& out) {
        const glm::vec4 clip = vp * (volume.voxelToWorld * glm::vec4(voxel, 1.0f));
        if (clip.w <= 1e-6f) return false;
        out = QPointF((clip.x / clip.w * 0.5f + 0.5f) * width(),
                      (0.5f - clip.y / clip.w * 0.5f) * height());
        return true;
    };
    const glm::ivec3 dims = volume.dims;
    const glm::vec3 lo(-0.5f), hi = glm::vec3(dims) - 0.5f;
    QPointF centre;
    if (!project(0.5f * (lo + hi), centre)) return ticks;
    const Survey& s = session_->survey();
    struct Axis {
        double first, step;
        int count;
        QString title;
    };
    const Axis axes[3] = {
        {s.z.start, s.z.step, s.z.count,
         QStringLiteral("%1 (%2)")
             .arg(s.z.domain == ZDomain::Time ? tr("Time") : tr("Depth"))
             .arg(QString::fromLatin1(toString(s.z.unit)))},
        {double(s.crosslines.first), double(s.crosslines.step), s.crosslines.count(),
         tr("Crossline")},
        {double(s.inlines.first), double(s.inlines.step), s.inlines.count(), tr("Inline")},
    };
    const QFontMetricsF fm(font());
    for (int a = 0; a < 3; ++a) {
        const Axis& axis = axes[a];
        // Of the axis's four parallel edges, the one on the box's outline towards the side
        // labels are read on: Z on the left, the line numbers below (and left, seen from above).
        const QPointF preferred = a == 0 ? QPointF(-1.0, 0.0) : QPointF(-0.3, 1.0);
        glm::vec3 start = lo;
        QPointF q0, q1;
        double best = -1e300;
        for (int corner = 0; corner < 4; ++corner) {
            glm::vec3 p0 = lo;
            for (int other = 0, bit = 0; other < 3; ++other)
                if (other != a) p0[other] = (corner >> bit++) & 1 ? hi[other] : lo[other];
            glm::vec3 p1 = p0;
            p1[a] = hi[a];
            QPointF e0, e1;
            if (!project(p0, e0) || !project(p1, e1)) continue;
            const double score = QPointF::dotProduct(0.5 * (e0 + e1) - centre, preferred);
            if (score > best) best = score, start = p0, q0 = e0, q1 = e1;
        }
        if (best == -1e300) continue;
        const QPointF along = q1 - q0;
        const double pixels = std::hypot(along.x(), along.y());
        if (pixels < 60.0) continue;  // seen (nearly) end-on: no room for labels
        // Outward: across the edge, away from the box's centre on screen.
        QPointF outward(-along.y() / pixels, along.x() / pixels);
        const QPointF mid = 0.5 * (q0 + q1);
        if (QPointF::dotProduct(outward, mid - centre) < 0) outward = -outward;
        const double spacing = fm.horizontalAdvance(QStringLiteral("00000")) + 12.0;
        const std::size_t first = ticks.size();
        for (double value : axisTicks(axis.first, axis.step, axis.count, pixels, spacing)) {
            glm::vec3 voxel = start;
            voxel[a] = static_cast<float>((value - axis.first) / axis.step);
            QPointF at;
            if (!project(voxel, at)) continue;
            ticks.push_back({a, value, at, outward, QString::number(value, 'g', 10), false});
        }
        // The title beside the edge's middle, outside the tick labels.
        double widest = 0.0;
        for (std::size_t t = first; t < ticks.size(); ++t)
            widest = std::max(widest, fm.horizontalAdvance(ticks[t].text));
        const auto extent = [&](double w) {
            return std::abs(outward.x()) * w + std::abs(outward.y()) * fm.height();
        };
        const double reach =
            8.0 + extent(widest) + 6.0 + 0.5 * extent(fm.horizontalAdvance(axis.title));
        ticks.push_back({a, 0.0, mid + outward * reach, outward, axis.title, true});
    }
    return ticks;
}

void View3D::drawOverlay(QPainter& painter) {
    if (!session_) return;
    // The box, ticks, cursor and compass need only where the volume is and the camera: not the
    // frame's scene, whose transfer and plane tables and horizon surfaces each paint once built.
    const render::VolumeView& volume = session_->volumeView();
    const render::Camera& camera = session_->camera();
    const glm::mat4 vp =
        camera.projection(static_cast<float>(width()) / std::max(1, height())) * camera.view();
    const glm::ivec3 dims = volume.dims;
    auto project = [&](glm::vec3 voxel, QPointF& out) {
        const glm::vec4 w = volume.voxelToWorld * glm::vec4(voxel, 1.0f);
        const glm::vec4 clip = vp * w;
        if (clip.w <= 1e-6f) return false;
        out = QPointF((clip.x / clip.w * 0.5f + 0.5f) * width(),
                      (0.5f - clip.y / clip.w * 0.5f) * height());
        return true;
    };
    // The survey box: 12 edges.
    const glm::vec3 lo(-0.5f), hi = glm::vec3(dims) - 0.5f;
    painter.setPen(QPen(QColor(200, 205, 215, 150), 1.0));
    for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 4; ++c) {
            glm::vec3 p0, p1;
            for (int axis = 0, bit = 0; axis < 3; ++axis) {
                if (axis == a) {
                    p0[axis] = lo[axis];
                    p1[axis] = hi[axis];
                } else {
                    const float v = (c >> bit++) & 1 ? hi[axis] : lo[axis];
                    p0[axis] = p1[axis] = v;
                }
            }
            QPointF q0, q1;
            if (project(p0, q0) && project(p1, q1)) painter.drawLine(q0, q1);
        }
    // Tick labels along the three edges from the first corner (storage axes: Z, XL, IL).
    QFont font = painter.font();
    font.setPointSizeF(font.pointSizeF() * 0.9);
    painter.setFont(font);
    const QFontMetricsF fm(font);
    for (const BoxTick& tick : boxTicks()) {
        if (!tick.title) {
            painter.setPen(QPen(QColor(200, 205, 215, 200), 1.0));
            painter.drawLine(tick.at, tick.at + tick.outward * 4.0);
        }
        if (tick.title) {
            const QSizeF size(fm.horizontalAdvance(tick.text), fm.height());
            painter.setPen(QColor(255, 255, 255));
            painter.drawText(QRectF(tick.at - QPointF(size.width(), size.height()) / 2, size),
                             Qt::AlignCenter, tick.text);
            continue;
        }
        const QPointF anchor = tick.at + tick.outward * 8.0;
        // Placed on the side the outward direction points to, centred across it.
        const QSizeF size(fm.horizontalAdvance(tick.text), fm.height());
        const QPointF topLeft(anchor.x() - size.width() * (0.5 - 0.5 * tick.outward.x()),
                              anchor.y() - size.height() * (0.5 - 0.5 * tick.outward.y()));
        painter.setPen(QColor(235, 235, 240));
        painter.drawText(QRectF(topLeft, size), Qt::AlignCenter, tick.text);
    }
    // The slice planes' current positions, as lines on the box (so they show even when hidden).
    // The cursor from another view: a small cross.
    if (const auto& cursor = session_->cursor()) {
        QPointF q;
        if (project(glm::vec3(cursor->z, cursor->xl, cursor->il), q)) {
            painter.setPen(QPen(QColor(255, 220, 0), 1.5));
            painter.drawLine(q + QPointF(-6, 0), q + QPointF(6, 0));
            painter.drawLine(q + QPointF(0, -6), q + QPointF(0, 6));
        }
    }
    // The renderer uses another light than the one set (docs/renderer.md, "Light direction").
    if (session_->renderParams().shading == render::Shading::DirectionalOcclusion &&
        !session_->light().headlight()) {
        const render::EffectiveLight used = session_->effectiveLight();
        if (used.limited) {
            const QString note = used.requestedTiltDegrees > 90.0f
                                     ? tr("light behind the volume: using %1° instead")
                                           .arg(used.tiltDegrees, 0, 'f', 0)
                                     : tr("light %1° off the view: using %2° instead")
                                           .arg(used.requestedTiltDegrees, 0, 'f', 0)
                                           .arg(used.tiltDegrees, 0, 'f', 0);
            painter.setPen(QColor(255, 210, 120));
            painter.drawText(QRectF(12, height() - 96, width() - 24, 20),
                             Qt::AlignLeft | Qt::AlignVCenter, note);
        }
    }
    if (const auto north = northArrow(volume, camera)) {
        const QPointF base(42, height() - 42);
        const QPointF dir = *north;
        const double length = std::hypot(dir.x(), dir.y());
        painter.setPen(QPen(QColor(235, 235, 240), 2.0));
        painter.setBrush(Qt::NoBrush);
        painter.drawEllipse(base, 26, 26);
        if (length > 1e-3) {
            const QPointF tip = base + dir / length * 22.0;
            painter.drawLine(base, tip);
            const QPointF side(-dir.y() / length * 5.0, dir.x() / length * 5.0);
            painter.setBrush(QColor(235, 235, 240));
            painter.drawPolygon(
                QPolygonF({tip, tip - dir / length * 9.0 + side, tip - dir / length * 9.0 - side}));
            painter.drawText(tip + dir / length * 10.0 + QPointF(-4, 5), QStringLiteral("N"));
        }
    }
    if (!failure_.isEmpty()) {
        const QRectF box = QRectF(rect()).adjusted(12, 12, -12, -12);
        const QString text = tr("The 3D view cannot render: %1").arg(failure_);
        const QRectF needed =
            painter.boundingRect(box, Qt::AlignTop | Qt::AlignLeft | Qt::TextWordWrap, text);
        painter.fillRect(needed.adjusted(-6, -4, 6, 4), QColor(60, 10, 10, 220));
        painter.setPen(QColor(255, 225, 225));
        painter.drawText(box, Qt::AlignTop | Qt::AlignLeft | Qt::TextWordWrap, text);
    } else if (quality_ == render::Quality::Interactive) {
        painter.setPen(QColor(180, 180, 190));
        painter.drawText(QPointF(8, 16), tr("interactive"));
    }
}

std::optional<QPointF> View3D::northArrow(const render::VolumeView& volume,
                                          const render::Camera& camera) const {
    // Grid north (increasing Y) in the survey's IL/XL frame.
    const Survey& s = session_->survey();
    const AffineTransform& t = s.transform;
    const double det = t.determinant();
    if (det == 0.0) return std::nullopt;
    // (dil, dxl) per unit of Y at constant X: the inverse Jacobian's second column.
    const double dil = -t.xPerCrossline / det, dxl = t.xPerInline / det;
    const glm::vec3 northVoxel(0.0f, static_cast<float>(dxl / s.crosslines.step),
                               static_cast<float>(dil / s.inlines.step));
    glm::vec3 north = glm::mat3(volume.voxelToWorld) * northVoxel;
    // A compass in the horizontal plane (world Y is up), turned with the view: up is straight
    // ahead, right is the camera's right. Projecting north onto the screen instead degenerates
    // when the view looks along it (face-on to an inline running east-west), where its sign
    // followed the perspective and flipped with a small orbit.
    north.y = 0.0f;
    const glm::vec3 right = camera.right();
    const glm::vec3 ahead = glm::normalize(glm::cross(glm::vec3(0.0f, 1.0f, 0.0f), right));
    const QPointF dir(glm::dot(north, right), -glm::dot(north, ahead));
    const double length = std::hypot(dir.x(), dir.y());
    if (!(length > 1e-6)) return std::nullopt;
    return dir / length;
}

std::optional<QPointF> View3D::northArrow() const {
    if (!session_) return std::nullopt;
    return northArrow(session_->volumeView(), session_->camera());
}

void View3D::mousePressEvent(QMouseEvent* event) {
    lastMouse_ = event->pos();
    dragButton_ = event->button();
    dragging_ = true;
    event->accept();
}

void View3D::mouseMoveEvent(QMouseEvent* event) {
    if (!session_) return;
    if (!dragging_) {
        // The cursor exchange: what lies under the mouse here is shown in every other view.
        if (const auto hit = pick(event->position())) {
            const glm::vec4 voxel =
                glm::inverse(session_->volumeView().voxelToWorld) * glm::vec4(*hit, 1.0f);
            session_->setCursor(SurveyPoint{voxel.z, voxel.y, voxel.x}, this);
        } else {
            session_->setCursor(std::nullopt, this);
        }
        return;
    }
    const QPoint delta = event->pos() - lastMouse_;
    lastMouse_ = event->pos();
    render::Camera camera = session_->camera();
    const bool pan = dragButton_ == Qt::RightButton || dragButton_ == Qt::MiddleButton ||
                     (event->modifiers() & Qt::ShiftModifier);
    if (pan)
        camera.pan(static_cast<float>(delta.x()) / std::max(1, height()),
                   static_cast<float>(delta.y()) / std::max(1, height()));
    else
        camera.orbit(-0.4f * delta.x(), 0.4f * delta.y());
    session_->setCamera(camera);
}

void View3D::mouseReleaseEvent(QMouseEvent* event) {
    dragging_ = false;
    dragButton_ = Qt::NoButton;
    event->accept();
    startIdleWait();
}

void View3D::mouseDoubleClickEvent(QMouseEvent* event) {
    if (!session_) return;
    if (const auto hit = pick(event->position())) {
        render::Camera camera = session_->camera();
        camera.target = *hit;
        session_->setCamera(camera);
    }
}

void View3D::wheelEvent(QWheelEvent* event) {
    if (!session_) return;
    render::Camera camera = session_->camera();
    camera.zoom(std::pow(1.0015f, static_cast<float>(event->angleDelta().y())));
    session_->setCamera(camera);
    event->accept();
}

void View3D::leaveEvent(QEvent*) {
    if (!session_) return;
    session_->setCursor(std::nullopt, this);
}

std::optional<glm::vec3> View3D::pick(QPointF position) const {
    // At a quarter of the resolution: picking needs one ray, but a small frame set-up.
    const int w = std::max(1, width() / 4), h = std::max(1, height() / 4);
    try {
        return render::pickSurface(sceneAt(render::Quality::Final), w, h,
                                   static_cast<int>(position.x() / 4),
                                   static_cast<int>(position.y() / 4));
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

}  // namespace penumbra::ui
