#pragma once

// The directional-occlusion 3D view as one widget a host drops into its own layout (as VTK's
// QVTKOpenGLNativeWidget): it renders the session it is given on CUDA, where a device is present
// and its renderer passes the self-check against the CPU, or on the CPU; progressively
// (interactive frames while the user drags, the final frame once the view rests). Mouse: left
// drag orbits, right or middle drag pans, the wheel zooms, a double-click centres the view.
#include <QImage>
#include <QWidget>

#include <memory>

#include "penumbra/render/Backends.h"
#include "penumbra/ui/Export.h"

namespace penumbra::ui {

class SurveySession;

class PENUMBRA_WIDGETS_EXPORT DoView : public QWidget {
    Q_OBJECT
  public:
    // Chooses its renderer now (createRenderer: Auto tries the device first). Throws
    // render::RenderError where Cuda is asked for and none is usable.
    explicit DoView(render::Backend backend = render::Backend::Auto, QWidget* parent = nullptr);
    ~DoView() override;

    // Shows `session` (not owned; null: nothing). The session must outlive the view, or be
    // replaced (setSession(nullptr)) before it goes. Throws nothing.
    void setSession(SurveySession* session);
    SurveySession* session() const;

    // Which renderer draws it, and why ("cuda (NVIDIA H100 …; self-check passed …)" or
    // "cpu (2 threads; CUDA: …)"). Throws nothing.
    QString backendDescription() const;
    // The last frame shown as it came from the renderer (8-bit RGBA over black, without the
    // view's overlay), and whether it is a final-quality one. Null before the first frame (and
    // for device frames on a GPU, which go straight to GL). Throws nothing.
    QImage lastFrame() const;
    bool lastFrameFinal() const;
    // Asks for a frame now (interactive, then final when idle). Throws nothing.
    void refresh();

  signals:
    // A frame reached the screen: final or interactive, and its render time.
    void frameShown(bool final, double milliseconds);
    // A frame could not be rendered; the view shows why until one succeeds.
    void renderFailed(const QString& message);

  private:
    struct Impl;
    std::unique_ptr<Impl> d_;
};

}  // namespace penumbra::ui
