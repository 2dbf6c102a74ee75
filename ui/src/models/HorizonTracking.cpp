#include "models/HorizonTracking.h"

#include <QStringList>
#include <QUndoStack>

#include <algorithm>
#include <chrono>

#include "commands/Commands.h"
#include "penumbra/ui/SurveySession.h"

namespace penumbra::ui {
QString HorizonTracking::eventTitle(HorizonEvent event) {
    switch (event) {
        case HorizonEvent::Peak:
            return tr("Peak");
        case HorizonEvent::Trough:
            return tr("Trough");
        case HorizonEvent::ZeroCrossingUp:
            return tr("Zero crossing − → +");
        case HorizonEvent::ZeroCrossingDown:
            return tr("Zero crossing + → −");
    }
    return {};
}

HorizonTracking::HorizonTracking(QUndoStack* undo, QObject* parent) : QObject(parent), undo_(undo) {
    connect(&job_, &JobRunner::progress, this, &HorizonTracking::progress);
    connect(&job_, &JobRunner::failed, this, [this](const QString& why) {
        running_ = false;
        emit stopped(why);
    });
    connect(&job_, &JobRunner::cancelled, this, [this] {
        running_ = false;
        emit stopped(tr("cancelled"));
    });
}

HorizonTracking::~HorizonTracking() {
    job_.cancel();
    job_.wait();
}

void HorizonTracking::setSession(SurveySession* session) {
    job_.cancel();
    job_.wait();
    running_ = false;
    index_ = -1;
    session_ = session;
}

bool HorizonTracking::start(int index, QString* why) {
    const auto refuse = [why](const QString& reason) {
        if (why) *why = reason;
        return false;
    };
    if (!session_ || index < 0 || index >= session_->horizonCount())
        return refuse(tr("No horizon to track: add one first."));
    if (running_ || job_.busy()) return refuse(tr("A horizon is being tracked already."));
    if (session_->streamed())
        return refuse(tr("Tracking needs the survey in memory; this one is streamed."));
    const Horizon& h = session_->horizon(index);
    if (h.seeds.empty())
        return refuse(
            tr("Pick at least one seed on an inline or crossline first (turn on picking)."));
    running_ = true;
    index_ = index;
    before_ = h;
    const TrackerParams params = session_->horizonEntry(index).tracker;
    job_.start([this, horizon = h, volume = session_->volume(), survey = session_->survey(),
                params](const ProgressCallback& progress) mutable -> std::function<void()> {
        const auto start = std::chrono::steady_clock::now();
        const TrackResult r = trackHorizon(horizon, volume, survey, params, progress);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const int64_t defined = horizon.grid.definedCount();
        QString summary =
            tr("Tracked %1 of %2 traces (%3 %) from %4 seed(s) in %5 s")
                .arg(defined)
                .arg(horizon.grid.size())
                .arg(100.0 * double(defined) / double(std::max<int64_t>(1, horizon.grid.size())), 0,
                     'f', 1)
                .arg(r.seedsUsed)
                .arg(seconds, 0, 'f', 2);
        if (!r.rejectedSeeds.empty())
            summary += tr("; %1 seed(s) had no %2 within ±%3 samples")
                           .arg(r.rejectedSeeds.size())
                           .arg(toString(params.event))
                           .arg(params.searchWindow);
        summary += stopReason(r.stop, params);
        return [this, grid = horizon.grid, summary] {
            running_ = false;
            if (session_ && index_ >= 0 && index_ < session_->horizonCount()) {
                Horizon after = session_->horizon(index_);
                after.grid = grid;
                undo_->push(
                    new EditHorizonCommand(session_, index_, before_, after, tr("Track horizon")));
            }
            emit finished(summary);
        };
    });
    return true;
}

void HorizonTracking::cancel() {
    job_.cancel();
}

void HorizonTracking::wait() {
    job_.wait();
}

QString HorizonTracking::stopReason(const TrackStop& stop, const TrackerParams& params) {
    if (stop.total() == 0) return {};
    QStringList parts;
    if (stop.lowCorrelation > 0)
        parts << tr("%1 with neighbour correlation below %2 (best %3)")
                     .arg(stop.lowCorrelation)
                     .arg(params.minCorrelation, 0, 'f', 2)
                     .arg(stop.bestRejectedCorrelation, 0, 'f', 2);
    if (stop.amplitudeChange > 0)
        parts << tr("%1 with an amplitude change above %2 %")
                     .arg(stop.amplitudeChange)
                     .arg(100.0 * params.maxAmplitudeChange, 0, 'f', 0);
    if (stop.noEvent > 0)
        parts << tr("%1 without a %2 within ±%3 samples")
                     .arg(stop.noEvent)
                     .arg(eventTitle(params.event).toLower())
                     .arg(params.searchWindow);
    // The advice follows the most common reason.
    const int64_t most = std::max({stop.lowCorrelation, stop.amplitudeChange, stop.noEvent});
    const QString advice = most == stop.lowCorrelation ? tr("try a lower minimum correlation")
                           : most == stop.amplitudeChange
                               ? tr("try a larger maximum amplitude change")
                               : tr("try a wider search window");
    return tr(". Stopped at %1 neighbouring trace(s): %2; %3")
        .arg(stop.total())
        .arg(parts.join(QStringLiteral(", ")))
        .arg(advice);
}

}  // namespace penumbra::ui
