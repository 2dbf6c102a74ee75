#include "jobs/JobRunner.h"

#include <QMetaObject>

#include <exception>

#include "penumbra/core/Error.h"

namespace penumbra::ui {

JobRunner::JobRunner(QObject* parent) : QObject(parent) {
    worker_ = std::thread([this] { run(); });
}

JobRunner::~JobRunner() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
        queue_.clear();
        cancel_ = true;
    }
    wake_.notify_all();
    worker_.join();
}

void JobRunner::start(Work work) {
    {
        std::lock_guard lock(mutex_);
        queue_.push_back(std::move(work));
        busy_ = true;
    }
    wake_.notify_all();
}

void JobRunner::replace(Work work) {
    {
        std::lock_guard lock(mutex_);
        queue_.clear();
        queue_.push_back(std::move(work));
        cancel_ = true;  // the running job is stale; the next one starts with the flag cleared
        busy_ = true;
    }
    wake_.notify_all();
}

void JobRunner::replaceQueued(Work work) {
    {
        std::lock_guard lock(mutex_);
        queue_.clear();
        queue_.push_back(std::move(work));
        busy_ = true;
    }
    wake_.notify_all();
}

void JobRunner::cancel() {
    bool droppedUnstarted = false;
    {
        std::lock_guard lock(mutex_);
        // The worker takes a job under the lock: with none working, what is queued never began.
        droppedUnstarted = !queue_.empty() && !working_;
        queue_.clear();
        cancel_ = true;
    }
    // A job dropped before it began would otherwise never say so, nor end busy().
    if (droppedUnstarted)
        QMetaObject::invokeMethod(
            this,
            [this] {
                emit cancelled();
                {
                    std::lock_guard lock(mutex_);
                    if (!queue_.empty() || working_) return;
                    busy_ = false;
                }
                emit idle();
            },
            Qt::QueuedConnection);
}

void JobRunner::wait() {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return queue_.empty() && !working_; });
}

void JobRunner::run() {
    for (;;) {
        Work work;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
            if (stopping_) return;
            work = std::move(queue_.front());
            queue_.pop_front();
            cancel_ = false;
            working_ = true;
        }
        double reported = -1.0;
        const ProgressCallback progress = [this, &reported](double f) {
            if (f - reported >= 0.01 || f >= 1.0) {
                reported = f;
                QMetaObject::invokeMethod(
                    this, [this, f] { emit this->progress(f); }, Qt::QueuedConnection);
            }
            return !cancel_.load();
        };
        std::function<void()> deliver;
        QString failure;
        bool wasCancelled = false;
        try {
            deliver = work(progress);
            wasCancelled = cancel_.load() && !deliver;
        } catch (const Cancelled&) {
            wasCancelled = true;
        } catch (const std::exception& e) {
            failure = QString::fromLocal8Bit(e.what());
            if (failure.isEmpty()) failure = QStringLiteral("unknown error");
        }
        bool last = false;
        {
            std::lock_guard lock(mutex_);
            working_ = false;
            last = queue_.empty();
        }
        done_.notify_all();
        // Queued to this object: dropped by Qt if the runner is destroyed before they run.
        QMetaObject::invokeMethod(
            this,
            [this, deliver = std::move(deliver), failure, wasCancelled, last] {
                if (!failure.isEmpty())
                    emit failed(failure);
                else if (wasCancelled)
                    emit cancelled();
                else if (deliver)
                    deliver();
                if (!last) return;
                {
                    // Busy until the last result is delivered, unless a job came meanwhile.
                    std::lock_guard lock(mutex_);
                    if (!queue_.empty() || working_) return;
                    busy_ = false;
                }
                emit idle();
            },
            Qt::QueuedConnection);
    }
}

}  // namespace penumbra::ui
