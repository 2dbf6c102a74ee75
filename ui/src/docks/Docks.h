#pragma once

// The smaller docks: render parameters, base map and survey information.
#include <QDockWidget>
#include <QImage>
#include <QWidget>

#include "docks/SessionDock.h"
#include "penumbra/horizons/Contours.h"

#include <functional>
#include <map>

#include "penumbra/render/Renderer.h"
#include "penumbra/ui/SurveySession.h"

class QCheckBox;
class QComboBox;
class QPushButton;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;
class QUndoStack;

class QFontMetricsF;
class QPainter;

namespace penumbra::ui {

class LightDial;

// Shading (DO or EA), step Δt (and the samples per ray it gives), occlusion interval Δb, cone
// angle θ, absorption and ambient intensity; every change is an undoable command and re-renders
// at interactive quality at once. The frame times of the last interactive and final frames show
// each change's cost.
class RenderParamsDock : public SessionDock {
    Q_OBJECT
  public:
    // Made once; its body is made for each session (setSession; none: empty).
    RenderParamsDock(QUndoStack* undo, QWidget* parent = nullptr);
    void setSession(SurveySession* session) override;

    QComboBox* shading() const { return shading_; }
    QDoubleSpinBox* step() const { return step_; }
    QSpinBox* interval() const { return interval_; }
    QDoubleSpinBox* coneAngle() const { return cone_; }
    QDoubleSpinBox* absorption() const { return absorption_; }
    QDoubleSpinBox* ambient() const { return ambient_; }
    QDoubleSpinBox* horizonReveal() const { return reveal_; }
    QDoubleSpinBox* verticalScale() const { return zScale_; }
    // The light: its frame (0: follows the view, 1: fixed to the survey), azimuth, elevation, the
    // dial to drag the sun on, the reset to the headlight, and the note when the renderer uses
    // another direction than the one set.
    QComboBox* lightFrame() const { return lightFrame_; }
    QDoubleSpinBox* lightAzimuth() const { return lightAzimuth_; }
    QDoubleSpinBox* lightElevation() const { return lightElevation_; }
    LightDial* lightDial() const { return lightDial_; }
    QPushButton* headlight() const { return headlight_; }
    QLabel* lightNote() const { return lightNote_; }

    // A frame on screen: its time, and the step it took (world units; a streamed survey's final
    // frame steps 2^L times the set step where its finest wanted level is L).
    void showFrameTime(render::Quality quality, double milliseconds, const QString& backend,
                       float step = 0.0f);
    QLabel* samplesPerRay() const { return samples_; }

  private:
    void sync();
    void syncLight();
    void changeLight(const QString& text, const ProjectLight& after, int gesture);
    double worldStep() const;  // the step the renderer is given
    void change(const QString& text, int field,
                const std::function<void(render::RenderParams&)>& apply);

    SurveySession* session_ = nullptr;
    QUndoStack* undo_;
    QComboBox* shading_ = nullptr;
    QDoubleSpinBox* step_;
    QLabel* samples_;
    QSpinBox* interval_;
    QDoubleSpinBox* cone_;
    QDoubleSpinBox* absorption_;
    QDoubleSpinBox* ambient_;
    QDoubleSpinBox* reveal_;
    QDoubleSpinBox* zScale_;
    QCheckBox* planes_;
    QComboBox* lightFrame_ = nullptr;
    QDoubleSpinBox* lightAzimuth_ = nullptr;
    QDoubleSpinBox* lightElevation_ = nullptr;
    LightDial* lightDial_ = nullptr;
    QPushButton* headlight_ = nullptr;
    QLabel* lightNote_ = nullptr;
    int lightGesture_ = 0;  // the drag or spin-box gesture in progress (0: none)
    QLabel* timing_ = nullptr;
    double interactiveMs_ = 0, finalMs_ = 0;
    int finalStepFactor_ = 1;  // the last final frame's step over the set one (2^level)
    bool syncing_ = false;
    int gesture_ = 0, gestureField_ = 0;  // the render-parameter edit in progress
};

// Map view of the survey in X/Y, north up and east right: the outline with inline and
// crossline numbers at the corners, the current inline and crossline, a coordinate grid labelled
// in the margins, a north arrow, a scale bar and the cursor; the active horizon as a time or
// depth map (uncoloured where undefined) with its colour scale and coverage.
class BaseMapView : public QWidget {
    Q_OBJECT
  public:
    explicit BaseMapView(SurveySession* session, QWidget* parent = nullptr);
    QSize sizeHint() const override { return {320, 260}; }
    // Widget position of a map point (for tests).
    QPointF toWidget(XY xy) const;
    // The coordinate grid's spacing in map units: a round number (1, 2 or 5 × 10^k) that gives
    // at most five grid lines across, and never so small that the grid's labels overlap.
    double gridStep() const;
    // The font of the grid's labels (for tests).
    QFont labelFont() const;

