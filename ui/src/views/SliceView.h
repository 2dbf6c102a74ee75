#pragma once

#include <QFont>
#include <QImage>
#include <QMarginsF>
#include <QTransform>
#include <QWidget>

#include <array>
#include <optional>
#include <vector>

#include "models/HorizonPicking.h"
#include "penumbra/ui/SurveySession.h"

class QScrollBar;

namespace penumbra::ui {

// One slice of the volume (inline, crossline or time) as an interpreter reads it: annotated axes
// (trace numbers along the top, Z in ms or m down the side; a time slice in map orientation has
// eastings and northings, like the base map, with its corners' line numbers), a colour bar with
// the clip's amplitudes, and the section display's colour map, clip, polarity and mode (variable
// density, wiggle or both) — one setting for all three views (SurveySession::sectionDisplay).
// Crosshairs mark the other two slices, a ring the point under the mouse in any other view.
//
// A time slice is north up by default, with the base map's orientation and handedness; the line
// grid (inlines down) is the alternative. Sections stretch to fill the view, or are drawn at a
// fixed scale (traces and Z units per cm).
//
// Mouse: the wheel zooms about the cursor, a left or middle drag (or the scroll bars) pans, a
// double-click fits the slice to the view again (fit()). Keys: arrows or +/− ask for the next
// slice, PageUp/PageDown 10 steps, Home/End the ends (the dock moves the slice, by its step).
//
// Horizons are drawn over the slice (lines on inlines and crosslines, their intersection on time
// slices; the active one thicker, its seeds as circles). With picking on (inline and crossline
// views), a click adds a seed to the active horizon, snapped to its event within the tracker's
// search window; Ctrl+click removes the nearest seed; a drag paints a line of picks, one per
// trace; the middle button still pans. Each click or drag is one undoable edit.
class SliceView : public QWidget {
    Q_OBJECT
  public:
    SliceView(SurveySession* session, SliceAxis axis, QWidget* parent = nullptr);

    SliceAxis axis() const { return axis_; }
    // The slice as currently coloured, one pixel per sample (for tests and screenshots).
    const QImage& image() const { return image_; }
    // Whether a scroll bar is shown (only when the zoomed section is larger than the plot).
    bool scrollBarsShown() const;
    QSize sizeHint() const override { return {420, 320}; }

    double zoom() const { return zoom_; }
    // The whole slice in the view again (zoom 1, no pan); a double-click does the same.
    void fit();
    // Where the crosshairs of the other two slices cross, in widget coordinates.
    QPointF crosshair() const;
    // The survey point at a widget position (fractional indices).
    SurveyPoint pointAt(QPointF position) const;
    // Widget position of the cell centre (column, row) of the image (column: the crossline, or
    // the inline on a crossline; row: the sample, or the inline on a time slice).
    QPointF positionOf(double column, double row) const;
    // The level of detail shown: 0, or a streamed survey's coarser preview until the full
    // resolution has been read.
    int shownLevel() const { return shownLevel_; }
    // Milliseconds the last slice extraction and colouring took.
    double lastUpdateMilliseconds() const { return lastUpdateMs_; }

    // What is drawn where, for painting and for tests. The plot is the data's area inside the
    // axes; ticks are labelled values at their position along their axis.
    struct Tick {
        double value = 0;
        double position = 0;  // x for the top axis, y for the side axis (widget pixels)
        QString text;
    };
    struct ColourBar {
        QRectF bar;
        double top = 0, bottom = 0;  // amplitudes at its top and bottom edges (±clip)
        std::vector<Tick> labels;    // y positions
    };
    QRectF plotRect() const;
    bool mapOriented() const;  // a time slice north up
    std::vector<Tick> topTicks() const;
    std::vector<Tick> sideTicks() const;
    QString topTitle() const;   // what the top axis counts: "XL", "IL" or "Easting (m)"
    QString sideTitle() const;  // "Time (ms)", "Depth (m)", "IL" or "Northing (m)"
    ColourBar colourBar() const;

  signals:
    void stepRequested(int delta);  // keys: the dock moves the slice
    // A pick edit of horizon `index` is complete (already applied): the dock makes it undoable.
    void horizonEdited(int index, const penumbra::Horizon& before, const QString& text);
    void message(const QString& text);  // e.g. "no peak within ±3 samples" for the status bar
    void zoomChanged(double zoom);

  protected:
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void leaveEvent(QEvent* event) override;

  private:
    // What plotRect's margins were measured for.
    struct MarginKey {
        QFont font;
        bool mapOriented = false;
        double first = 0.0, last = 0.0, clip = 0.0;
        bool operator==(const MarginKey&) const = default;
    };
    mutable std::optional<MarginKey> marginKey_;
    mutable QMarginsF margins_;
    void rebuildImage();
    void rebuildColormap();
    void onPositionChanged(SliceAxis axis, int index);
    // Which session axes run along this view's columns and rows.
    SliceAxis horizontalAxis() const;
    SliceAxis verticalAxis() const;
    int columns() const { return image_.width(); }
    int rows() const { return image_.height(); }
    // Index (column, row) → plot content pixels at zoom 1, and its size; then → widget.
    QTransform indexToContent() const;
    QSizeF contentSize() const;
    QTransform indexToWidget() const;
    void clampPan();
    void syncScrollBars();
    void paintAxes(QPainter& painter) const;
    void paintColourBar(QPainter& painter) const;
    void paintWiggles(QPainter& painter) const;
    void paintHorizons(QPainter& painter) const;
    bool canPick() const;
    // Adds a pick at a widget position (snapped); returns false when no event is near.
    bool removePickNear(QPointF position, Horizon& horizon) const;
    void report(const PickFeedback& feedback);

    SurveySession* session_;
    SliceAxis axis_;
    QImage image_;
    std::vector<float> values_;  // the slice's amplitudes, row-major like the image
    std::array<QRgb, 256> lut_{};
    double zoom_ = 1.0;
    QPointF pan_{0.0, 0.0};  // content offset from the plot's top-left, widget pixels
    QScrollBar* horizontalBar_ = nullptr;
    QScrollBar* verticalBar_ = nullptr;
    bool syncingBars_ = false;
    QPoint lastMouse_;
    bool panning_ = false;
    double lastUpdateMs_ = 0.0;
    int shownLevel_ = 0;
    double fullResolutionRead_ = 0.0;  // of a preview's full-resolution slice, from sliceProgress
    PickGesture picking_;
};

}  // namespace penumbra::ui
