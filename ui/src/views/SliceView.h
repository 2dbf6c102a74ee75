#pragma once

#include <QImage>
#include <QWidget>

#include <array>

#include "penumbra/ui/SurveySession.h"

namespace penumbra::ui {

// One slice of the volume (inline, crossline or time), painted with a colormap (seismic
// red-white-blue or gray) at a percentile clip (0.5 % by default), with crosshairs at the other
// two slices' positions and a marker at the point under the mouse in any other view.
//
// Mouse: the wheel zooms about the cursor, a left or middle drag pans, a double-click resets the
// view. Keys: arrows or +/− step the slice by 1, PageUp/PageDown by 10, Home/End to the ends.
//
// Horizons are drawn over the slice (lines on inlines and crosslines, their intersection on time
// slices; the active one thicker, its seeds as circles). With picking on (inline and crossline
// views), a click adds a seed to the active horizon, snapped to its event within the tracker's
// search window; Ctrl+click removes the nearest seed; a drag paints a line of picks, one per
// trace; the middle button still pans. Each click or drag is one undoable edit.
class SliceView : public QWidget {
    Q_OBJECT
  public:
    enum class Colormap { Seismic, Gray };

    SliceView(SurveySession* session, SliceAxis axis, QWidget* parent = nullptr);

    SliceAxis axis() const { return axis_; }
    // The slice as currently coloured, one pixel per sample (for tests and screenshots).
    const QImage& image() const { return image_; }
    QSize sizeHint() const override { return {420, 320}; }

    Colormap colormap() const { return colormap_; }
    void setColormap(Colormap colormap);
    double clipPercentile() const { return clipPercentile_; }
    void setClipPercentile(double percentile);

    double zoom() const { return zoom_; }
    // Where the crosshairs of the other two slices are drawn, in widget coordinates.
    QPointF crosshair() const;
    // The survey point at a widget position (fractional indices).
    SurveyPoint pointAt(QPointF position) const;
    QPointF positionOf(double column, double row) const;
    // Milliseconds the last slice extraction and colouring took.
    double lastUpdateMilliseconds() const { return lastUpdateMs_; }

  signals:
    void stepRequested(int delta);  // keys: the dock turns it into an undoable slice move
    // A pick edit of horizon `index` is complete (already applied): the dock makes it undoable.
    void horizonEdited(int index, const penumbra::Horizon& before, const QString& text);
    void message(const QString& text);  // e.g. "no peak within ±3 samples" for the status bar

  protected:
    void paintEvent(QPaintEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void leaveEvent(QEvent* event) override;

  private:
    void rebuildImage();
    void rebuildColormap();
    void onPositionChanged(SliceAxis axis, int index);
    // Which session axes run along this view's horizontal and vertical directions.
    SliceAxis horizontalAxis() const;
    SliceAxis verticalAxis() const;
    QRectF imageRect() const;
    void paintHorizons(QPainter& painter) const;
    bool canPick() const;
    // Adds a pick at a widget position (snapped); returns false when no event is near.
    bool pickAt(QPointF position, Horizon& horizon, bool quiet);
    bool removePickNear(QPointF position, Horizon& horizon) const;

    SurveySession* session_;
    SliceAxis axis_;
    QImage image_;
    std::array<QRgb, 256> lut_{};
    Colormap colormap_ = Colormap::Seismic;
    double clipPercentile_ = 0.5;
    double clip_ = 1.0;
    double zoom_ = 1.0;
    QPointF pan_{0.0, 0.0};  // offset of the image in widget pixels
    QPoint lastMouse_;
    bool panning_ = false;
    double lastUpdateMs_ = 0.0;
    bool painting_ = false;
    int paintPicks_ = 0;
    QPointF lastPaint_;
    Horizon paintBefore_;
};

}  // namespace penumbra::ui