    // Where each piece of text and furniture goes; painting draws exactly this. The grid's
    // eastings label the bottom margin, its northings the left one; the map (outline, corner
    // labels, scale bar, north arrow, legend) stays inside `plot`.
    struct Text {
        QString text;
        QRectF rect;
    };
    struct Layout {
        QRectF plot;
        std::vector<Text> eastings, northings, corners;
        QRectF scaleBar, northArrow, legend;  // legend: empty without a horizon map
    };
    Layout layout() const;
    // The active horizon as the map draws it (null without one), coloured as in 3D, and the
    // texts at the ends of its legend's colour scale (Z range with unit, or the amplitudes).
    const QImage& horizonImage() const;
    std::pair<QString, QString> legendEnds() const;
    // Contours of the active horizon over its map, every `interval` in the survey's Z unit (0: a
    // round interval for about ten levels), each fifth one heavier and labelled.
    void setContours(bool shown, double interval);
    bool contoursShown() const { return contoursShown_; }
    // The interval in use (the automatic one resolved) and the levels as drawn; empty when hidden
    // or without a horizon.
    double contourInterval() const;
    const std::vector<ContourLevel>& contours() const;
    // Where each contour label is drawn (for tests): its text and rectangle.
    std::vector<Text> contourLabels() const;
    // The map point at a widget position.
    XY toMap(QPointF position) const;

    // What the map shows: the active horizon's Z, or with a base horizon the isochron from the
    // active horizon down to it (base − active: thickness in time, or isopach in depth), coloured
    // from thin to thick with its legend and contoured like a horizon. −1: the horizon itself.
    void setIsochronBase(int horizon);
    int isochronBase() const;  // its index now, or −1
    // The grid the map shows and contours (the active horizon's or the isochron); null: none.
    const HorizonGrid* mappedGrid() const;
    QString mapTitle() const;  // the horizon's name, or "Isochron <top> → <base>"

    // Drawing an arbitrary line: while on, each click adds a node where it is; a double-click,
    // Enter or a right click ends the line (lineDrawn, with 2 nodes or more), Escape drops it.
    void setDrawing(bool on);
    bool drawing() const { return drawing_; }
    const std::vector<XY>& drawnNodes() const { return drawn_; }

  signals:
    void lineDrawn(const penumbra::ArbitraryLine& line);
    void drawingChanged(bool on);

  protected:
    void paintEvent(QPaintEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void leaveEvent(QEvent* event) override;

  private:
    struct Frame {
        double scale, offsetX, offsetY;
        QRectF plot;
    };
    Frame frame() const;
    // The map coordinates at the plot's edges.
    struct MapRect {
        double x0, x1, y0, y1;
    };
    MapRect visibleMap() const;
    QString cornerText(int corner) const;
    double legendHeight(const QFontMetricsF& text) const;
    void paintLegend(QPainter& painter, const QRectF& rect) const;
    void paintLines(QPainter& painter) const;
    const HorizonGrid* isochron() const;  // null unless a base other than the active is chosen
    uint64_t isochronBaseId_ = 0;         // the base horizon's entry id (0: none)
    mutable HorizonGrid isochron_;
    mutable std::pair<uint64_t, uint64_t> isochronKey_{0, 0};  // the two grids' revisions
    mutable double isochronLow_ = 0.0, isochronHigh_ = 0.0;
    mutable bool imageIsIsochron_ = false;
    mutable std::pair<uint64_t, uint64_t> imageIsochronKey_{0, 0};
    mutable std::pair<uint64_t, uint64_t> contoursKey_{0, 0};  // revisions (isochron) or (0, id)
    void finishDrawing();
    bool drawing_ = false;
    std::vector<XY> drawn_;
    std::optional<QPointF> rubberBand_;  // the mouse while drawing
    bool contoursShown_ = false;
    double contourSetting_ = 0.0;  // 0: automatic
    mutable std::vector<ContourLevel> contours_;
    mutable double contoursInterval_ = 0.0;
    SurveySession* session_;
    mutable QImage horizonImage_;
    mutable std::shared_ptr<const SurveySession::SurfaceData> horizonData_;  // horizonImage_'s
};

// The base map with its contour controls ("Contours", the interval), kept from survey to survey,
// and Draw Line, which adds the line drawn on the map as an undoable edit.
class BaseMapDock : public SessionDock {
    Q_OBJECT
  public:
    explicit BaseMapDock(QUndoStack* undo, QWidget* parent = nullptr);
    void setSession(SurveySession* session) override;
    BaseMapView* view() const { return view_; }

    // Writes what the map shows (horizon Z or isochron) as a grid, ZMAP+ or CPS-3 by the file's
    // extension (ZMAP+ for another); an error message, or empty.
    QString exportMap(const QString& path);

  signals:
    void lineAdded();  // a line was drawn and added (the window shows its section)
    void message(const QString& text);

  private:
    void refillMapChoice();
    QUndoStack* undo_;
    SurveySession* session_ = nullptr;
    BaseMapView* view_ = nullptr;
    QComboBox* mapChoice_ = nullptr;
    bool contoursShown_ = false;
    double contourInterval_ = 0.0;
};

// The survey's facts (name, CRS, ranges, bin size, rotation) and the readout of the point under
// the mouse in any view: IL, XL, Z, amplitude, X/Y, latitude/longitude and MGRS.
class SurveyInfoDock : public SessionDock {
    Q_OBJECT
  public:
    explicit SurveyInfoDock(QWidget* parent = nullptr);
    void setSession(SurveySession* session) override;
    // The readout's text, field by field (for tests): "IL", "XL", "Z", "Amplitude", "X", "Y",
    // "Latitude", "Longitude", "MGRS".
    QString field(const QString& name) const;

  private:
    void updateCursor();
    SurveySession* session_ = nullptr;
    std::map<QString, QLabel*> fields_;
};

// One line for the status bar: the cursor readout.
QString readoutLine(const SurveySession& session, const SurveyPoint& point);

}  // namespace penumbra::ui
