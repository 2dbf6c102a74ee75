#include "models/HorizonPicking.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <QCoreApplication>

#include "penumbra/horizons/Tracker.h"

namespace penumbra::ui {

PickOutcome pickSeed(const SurveySession& session, Horizon& horizon, SurveyPoint at,
                     int searchWindow) {
    const auto il = static_cast<int64_t>(std::lround(at.il)),
               xl = static_cast<int64_t>(std::lround(at.xl));
    if (!horizon.grid.contains(il, xl) || !(at.z >= 0) || at.z > session.count(SliceAxis::Time) - 1)
        return PickOutcome::Outside;
    const auto event = snapToEvent(session.volume(), il, xl, at.z, horizon.event, searchWindow);
    if (!event) return PickOutcome::NoEvent;
    const Survey& s = session.survey();
    const double z = s.z.valueAt(event->z);
    const InlineCrossline lines = s.linesAt(double(il), double(xl));
    // One seed per trace: a new pick on a trace replaces the old one.
    std::erase_if(horizon.seeds, [&](const HorizonPick& q) {
        return std::lround(s.inlines.indexOf(q.il)) == il &&
               std::lround(s.crosslines.indexOf(q.xl)) == xl;
    });
    horizon.seeds.push_back({lines.il, lines.xl, z});
    horizon.grid.set(il, xl, static_cast<float>(z), HorizonCell::Seed);
    return PickOutcome::Picked;
}

std::vector<QPointF> strokePoints(QPointF from, QPointF to, double c0, double c1) {
    std::vector<QPointF> points;
    const auto first = std::lround(c0), last = std::lround(c1);
    const long step = last >= first ? 1 : -1;
    for (long c = first + step; step > 0 ? c <= last : c >= last; c += step) {
        const double f = c1 == c0 ? 1.0 : (static_cast<double>(c) - c0) / (c1 - c0);
        points.push_back(from + (to - from) * std::clamp(f, 0.0, 1.0));
    }
    return points;
}

bool removeSeedNear(const SurveySession& session, Horizon& horizon, SliceAxis axis, int here,
                    QPointF position, const std::function<QPointF(double, double)>& toWidget,
                    double radius) {
    return removeSeedNear(
        session, horizon, position,
        [&](double il, double xl, double z) -> std::optional<QPointF> {
            if (std::abs((axis == SliceAxis::Inline ? il : xl) - here) > 0.5) return std::nullopt;
            return toWidget(axis == SliceAxis::Inline ? xl : il, z);
        },
        radius);
}

bool removeSeedNear(const SurveySession& session, Horizon& horizon, QPointF position,
                    const std::function<std::optional<QPointF>(double, double, double)>& place,
                    double radius) {
    const Survey& s = session.survey();
    int best = -1;
    double bestDistance = radius;
    for (std::size_t i = 0; i < horizon.seeds.size(); ++i) {
        const HorizonPick& p = horizon.seeds[i];
        const auto q = place(s.inlines.indexOf(p.il), s.crosslines.indexOf(p.xl), s.z.indexOf(p.z));
        if (!q) continue;
        const double d = std::hypot(q->x() - position.x(), q->y() - position.y());
        if (d < bestDistance) {
            bestDistance = d;
            best = static_cast<int>(i);
        }
    }
    if (best < 0) return false;
    const HorizonPick p = horizon.seeds[static_cast<std::size_t>(best)];
    horizon.seeds.erase(horizon.seeds.begin() + best);
    const auto il = std::lround(s.inlines.indexOf(p.il)),
               xl = std::lround(s.crosslines.indexOf(p.xl));
    if (horizon.grid.contains(il, xl) &&
        horizon.grid.cells[horizon.grid.index(il, xl)] == HorizonCell::Seed)
        horizon.grid.clear(il, xl);
    return true;
}

bool PickGesture::pickAt(QPointF position, Horizon& horizon, QString* message) {
    const auto at = view_.pointAt(position);
    if (!at) return false;
    const int window = session_.horizonEntry(session_.activeHorizon()).tracker.searchWindow;
    const PickOutcome outcome = pickSeed(session_, horizon, *at, window);
    if (outcome == PickOutcome::NoEvent && message)
        *message =
            QCoreApplication::translate("PickGesture", "No %1 within ±%2 samples here: no pick")
                .arg(QString::fromLatin1(toString(horizon.event)))
                .arg(window);
    return outcome == PickOutcome::Picked;
}

PickFeedback PickGesture::press(QPointF position, bool remove) {
    PickFeedback feedback;
    const int index = session_.activeHorizon();
    if (index < 0 || !view_.pointAt(position)) return feedback;
    Horizon horizon = session_.horizon(index);
    const Horizon before = horizon;
    if (remove) {
        if (view_.removeNear(horizon, position)) {
            session_.setHorizon(index, std::move(horizon));
            feedback.edit =
                PickEdit{index, before, QCoreApplication::translate("PickGesture", "Remove pick")};
        } else {
            feedback.message = QCoreApplication::translate(
                "PickGesture", "No pick of this horizon near the mouse");
        }
        return feedback;
    }
    before_ = before;
    painting_ = true;
    last_ = position;
    picks_ = pickAt(position, horizon, &feedback.message) ? 1 : 0;
    if (picks_) session_.setHorizon(index, std::move(horizon));
    return feedback;
}

void PickGesture::move(QPointF position) {
    if (!painting_) return;
    const int index = session_.activeHorizon();
    if (index < 0) return;
    Horizon horizon = session_.horizon(index);
    int added = 0;
    for (const QPointF& p :
         strokePoints(last_, position, view_.column(last_), view_.column(position)))
        added += pickAt(p, horizon, nullptr) ? 1 : 0;
    if (added) {
        picks_ += added;
        session_.setHorizon(index, std::move(horizon));
    }
    last_ = position;
}

std::optional<PickEdit> PickGesture::release() {
    if (!painting_) return std::nullopt;
    painting_ = false;
    const int picks = std::exchange(picks_, 0);
    const int index = session_.activeHorizon();
    if (picks == 0 || index < 0) return std::nullopt;
    return PickEdit{index, std::move(before_), picks == 1 ? pickText_ : paintText_.arg(picks)};
}

}  // namespace penumbra::ui
