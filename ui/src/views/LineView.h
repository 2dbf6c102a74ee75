#pragma once

#include <QImage>
#include <QWidget>

#include <memory>
#include <optional>
#include <vector>

#include "models/HorizonPicking.h"
#include "penumbra/ui/SurveySession.h"
#include "views/SectionPainting.h"

namespace penumbra::ui {

// The section along the session's active arbitrary line, as the inline and crossline views show
// theirs: the section display's colour map, clip, polarity and mode (density, wiggle or both), a
// colour bar, Z down the side, the distance along the line across the top, and each node a
// dashed vertical line labelled with its IL/XL. Visible horizons are drawn where they cross the
// line (bilinear between their cells, like the traces). With picking on, a click adds a seed to
// the active horizon at the nearest survey trace, snapped to its event as on the inline and
// crossline views; a drag paints a pick on every trace it crosses, Ctrl+click removes the nearest
// seed on the line; each is one undoable edit. The point under the mouse is shared with the other
// views. Without a line, or on a streamed survey, it says why there is no section.
class LineView : public QWidget {
    Q_OBJECT
  public:
    explicit LineView(SurveySession* session, QWidget* parent = nullptr);
    QSize sizeHint() const override { return {520, 320}; }

    // The section as coloured, one pixel per sample (null without one), and why there is none.
    const QImage& image() const { return image_; }
    const QString& emptyReason() const { return emptyReason_; }
    // The traces and amplitudes shown (null without a section).
    const std::shared_ptr<const SurveySession::LineSection>& section() const { return section_; }

    // Geometry, for painting and tests: the data's area, the widget position of (trace, sample),
    // and the labels drawn over the nodes.
    QRectF plotRect() const;
    QPointF positionOf(double trace, double sample) const;
    // A node's label sits over its trace; where nodes lie closer than their labels are wide, a
    // label moves right of the one before it, and one that then has no room is left out.
    struct NodeLabel {
        QString text;
        double x = 0;  // widget position of the node's trace
        QRectF box;    // where the label is drawn (empty: left out)
    };
    std::vector<NodeLabel> nodeLabels() const;
    // A horizon's Z along the line in samples (NaN where undefined), trace by trace.
    std::vector<double> horizonSamples(int horizon) const;
    // The survey point at a widget position: between the line's traces as the section mixes them
    // (none outside the plot or without a section).
    std::optional<SurveyPoint> pointAt(QPointF position) const;

  signals:
    // A pick of horizon `index` is complete (already applied): the dock makes it undoable.
    void horizonEdited(int index, const penumbra::Horizon& before, const QString& text);
    void message(const QString& text);

  protected:
    void paintEvent(QPaintEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void leaveEvent(QEvent* event) override;

  private:
    void rebuild();
    QTransform indexToWidget() const;
    bool removePickNear(Horizon& horizon, QPointF position) const;
    SurveySession* session_;
    std::shared_ptr<const SurveySession::LineSection> section_;
    PickGesture picking_;
    QImage image_;
    QString emptyReason_;
    SectionColourTable table_{};
};

}  // namespace penumbra::ui
