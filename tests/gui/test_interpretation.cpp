// Horizon interpretation and projects, driven through the real widgets: a click in the inline
// view adds a seed, tracking grows the horizon, undo removes it; new project → edit → save →
// reopen shows the same state; a crash then recovery; a project locked elsewhere; a missing volume.
#include <QAbstractItemModelTester>
#include <QDoubleSpinBox>
#include <QListView>
#include <QSettings>
#include <QSignalSpy>
#include <QUndoStack>
#include <QtTest>

#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "QtTestSupport.h"
#include "docks/Docks.h"
#include "docks/HorizonsDock.h"
#include "docks/SliceDock.h"
#include "penumbra/core/AtomicFile.h"
#include "penumbra/project/Project.h"
#include "penumbra/project/ProjectLock.h"
#include "views/SliceView.h"
#include "views/View3D.h"
#include "workspace/MainWindow.h"

using namespace penumbra;
using namespace penumbra::ui;
namespace fs = std::filesystem;

namespace {

bool waitForTracking(HorizonsDock* dock, int timeoutMs = 60000) {
    QSignalSpy done(dock, &HorizonsDock::trackingFinished);
    if (!done.wait(timeoutMs)) return false;
    return done.first().first().toBool();
}

// Clicks (or drags) in a slice view at a fractional (column, row) of the slice.
void clickAt(SliceView* view, double column, double row, Qt::KeyboardModifiers modifiers = {}) {
    QTest::mouseClick(view, Qt::LeftButton, modifiers, view->positionOf(column, row).toPoint());
}

}  // namespace

class InterpretationTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        QCoreApplication::setOrganizationName(QStringLiteral("PenumbraTests"));
        QCoreApplication::setApplicationName(QStringLiteral("interpretation"));
        QSettings().clear();
        scratch_ = fs::absolute(test::qtScratchDir("interpretation"));
        spec_.shape = {48, 40, 64};
        spec_.seed = 7;
        dataset_ = test::makeSyntheticDataset(scratch_ / "synth", 48, 40, 64, 7);
    }

    void clickAddsASeedTrackingGrowsTheHorizonAndUndoRemovesIt() {
        MainWindow window(render::Backend::Cpu);
        window.setPromptHandler(
            [](MainWindow::Prompt, const QString&) { return QMessageBox::Discard; });
        window.resize(1200, 800);
        QVERIFY(window.openPath(QString::fromStdString(dataset_.string())));
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        SurveySession* session = window.session();
        HorizonsDock* dock = window.horizonsDock();
        QAbstractItemModelTester tester(dock->model(),
                                        QAbstractItemModelTester::FailureReportingMode::QtTest);
        SliceView* inlineView = window.sliceDock(SliceAxis::Inline)->view();

        // Picking on: a first horizon appears (one undoable step) and is active.
        window.actions().pickMode->trigger();
        QVERIFY(session->pickingEnabled());
        QCOMPARE(session->horizonCount(), 1);
        QCOMPARE(session->activeHorizon(), 0);
        QCOMPARE(dock->model()->rowCount(), 1);

        // A click one sample below the true peak of horizon 2 on crossline index 20: snapped.
        const SyntheticModel model(spec_);
        const TrueHorizon truth = model.trueHorizons()[1];
        const int il = session->index(SliceAxis::Inline);
        const double zTrue = truth.depth[static_cast<std::size_t>(il * 40 + 20)];
        clickAt(inlineView, 20.0, std::round(zTrue) + 1.0);
        const Horizon& picked = session->horizon(0);
        QCOMPARE(picked.seeds.size(), std::size_t{1});
        QCOMPARE(picked.grid.definedCount(), int64_t{1});
        QCOMPARE(picked.grid.cells[picked.grid.index(il, 20)], HorizonCell::Seed);
        const double zSnapped = session->horizonSample(0, il, 20);
        QVERIFY2(std::abs(zSnapped - zTrue) < 0.2,
                 qPrintable(QStringLiteral("snapped %1, truth %2").arg(zSnapped).arg(zTrue)));

        // Track: the horizon grows over the seed's fault block, on the true reflector.
        const int undoBeforeTrack = window.undoStack()->count();
        dock->track();
        QVERIFY(dock->tracking());
        QVERIFY(waitForTracking(dock));
        QCOMPARE(window.undoStack()->count(), undoBeforeTrack + 1);
        const Horizon& tracked = session->horizon(0);
        int64_t onTruth = 0, defined = 0;
        for (std::size_t t = 0; t < tracked.grid.z.size(); ++t) {
            const double z = session->horizonSample(0, int64_t(t) / 40, int64_t(t) % 40);
            if (!std::isfinite(z)) continue;
            ++defined;
            onTruth += std::isfinite(truth.depth[t]) && std::abs(z - truth.depth[t]) <= 1.0;
        }
        QVERIFY2(defined > 48 * 40 / 4, qPrintable(QString::number(defined)));
        QVERIFY(onTruth >= defined * 98 / 100);
        // The 3D view now has the horizon as a surface, and re-rendered.
        QCOMPARE(session->scene().surfaces.size(), std::size_t{1});
        QVERIFY(test::waitForFinalFrame(window.view3D(), 0));

        // Undo the track: only the seed is left; undo the pick: nothing; undo: no horizon.
        window.actions().undo->trigger();
        QCOMPARE(session->horizon(0).grid.definedCount(), int64_t{1});
        window.actions().undo->trigger();
        QCOMPARE(session->horizon(0).grid.definedCount(), int64_t{0});
        QVERIFY(session->horizon(0).seeds.empty());
        window.actions().undo->trigger();
        QCOMPARE(session->horizonCount(), 0);
        QCOMPARE(dock->model()->rowCount(), 0);
        // Redo all three: the tracked horizon is back exactly.
        for (int i = 0; i < 3; ++i) window.actions().redo->trigger();
        QCOMPARE(session->horizon(0).grid.definedCount(), defined);

        // A drag paints a line of picks (one per trace crossed), as one undo step; Ctrl+click
        // removes the nearest pick.
        window.actions().newHorizon->trigger();
        QCOMPARE(session->activeHorizon(), 1);
        const int steps = window.undoStack()->count();
        const double z5 = truth.depth[static_cast<std::size_t>(il * 40 + 5)];
        QTest::mousePress(inlineView, Qt::LeftButton, {},
                          inlineView->positionOf(5.0, z5).toPoint());
        for (int c = 6; c <= 15; ++c)
            QTest::mouseMove(
                inlineView,
                inlineView->positionOf(c, truth.depth[static_cast<std::size_t>(il * 40 + c)])
                    .toPoint());
        QTest::mouseRelease(inlineView, Qt::LeftButton, {},
                            inlineView->positionOf(15.0, z5).toPoint());
        QCOMPARE(window.undoStack()->count(), steps + 1);
        const std::size_t painted = session->horizon(1).seeds.size();
        QVERIFY2(painted >= 9, qPrintable(QString::number(painted)));
        const double z10 = session->horizonSample(1, il, 10);
        clickAt(inlineView, 10.0, z10, Qt::ControlModifier);
        QCOMPARE(session->horizon(1).seeds.size(), painted - 1);
        QVERIFY(!std::isfinite(session->horizonSample(1, il, 10)));
        // Both horizons are drawn; the base map shows the active one.
        QVERIFY(!window.baseMapDock()->view()->grab().isNull());
    }

    void newProjectEditSaveReopenShowsTheSameState() {
        const fs::path segy = test::qtDataDir() / "f3.sgy";
        PENUMBRA_QT_REQUIRE_DATA(segy);
        const fs::path manifest = scratch_ / "f3-project" / "f3.penumbra";
        Horizon savedHorizon;
        std::array<int, 3> savedSlices{};
        float savedAbsorption = 0, savedAzimuth = 0;
        {
            MainWindow window(render::Backend::Cpu);
            window.setPromptHandler([](MainWindow::Prompt, const QString& text) {
                qWarning("unexpected prompt: %s", qPrintable(text));
                return QMessageBox::Cancel;
            });
            window.resize(1200, 800);
            QVERIFY(window.newProjectFromSegy(QString::fromStdString(segy.string()),
                                              QString::fromStdString(manifest.string()), false));
            window.show();
            QVERIFY(QTest::qWaitForWindowExposed(&window));
            QVERIFY(fs::exists(manifest));
            QVERIFY(fs::exists(lockPath(manifest)));
            QCOMPARE(window.projectPath(), QString::fromStdString(manifest.string()));
            QVERIFY(!window.isProjectModified());
            SurveySession* session = window.session();
            QCOMPARE(session->survey().inlines.first, 111);

            // Pick a peak on the inline view and track it.
            window.actions().pickMode->trigger();
            SliceView* inlineView = window.sliceDock(SliceAxis::Inline)->view();
            const int il = session->index(SliceAxis::Inline),
                      xl = session->index(SliceAxis::Crossline);
            const auto event = snapToEvent(session->volume(), il, xl, 37.0, HorizonEvent::Peak, 10);
            QVERIFY(event);
            clickAt(inlineView, xl, event->z);
            QCOMPARE(session->horizon(0).seeds.size(), std::size_t{1});
            // This crop is decimated: neighbouring traces correlate at only ~0.5 on average
            // (docs/horizons.md), so the interpreter loosens the tracker in the dock.
            window.horizonsDock()
                ->findChild<QDoubleSpinBox*>(QStringLiteral("minCorrelation"))
                ->setValue(0.3);
            window.horizonsDock()
                ->findChild<QDoubleSpinBox*>(QStringLiteral("maxAmplitudeChange"))
                ->setValue(1.0);
            QCOMPARE(session->horizonEntry(0).tracker.minCorrelation, 0.3);
            window.horizonsDock()->track();
            QVERIFY(waitForTracking(window.horizonsDock()));
            QVERIFY2(session->horizon(0).grid.definedCount() > 414 / 4,
                     qPrintable(QString::number(session->horizon(0).grid.definedCount())));
            QVERIFY(window.isProjectModified());
            // Change the view and the rendering, hide a dock.
            session->setIndex(SliceAxis::Inline, 3);
            session->setIndex(SliceAxis::Time, 50);
            render::RenderParams p = session->renderParams();
            p.absorption = 1.75f;
            session->setRenderParams(p);
            render::Camera c = session->camera();
            c.orbit(33.0f, 5.0f);
            session->setCamera(c);
            window.baseMapDock()->hide();
            QVERIFY(window.saveProject());
            QVERIFY(!window.isProjectModified());
            QVERIFY(!hasRecovery(manifest));
            savedHorizon = session->horizon(0);
            savedSlices = {session->index(SliceAxis::Inline), session->index(SliceAxis::Crossline),
                           session->index(SliceAxis::Time)};
            savedAbsorption = session->renderParams().absorption;
            savedAzimuth = session->camera().azimuthDegrees;
            QVERIFY(window.close());  // saved: no question
        }
        QVERIFY(!fs::exists(lockPath(manifest)));
        MainWindow window(render::Backend::Cpu);
        window.setPromptHandler([](MainWindow::Prompt, const QString& text) {
            qWarning("unexpected prompt: %s", qPrintable(text));
            return QMessageBox::Cancel;
        });
        QVERIFY(window.openProject(QString::fromStdString(manifest.string())));
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        SurveySession* session = window.session();
        QCOMPARE(session->horizonCount(), 1);
        QVERIFY(session->horizon(0) == savedHorizon);
        QCOMPARE(session->index(SliceAxis::Inline), savedSlices[0]);
        QCOMPARE(session->index(SliceAxis::Crossline), savedSlices[1]);
        QCOMPARE(session->index(SliceAxis::Time), savedSlices[2]);
        QCOMPARE(session->renderParams().absorption, savedAbsorption);
        QCOMPARE(session->camera().azimuthDegrees, savedAzimuth);
        QVERIFY(window.baseMapDock()->isHidden());
        QVERIFY(!window.isProjectModified());
        QVERIFY(window.close());
    }

    void crashThenRecover() {
        const fs::path manifest = scratch_ / "crash" / "synth.penumbra";
        int64_t picked = 0;
        {
            auto window = std::make_unique<MainWindow>(render::Backend::Cpu);
            window->setPromptHandler(
                [](MainWindow::Prompt, const QString&) { return QMessageBox::Discard; });
            QVERIFY(window->openPath(QString::fromStdString(dataset_.string())));
            QVERIFY(window->saveProjectAs(QString::fromStdString(manifest.string())));
            // Work that is not saved, autosaved by the timer's slot.
            SurveySession* session = window->session();
            session->insertHorizon(session->newHorizonEntry(QStringLiteral("Unsaved")));
            Horizon h = session->horizon(0);
            h.grid.set(3, 4, 100.0f, HorizonCell::Seed);
            h.seeds.push_back({session->survey().inlines.lineAt(3),
                               session->survey().crosslines.lineAt(4), 100.0});
            session->setHorizon(0, h);
            picked = session->horizon(0).grid.definedCount();
            QVERIFY(window->isProjectModified());
            window->autosaveNow();
            QVERIFY(hasRecovery(manifest));
            // The crash: no close, no save; the dead process's lock stays behind.
            window.reset();
            LockOwner dead = currentProcessOwner();
            dead.pid = 4194303;  // above any PID the kernel hands out by default: not running
            writeFileAtomically(lockPath(manifest), nlohmann::json{{"host", dead.host},
                                                                   {"user", dead.user},
                                                                   {"pid", dead.pid},
                                                                   {"process_start", 0},
                                                                   {"since", dead.since}}
                                                        .dump());
        }
        QVERIFY(readProjectLock(manifest)->stale);
        MainWindow window(render::Backend::Cpu);
        QStringList asked;
        window.setPromptHandler([&](MainWindow::Prompt prompt, const QString& text) {
            asked << text;
            return prompt == MainWindow::Prompt::Recover ? QMessageBox::Yes : QMessageBox::Discard;
        });
        QVERIFY(window.openProject(QString::fromStdString(manifest.string())));
        QCOMPARE(asked.size(), 1);  // the recovery question only (the stale lock is taken over)
        QVERIFY(asked[0].contains(QStringLiteral("Recover")));
        QVERIFY(!window.isReadOnly());
        QCOMPARE(window.session()->horizonCount(), 1);
        QCOMPARE(window.session()->horizon(0).grid.definedCount(), picked);
        QVERIFY(window.isProjectModified());  // recovered, not saved yet
        QCOMPARE(readProjectLock(manifest)->pid,
                 static_cast<int64_t>(QCoreApplication::applicationPid()));
        QVERIFY(window.saveProject());
        QVERIFY(!hasRecovery(manifest));
        QCOMPARE(loadProject(manifest).state.horizons.size(), std::size_t{1});
        QVERIFY(window.close());
    }

    void projectOpenElsewhereOpensReadOnly() {
        const fs::path manifest = scratch_ / "locked" / "synth.penumbra";
        {
            MainWindow first(render::Backend::Cpu);
            QVERIFY(first.openPath(QString::fromStdString(dataset_.string())));
            QVERIFY(first.saveProjectAs(QString::fromStdString(manifest.string())));
            first.setPromptHandler(
                [](MainWindow::Prompt, const QString&) { return QMessageBox::Discard; });
            QVERIFY(first.close());
        }
        // Held by another process: a child that takes the lock and waits until told to go.
        int ready[2], go[2];
        QVERIFY(::pipe(ready) == 0 && ::pipe(go) == 0);
        const pid_t other = ::fork();
        if (other == 0) {
            ProjectLock lock;
            const char took = ProjectLock::acquire(manifest, lock) ? 'n' : 'y';
            ::write(ready[1], &took, 1);
            char c;
            ::read(go[0], &c, 1);
            ::_exit(0);
        }
        char took = 'n';
        QCOMPARE(::read(ready[0], &took, 1), ssize_t{1});
        QCOMPARE(took, 'y');
        MainWindow window(render::Backend::Cpu);
        QStringList asked;
        window.setPromptHandler([&](MainWindow::Prompt prompt, const QString& text) {
            asked << text;
            return prompt == MainWindow::Prompt::LockedElsewhere ? QMessageBox::Open
                                                                 : QMessageBox::Discard;
        });
        QVERIFY(window.openProject(QString::fromStdString(manifest.string())));
        QCOMPARE(asked.size(), 1);
        QVERIFY2(asked[0].contains(QStringLiteral("(process %1)").arg(other)),
                 qPrintable(asked[0]));
        QVERIFY(window.isReadOnly());
        QVERIFY(!window.actions().save->isEnabled());
        QVERIFY(window.windowTitle().contains(QStringLiteral("read-only")));
        QCOMPARE(readProjectLock(manifest)->pid, int64_t{other});  // the other's lock is untouched
        QVERIFY(window.close());
        QCOMPARE(readProjectLock(manifest)->pid, int64_t{other});
        QVERIFY(!readProjectLock(manifest)->stale);
        ::write(go[1], "x", 1);
        ::waitpid(other, nullptr, 0);
        for (int fd : {ready[0], ready[1], go[0], go[1]}) ::close(fd);
    }

    void missingVolumeCanBeLocated() {
        const fs::path manifest = scratch_ / "moved" / "synth.penumbra";
        const fs::path copy = scratch_ / "moved-data";
        fs::create_directories(copy);
        fs::copy(dataset_, copy / "synth", fs::copy_options::recursive);
        {
            MainWindow first(render::Backend::Cpu);
            QVERIFY(first.openPath(QString::fromStdString((copy / "synth").string())));
            QVERIFY(first.saveProjectAs(QString::fromStdString(manifest.string())));
            QVERIFY(first.close());
        }
        fs::rename(copy / "synth", copy / "renamed");
        MainWindow window(render::Backend::Cpu);
        QStringList asked;
        window.setPromptHandler([&](MainWindow::Prompt prompt, const QString& text) {
            asked << text;
            return prompt == MainWindow::Prompt::MissingVolume ? QMessageBox::Yes
                                                               : QMessageBox::Discard;
        });
        QString missing;
        window.setLocateVolumeHandler([&](const QString& path) {
            missing = path;
            return QString::fromStdString((copy / "renamed" / "volume.pvol").string());
        });
        QVERIFY(window.openProject(QString::fromStdString(manifest.string())));
        QVERIFY2(missing.endsWith(QStringLiteral("synth/volume.pvol")), qPrintable(missing));
        QVERIFY2(asked.size() == 1 && asked[0].contains(QStringLiteral("volume file not found")),
                 qPrintable(asked.join(QStringLiteral(" | "))));
        QVERIFY(window.isProjectModified());  // the new location is a change to save
        QVERIFY(window.saveProject());
        QVERIFY(window.close());
        MainWindow again(render::Backend::Cpu);
        again.setPromptHandler([](MainWindow::Prompt, const QString& text) {
            qWarning("unexpected prompt: %s", qPrintable(text));
            return QMessageBox::Cancel;
        });
        QVERIFY(again.openProject(QString::fromStdString(manifest.string())));
        QVERIFY(again.close());
    }

  private:
    fs::path scratch_, dataset_;
    SyntheticSpec spec_;
};

QTEST_MAIN(InterpretationTest)
#include "test_interpretation.moc"
