#pragma once

// The one way the workspace runs background work (imports, horizon tracking, 3D frames): one
// worker thread per runner, one job at a time. A job's work gets a progress callback
// (core/Progress.h) that returns false once the job is cancelled, and the runner's cancel flag
// for code that polls one (the renderers); what the work returns is run on the GUI thread, as is
// any error. start() queues a job behind the running one; replace() cancels the running one and
// drops any queued one first (a newer 3D frame makes an older one stale). Destroying the runner
// cancels, waits for the work to stop, and delivers nothing more.
#include <QObject>
#include <QString>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

#include "penumbra/core/Progress.h"

namespace penumbra::ui {

class JobRunner : public QObject {
    Q_OBJECT
  public:
    // Runs on the worker thread; returns what to do on the GUI thread when it succeeded (may be
    // empty). Throws penumbra::Cancelled when cancelled, anything else on failure.
    using Work = std::function<std::function<void()>(const ProgressCallback& progress)>;

    explicit JobRunner(QObject* parent = nullptr);
    ~JobRunner() override;

    void start(Work work);
    void replace(Work work);
    // Drops the queued jobs for `work`, but lets the running one finish and deliver.
    void replaceQueued(Work work);
    // Cancels the running job and drops the queued ones.
    void cancel();
    // Waits until no job runs or is queued (GUI thread: results then arrive with the next events).
    void wait();
    // From start() until the last result (or error) has been delivered on the GUI thread.
    bool busy() const { return busy_.load(); }
    // The flag cancel() raises for the running job, for work that polls a flag (Renderer).
    const std::atomic<bool>* cancelFlag() const { return &cancel_; }

  signals:
    void progress(double fraction);  // throttled to steps of 1 %
    void failed(const QString& message);
    void cancelled();
    void idle();  // the last queued job is done and delivered, whichever way

  private:
    void run();

    std::mutex mutex_;
    std::condition_variable wake_, done_;
    std::deque<Work> queue_;
    std::atomic<bool> cancel_{false}, busy_{false};
    bool stopping_ = false, working_ = false;
    std::thread worker_;
};

}  // namespace penumbra::ui
