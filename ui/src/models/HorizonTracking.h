#pragma once

// Tracking a horizon in the background, without widgets (tested in ui_models): the rules of when
// it may start, what it reports, and that a finished track is one undo entry. The horizons dock
// shows its state; the main window cancels it on close.
#include <QObject>
#include <QString>

#include "jobs/JobRunner.h"
#include "penumbra/horizons/Horizon.h"
#include "penumbra/horizons/Tracker.h"

class QUndoStack;

namespace penumbra::ui {

class SurveySession;

class HorizonTracking : public QObject {
    Q_OBJECT
  public:
    // Finished tracks go on `undo` as one "Track horizon" entry each.
    explicit HorizonTracking(QUndoStack* undo, QObject* parent = nullptr);
    ~HorizonTracking() override;

    // Cancels and waits for a track of the old session: it neither finishes into the new one nor
    // outlives the old.
    void setSession(SurveySession* session);
    // Starts tracking horizon `index` from its seeds with its tracker parameters. False, with
    // `why` set, when it cannot: no such horizon, no seeds, a streamed survey (tracking reads
    // traces everywhere), or a track under way.
    bool start(int index, QString* why = nullptr);
    void cancel();
    void wait();
    // From start until finished or stopped has been emitted.
    bool running() const { return running_; }
    int trackedIndex() const { return running_ ? index_ : -1; }

    // An event's name in the workspace ("Peak", "Zero crossing − → +").
    static QString eventTitle(HorizonEvent event);
    // Why tracking stopped short ("" when the horizon covers the survey), with advice.
    static QString stopReason(const TrackStop& stop, const TrackerParams& params);

  signals:
    void progress(double fraction);
    // The track is on the undo stack; `summary` says how much was tracked and why it stopped.
    void finished(const QString& summary);
    // It failed or was cancelled ("cancelled"); the horizon is unchanged.
    void stopped(const QString& why);

  private:
    QUndoStack* undo_;
    SurveySession* session_ = nullptr;
    JobRunner job_;
    bool running_ = false;
    int index_ = -1;
    Horizon before_;
};

}  // namespace penumbra::ui
