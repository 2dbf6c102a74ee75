#pragma once

#include <QWidget>

#include <functional>

#include "penumbra/project/Project.h"

namespace penumbra::ui {

// Where the sun is, dragged with the mouse. Fixed to the survey it is a map compass, north up:
// the angle from north is the azimuth (clockwise), the distance from the rim the elevation (the
// rim is the horizon, the centre straight up), as on a hill-shade dialog. Following the view it
// is the hemisphere facing the viewer: the centre is the headlight, a point (x, y) of the unit
// disc the light (x, y, √(1 − x² − y²)) in eye space. The allowed lights (docs/renderer.md,
// "Light direction") are inside the ring drawn where the view frame's tilt reaches its limit;
// on the survey's compass, the suns the renderer cannot take from the current view are shaded.
class LightDial : public QWidget {
    Q_OBJECT
  public:
    explicit LightDial(QWidget* parent = nullptr);
    QSize sizeHint() const override { return {120, 120}; }
    QSize minimumSizeHint() const override { return {90, 90}; }

    void setLight(const ProjectLight& light);
    const ProjectLight& light() const { return light_; }
    // The greatest tilt from the view axis the renderer allows (the ring of the view frame).
    void setMaxTiltDegrees(double degrees);
    // Whether the renderer takes a survey-fixed sun as it is from the current view (none: all).
    void setAllowed(std::function<bool(const ProjectLight&)> allowed);
    bool allowed(const ProjectLight& light) const { return !allowed_ || allowed_(light); }
    // Widget position of a light, and the light at a widget position (for the mouse and tests).
    QPointF toWidget(const ProjectLight& light) const;
    ProjectLight lightAt(QPointF position) const;

  signals:
    void pressed();
    void dragged(const ProjectLight& light);  // each move of a drag, and the press itself
    void released();

  protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;

  private:
    QPointF centre() const;
    double radius() const;
    ProjectLight light_;
    double maxTilt_ = 55.0;
    std::function<bool(const ProjectLight&)> allowed_;
    bool dragging_ = false;
};

}  // namespace penumbra::ui
