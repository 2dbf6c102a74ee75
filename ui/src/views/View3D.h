#pragma once

#include <QElapsedTimer>
#include <QImage>
#include <QOpenGLFunctions>
#include <QOpenGLWidget>
#include <QTimer>
#include <QWidget>

#include <optional>

#include <memory>

#include "penumbra/ui/SurveySession.h"
#include "workspace/RenderService.h"

class QOpenGLTexture;
class QOpenGLTextureBlitter;

namespace penumbra::ui {

struct DeviceFramePath;

// The central 3D view: shows the directional-occlusion renderer's image. Rendering runs off the
// GUI thread (RenderService); while the mouse drags, frames are requested at interactive quality
// (doubled Δt and Δb, half resolution or less) and a final-quality frame follows once the view has
// been idle for a moment. A new request cancels a stale frame. The interactive frames keep to a
// budget of kInteractiveBudgetMs: where the renderer needs longer (the CPU on a laptop), the
// next ones are smaller, down to a quarter of the view's size; the final frame is always full
// size.
//
// Every frame comes from the render service's renderer, the one the application chose and
// checked. Where that renderer keeps frames on the device (DeviceImages.h) and can register this
// view's GL pixel buffer (a CUDA device driving this GL), frames are copied into the buffer and
// uploaded into the texture on the GPU; otherwise (a software GL such as llvmpipe under Xvfb,
// another GPU's context) the image comes through host memory. A renderer without device frames
// (the CPU renderer) gets no GL surface at all: the view paints its frames with QPainter. The
// path taken is logged and shown by pathDescription().
//
// Mouse: left drag orbits, right or middle drag (or Shift + left) pans, the wheel zooms, a
// double-click centres the view on the surface under the cursor.
class GlCanvas;

class View3D : public QWidget {
    Q_OBJECT
  public:
    // Made once; shows the session it is given (none: nothing).
    View3D(RenderService* service, QWidget* parent = nullptr);
    void setSession(SurveySession* session);
    ~View3D() override;

    // The image on screen when it came through host memory (null for device frames, which go
    // straight into the GL texture) and the stats it was rendered with.
    const QImage& frame() const { return frame_; }
    const render::RenderStats& frameStats() const { return stats_; }
    render::Quality frameQuality() const { return quality_; }
    // A streamed survey's final frame is being refined with bricks loaded since it was drawn.
    bool refining() const { return refining_; }
    QString pathDescription() const { return path_; }
    // The last frame as it reached the GL texture or the painter, without the overlay: for device
    // frames it is read back from the pixel buffer the renderer copied into (slow: for checks
    // such as tests/gpu/gpu_view3d, not for display). Null before the first frame.
    QImage shownFrame();
    // The scene a frame of that quality renders (the session's, with clip planes fitted).
    render::Scene sceneAt(render::Quality quality) const;
    // Frames shown so far.
    uint64_t framesShown() const { return framesShown_; }
    // The compass's needle, a unit vector in widget coordinates (y down): grid north in the
    // horizontal plane as seen from the camera, up for straight ahead. None without a survey
    // transform.
    std::optional<QPointF> northArrow() const;
    // Why the last frame could not be rendered (shown on the view until one succeeds), or empty.
    QString renderFailure() const { return failure_; }
    // The interactive frames' size as a fraction of the view's, in [kMinInteractiveScale,
    // kMaxInteractiveScale]: adapted to the render times of the last ones.
    static constexpr double kInteractiveBudgetMs = 1000.0 / 30.0;
    static constexpr float kMinInteractiveScale = 0.25f, kMaxInteractiveScale = 0.5f;
    float interactiveScale() const { return interactiveScale_; }

    // The labels along one edge per axis, on the box's outline (Z on the left, line numbers
    // below): line numbers and Z at round values, and each axis's title past the edge's end
    // (the view draws them over the frame).
    struct BoxTick {
        int axis;         // storage axis: 0 samples (Z), 1 crosslines, 2 inlines
        double value;     // the line number or Z (titles: 0)
        QPointF at;       // on the edge, widget pixels
        QPointF outward;  // unit direction from the edge to the label, away from the box
        QString text;
        bool title;
    };
    std::vector<BoxTick> boxTicks() const;

    // Asks for a new frame: interactive now, final when idle.
    void requestRender();
    // How long the view rests after the last input before its final frame: twice the last final
    // frame's render time, within [kMinFinalDelayMs, kMaxFinalDelayMs] (the longest until a final
    // frame of this survey has been timed), so that a fast renderer's final frame follows the
    // release at once and a slow one's does not start in every pause of a drag.
    static constexpr int kMinFinalDelayMs = 16, kMaxFinalDelayMs = 250;
    int finalFrameDelay() const;
    // A fixed wait instead (a wait already running restarts with it): tests that must decide
    // which frames are rendered set it.
    void setFinalFrameDelay(int milliseconds) {
        fixedFinalDelayMs_ = milliseconds;
        idle_.setInterval(milliseconds);
    }
    QSize sizeHint() const override { return {800, 600}; }

    // Whether the display gives an OpenGL context (checked once); without one the view paints its
    // image with QPainter instead (slower, but never fails).
    static bool openGlAvailable();
    bool usesOpenGl() const { return glCanvas_ != nullptr; }
    // Whether frames stay on the device and reach the screen through the GL pixel buffer.
    bool usesDeviceFrames() const { return deviceFrames_ != nullptr; }

  signals:
    // One frame on screen: its quality and how long it took to render.
    void frameShown(penumbra::render::Quality quality, double milliseconds, const QString& backend);
    // A frame could not be rendered (the status bar says so too).
    void renderFailed(const QString& message);

  protected:
    void resizeEvent(QResizeEvent* event) override;
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void leaveEvent(QEvent* event) override;

  private:
    std::optional<QPointF> northArrow(const render::VolumeView& volume,
                                      const render::Camera& camera) const;
    friend class GlCanvas;
    void initializeGl(QOpenGLFunctions* gl, const QString& glRenderer);
    void paintGl(QOpenGLFunctions* gl);
    void paintFrame(QPainter& painter);
    void requestQuality(render::Quality quality);
    void adaptInteractiveScale(render::Quality quality, double milliseconds);
    void refresh();
    void onFrame(const QImage& image, const render::RenderStats& stats, render::Quality quality);
    void onDeviceFrame(const DeviceFrame& frame, const render::RenderStats& stats,
                       render::Quality quality);
    void drawOverlay(QPainter& painter);
    std::optional<glm::vec3> pick(QPointF position) const;

    SurveySession* session_ = nullptr;
    RenderService* service_;
    QImage frame_;
    render::RenderStats stats_;
    render::Quality quality_ = render::Quality::Final;
    bool refining_ = false;
    uint64_t framesShown_ = 0;
    QString failure_;
    float interactiveScale_ = kMaxInteractiveScale;
    QString path_ = QStringLiteral("copy from host memory");
    QTimer idle_;
    void startIdleWait();
    int fixedFinalDelayMs_ = -1;  // setFinalFrameDelay; −1: from the final frame's cost
    double lastFinalMs_ = -1.0;   // the last final frame's render time (−1: none yet)
    QPoint lastMouse_;
    Qt::MouseButton dragButton_ = Qt::NoButton;
    bool dragging_ = false;
    class GlCanvas* glCanvas_ = nullptr;
    bool glReady_ = false;
    std::unique_ptr<QOpenGLTexture> texture_;
    std::unique_ptr<QOpenGLTextureBlitter> blitter_;
    bool textureStale_ = true;
    std::unique_ptr<DeviceFramePath> deviceFrames_;
};

}  // namespace penumbra::ui
