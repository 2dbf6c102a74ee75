// The job runner that imports, tracking and the 3D frames share: results and errors arrive on the
// GUI thread, a cancelled job ends as cancelled, replace() makes the running job stale, and
// destroying the runner with a job running stops it and delivers nothing. The jobs here signal
// through promises when they have started, so nothing depends on timing.
#include <QSignalSpy>
#include <QThread>
#include <QtTest>

#include <future>

#include "jobs/JobRunner.h"
#include "penumbra/core/Error.h"

using namespace penumbra;
using namespace penumbra::ui;

namespace {

// Work that reports progress until it is cancelled (or `limit` steps), telling `started` first.
JobRunner::Work spinUntilCancelled(std::promise<void>& started, std::atomic<bool>* delivered,
                                   long limit = 1L << 40) {
    return [&started, delivered, limit](const ProgressCallback& progress) -> std::function<void()> {
        started.set_value();
        for (long i = 0; i < limit; ++i)
            if (!progress(0.5)) throw Cancelled();
        return [delivered] { *delivered = true; };
    };
}

}  // namespace

class JobsTest : public QObject {
    Q_OBJECT
  private slots:
    void resultsArriveOnTheGuiThread() {
        JobRunner jobs;
        QSignalSpy idle(&jobs, &JobRunner::idle);
        QSignalSpy progress(&jobs, &JobRunner::progress);
        QThread* deliveredOn = nullptr;
        QThread* workedOn = nullptr;
        jobs.start([&](const ProgressCallback& report) -> std::function<void()> {
            workedOn = QThread::currentThread();
            for (int i = 0; i <= 10; ++i) report(i / 10.0);
            return [&] { deliveredOn = QThread::currentThread(); };
        });
        QVERIFY(idle.wait(10000));
        QCOMPARE(deliveredOn, QThread::currentThread());
        QVERIFY(workedOn != QThread::currentThread());
        QCOMPARE(progress.count(), 11);
        QCOMPARE(progress.last().at(0).toDouble(), 1.0);
        QVERIFY(!jobs.busy());
    }

    void anErrorIsDeliveredAsAMessage() {
        JobRunner jobs;
        QSignalSpy failed(&jobs, &JobRunner::failed);
        QSignalSpy idle(&jobs, &JobRunner::idle);
        jobs.start([](const ProgressCallback&) -> std::function<void()> {
            throw Error("/data/f3.sgy", "read failed (file truncated?)");
        });
        QVERIFY(idle.wait(10000));
        QCOMPARE(failed.count(), 1);
        QCOMPARE(failed.first().at(0).toString(),
                 QStringLiteral("/data/f3.sgy: read failed (file truncated?)"));
        // The runner goes on with the next job.
        bool ran = false;
        jobs.start(
            [&](const ProgressCallback&) -> std::function<void()> { return [&] { ran = true; }; });
        QVERIFY(idle.wait(10000));
        QVERIFY(ran);
    }

    void cancelStopsTheRunningJob() {
        JobRunner jobs;
        QSignalSpy cancelled(&jobs, &JobRunner::cancelled);
        QSignalSpy idle(&jobs, &JobRunner::idle);
        std::promise<void> started;
        std::atomic<bool> delivered{false};
        jobs.start(spinUntilCancelled(started, &delivered));
        started.get_future().wait();  // it is running now
        QVERIFY(jobs.busy());
        jobs.cancel();
        QVERIFY(idle.wait(10000));
        QCOMPARE(cancelled.count(), 1);
        QVERIFY(!delivered);
    }

    // A job cancelled right after it was started, whether or not the worker took it yet, ends
    // with cancelled (or its result) and idle, never busy for ever (a job dropped before it began
    // used to say nothing).
    void cancellingAJustStartedJobAlwaysEnds() {
        JobRunner jobs;
        QSignalSpy cancelled(&jobs, &JobRunner::cancelled);
        QSignalSpy idle(&jobs, &JobRunner::idle);
        int delivered = 0;
        for (int round = 1; round <= 300; ++round) {
            jobs.start([&](const ProgressCallback&) -> std::function<void()> {
                return [&] { ++delivered; };
            });
            jobs.cancel();
            QVERIFY2(QTest::qWaitFor([&] { return !jobs.busy(); }, 5000),
                     qPrintable(QStringLiteral("busy after round %1").arg(round)));
            QCOMPARE(idle.count(), round);
            QCOMPARE(cancelled.count() + delivered, round);
        }
    }

    void replaceMakesTheRunningJobStale() {
        JobRunner jobs;
        QSignalSpy cancelled(&jobs, &JobRunner::cancelled);
        QSignalSpy idle(&jobs, &JobRunner::idle);
        std::promise<void> started;
        std::atomic<bool> first{false};
        jobs.start(spinUntilCancelled(started, &first));
        started.get_future().wait();
        bool second = false;
        jobs.replace([&](const ProgressCallback&) -> std::function<void()> {
            return [&] { second = true; };
        });
        QVERIFY(idle.wait(10000));
        QCOMPARE(cancelled.count(), 1);
        QVERIFY(!first);
        QVERIFY(second);
    }

    // replaceQueued() drops what is queued but lets the running job finish and deliver.
    void replaceQueuedLetsTheRunningJobFinish() {
        JobRunner jobs;
        QSignalSpy cancelled(&jobs, &JobRunner::cancelled);
        QSignalSpy idle(&jobs, &JobRunner::idle);
        std::promise<void> started;
        std::atomic<bool> first{false};
        jobs.start(spinUntilCancelled(started, &first, 1L << 16));
        started.get_future().wait();
        bool dropped = false, last = false;
        jobs.replaceQueued([&](const ProgressCallback&) -> std::function<void()> {
            return [&] { dropped = true; };
        });
        jobs.replaceQueued(
            [&](const ProgressCallback&) -> std::function<void()> { return [&] { last = true; }; });
        QVERIFY(idle.wait(10000));
        QCOMPARE(cancelled.count(), 0);
        QVERIFY(first);
        QVERIFY(!dropped);
        QVERIFY(last);
    }

    // Quitting with a job running: the runner's destruction cancels it and waits for it, and what
    // the job would have delivered never arrives.
    void destroyingTheRunnerStopsItsJob() {
        std::promise<void> started;
        std::atomic<bool> delivered{false};
        std::atomic<bool> workEnded{false};
        {
            JobRunner jobs;
            jobs.start([&](const ProgressCallback& progress) -> std::function<void()> {
                started.set_value();
                while (progress(0.5)) {
                }
                workEnded = true;
                return [&] { delivered = true; };
            });
            started.get_future().wait();
        }                    // destroyed here, mid-job
        QVERIFY(workEnded);  // the destructor waited for the work to stop
        QCoreApplication::processEvents();
        QCoreApplication::sendPostedEvents();
        QVERIFY(!delivered);
    }
};

QTEST_GUILESS_MAIN(JobsTest)
#include "test_jobs.moc"
