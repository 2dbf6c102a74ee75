#pragma once

// The pick rules of the section views, without widgets (tested in ui_models): where a click
// becomes a seed, which seed a Ctrl+click removes, and the gesture that makes a press and a drag
// one undoable edit. The views map pixels to survey points and back; these decide.
#include <functional>
#include <optional>
#include <vector>

#include <QPointF>
#include <QString>

#include "penumbra/horizons/Horizon.h"
#include "penumbra/ui/SurveySession.h"

namespace penumbra::ui {

enum class PickOutcome {
    Picked,   // a seed at the event; a seed on the same trace before is replaced
    Outside,  // the point is off the survey's traces or samples
    NoEvent,  // no event of the horizon's kind within the search window
};

// A pick at fractional survey indices `at` on `horizon` (the session's active one, or a copy
// being edited): snapped to the nearest event of the horizon's kind within ±`searchWindow`
// samples of the nearest trace; one seed per trace. Needs the survey in memory (not streamed).
PickOutcome pickSeed(const SurveySession& session, Horizon& horizon, SurveyPoint at,
                     int searchWindow);

// Where a drag that moved from `from` (at trace column c0) to `to` (at c1) paints its picks: the
// stroke's point at each whole column it crossed after c0's, up to c1's, one per trace.
std::vector<QPointF> strokePoints(QPointF from, QPointF to, double c0, double c1);

// Removes the seed on slice `here` of `axis` (Inline or Crossline) nearest to `position` within
// `radius` pixels, where `toWidget(column, row)` places a seed's trace and sample on the view;
// its grid cell is cleared too if it was that seed's. False if none is that near.
bool removeSeedNear(const SurveySession& session, Horizon& horizon, SliceAxis axis, int here,
                    QPointF position, const std::function<QPointF(double, double)>& toWidget,
                    double radius = 8.0);
// The same for any view (an arbitrary line's): `place(il, xl, z)`, in fractional survey indices,
// gives a seed's widget position, or none where the view does not show its trace.
bool removeSeedNear(const SurveySession& session, Horizon& horizon, QPointF position,
                    const std::function<std::optional<QPointF>(double, double, double)>& place,
                    double radius = 8.0);

// One undoable horizon edit of a gesture: the horizon's index, its state before, the undo text.
struct PickEdit {
    int horizon;
    Horizon before;
    QString text;
};

// What a press tells the user and the undo stack: a message for the status bar (none where
// the press just picked), and for a Ctrl+click that removed a seed, its edit.
struct PickFeedback {
    QString message;
    std::optional<PickEdit> edit;
};

// The pick gesture of a section view (an inline, a crossline or an arbitrary line), without
// widgets: a press picks a seed at the mouse, or with Ctrl removes the nearest seed; a drag
// paints one pick per trace crossed; the release makes the press and the drag's picks one undo
// entry. Each view supplies only where a widget position lies in the survey, its trace column,
// and how a seed near a position is removed (which seeds it shows, and where).
class PickGesture {
  public:
    struct View {
        // The survey point under a widget position, or none off the view's traces.
        std::function<std::optional<SurveyPoint>(QPointF)> pointAt;
        // The position's trace column along the view (fractional), for the drag's strokes.
        std::function<double(QPointF)> column;
        // Removes the seed of `horizon` the view shows nearest `position` (removeSeedNear).
        std::function<bool(Horizon& horizon, QPointF position)> removeNear;
    };
    // `pickText` and `paintText` ("Paint %1 picks") name the undo entries.
    PickGesture(SurveySession& session, View view, QString pickText, QString paintText)
        : session_(session),
          view_(std::move(view)),
          pickText_(std::move(pickText)),
          paintText_(std::move(paintText)) {}

    PickFeedback press(QPointF position, bool remove);
    void move(QPointF position);
    // The gesture's edit, if it picked anything.
    std::optional<PickEdit> release();
    bool painting() const { return painting_; }

  private:
    bool pickAt(QPointF position, Horizon& horizon, QString* message);

    SurveySession& session_;
    View view_;
    QString pickText_, paintText_;
    bool painting_ = false;
    int picks_ = 0;  // the drag's picks so far, the press's included
    QPointF last_;
    Horizon before_;
};

}  // namespace penumbra::ui
