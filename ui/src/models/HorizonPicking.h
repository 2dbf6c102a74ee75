#pragma once

// The pick rules of the inline and crossline views, without widgets (tested in ui_models): where
// a click becomes a seed and which seed a Ctrl+click removes. The views map pixels to survey
// points and back; these decide.
#include <functional>
#include <optional>
#include <vector>

#include <QPointF>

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

}  // namespace penumbra::ui
