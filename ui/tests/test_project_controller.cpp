// The project lifecycle without a window: ProjectController against a fake workspace that records
// what it is asked and answers as the test says. Open, save, Save As, reopen; a lock held by
// another process; recovery after a crash; the question about unsaved changes; and autosave
// timing on a fake clock.
#include <QtTest>

#include <sys/wait.h>
#include <unistd.h>

#include <deque>
#include <fstream>
#include <iterator>

#include "QtTestSupport.h"
#include "models/ProjectController.h"
#include "penumbra/seismic/Dataset.h"

using namespace penumbra;
using namespace penumbra::ui;
namespace fs = std::filesystem;

namespace {

std::string readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class FakeWorkspace final : public ProjectWorkspace {
  public:
    SurveySession* session() const override { return session_.get(); }
    void openSession(std::unique_ptr<SurveySession> session) override {
        session_ = std::move(session);
    }
    QByteArray layoutGeometry() const override { return "geometry"; }
    QByteArray layoutState() const override { return "state"; }
    void restoreLayout(const QByteArray&, const QByteArray&) override { ++layoutsRestored; }
    ProjectAnswer ask(ProjectPrompt prompt, const QString&,
                      const std::vector<ProjectAnswer>& offered) override {
        asked.push_back(prompt);
        if (answers.empty()) return offered.front();
        const ProjectAnswer a = answers.front();
        answers.pop_front();
        return a;
    }
    void showError(const QString& title, const QString& text) override {
        errors << title + QStringLiteral(": ") + text;
    }
    QString locateVolume(const QString&) override { return located; }
    QString chooseProjectFile() override { return chosenFile; }
    void showStatus(const QString&, int) override {}

    std::unique_ptr<SurveySession> session_;
    std::vector<ProjectPrompt> asked;
    std::deque<ProjectAnswer> answers;
    QStringList errors;
    QString located, chosenFile;
    int layoutsRestored = 0;
};

// A child process holding a project's lock until the test lets it go.
struct OtherProcessHolding {
    explicit OtherProcessHolding(const fs::path& manifest) {
        int ready[2];
        QVERIFY(::pipe(ready) == 0 && ::pipe(go) == 0);
        pid = ::fork();
        if (pid == 0) {
            ProjectLock lock;
            const char took = ProjectLock::acquire(manifest, lock) ? 'n' : 'y';
            ::write(ready[1], &took, 1);
            char c;
            ::read(go[0], &c, 1);
            ::_exit(0);
        }
        char took = 'n';
        ::read(ready[0], &took, 1);
        held = took == 'y';
        ::close(ready[0]);
        ::close(ready[1]);
    }
    ~OtherProcessHolding() {
        ::write(go[1], "x", 1);
        ::waitpid(pid, nullptr, 0);
        ::close(go[0]);
        ::close(go[1]);
    }
    int go[2] = {-1, -1};
    pid_t pid = -1;
    bool held = false;
};

void changeTheTransferFunction(SurveySession& session, float opacity) {
    TransferFunction tf = session.transferFunction();
    tf.opacity.front().opacity = opacity;
    session.setTransferFunction(tf);
}

}  // namespace

class ProjectControllerTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        scratch_ = test::qtScratchDir("project-controller");
        dataset_ = test::makeSyntheticDataset(scratch_ / "synth", 24, 20, 40);
    }

    void openSaveAsAndReopen() {
        const fs::path manifest = scratch_ / "p1" / "a.penumbra";
        {
            FakeWorkspace workspace;
            ProjectController controller(workspace);
            QSignalSpy changed(&controller, &ProjectController::projectChanged);
            QVERIFY(controller.openDataset(dataset_));
            QVERIFY(workspace.session());
            QVERIFY(controller.manifest().empty());
            QVERIFY(!controller.modified());
            changeTheTransferFunction(*workspace.session(), 0.625f);
            QVERIFY(controller.modified());
            QVERIFY(controller.saveAs(manifest));
            QCOMPARE(controller.manifest(), manifest);
            QVERIFY(!controller.modified());
            QVERIFY(changed.count() >= 2);
            QVERIFY(workspace.errors.isEmpty());
            controller.close();
        }
        FakeWorkspace workspace;
        ProjectController controller(workspace);
        QVERIFY(controller.openProject(manifest));
        QCOMPARE(workspace.session()->transferFunction().opacity.front().opacity, 0.625f);
        QVERIFY(!controller.modified());
        QCOMPARE(workspace.layoutsRestored, 1);
        QVERIFY(workspace.asked.empty());
    }

    void lockHeldElsewhereOpensReadOnly() {
        const fs::path manifest = scratch_ / "p2" / "b.penumbra";
        {
            FakeWorkspace workspace;
            ProjectController controller(workspace);
            QVERIFY(controller.openDataset(dataset_));
            QVERIFY(controller.saveAs(manifest));
            controller.close();
        }
        OtherProcessHolding other(manifest);
        QVERIFY(other.held);
        FakeWorkspace workspace;
        ProjectController controller(workspace);
        workspace.answers = {ProjectAnswer::Cancel};
        QVERIFY(!controller.openProject(manifest));  // declined
        QVERIFY(!workspace.session());
        workspace.answers = {ProjectAnswer::Open};
        QVERIFY(controller.openProject(manifest));
        QCOMPARE(workspace.asked.back(), ProjectPrompt::LockedElsewhere);
        QVERIFY(controller.readOnly());
        changeTheTransferFunction(*workspace.session(), 0.5f);
        QVERIFY(!controller.autosaveNow());  // a read-only project writes nothing
        QVERIFY(!hasRecovery(manifest));
        QVERIFY(!controller.save());  // Save asks where (Save As), and "" is a cancel
        QVERIFY(!readProjectLock(manifest)->stale);
        QCOMPARE(readProjectLock(manifest)->pid, int64_t{other.pid});
        // Save As elsewhere works and takes that file's lock.
        QVERIFY(controller.saveAs(scratch_ / "p2" / "copy.penumbra"));
        QVERIFY(!controller.readOnly());
        QCOMPARE(readProjectLock(scratch_ / "p2" / "copy.penumbra")->pid,
                 int64_t{QCoreApplication::applicationPid()});
        controller.close();
    }

    void unsavedWorkIsRecoveredAfterACrash() {
        const fs::path manifest = scratch_ / "p3" / "c.penumbra";
        crashWithUnsavedWork(manifest, 0.375f);
        if (QTest::currentTestFailed()) return;
        FakeWorkspace workspace;
        ProjectController controller(workspace);
        workspace.answers = {ProjectAnswer::Yes};
        QVERIFY(controller.openProject(manifest));
        QCOMPARE(workspace.asked, std::vector<ProjectPrompt>{ProjectPrompt::Recover});
        QCOMPARE(workspace.session()->transferFunction().opacity.front().opacity, 0.375f);
        QVERIFY(controller.modified());  // recovered, not saved
        // Closing asks; Discard keeps the file as saved and drops the recovery file.
        workspace.answers = {ProjectAnswer::Cancel};
        QVERIFY(!controller.maybeSave());
        QVERIFY(hasRecovery(manifest));
        workspace.answers = {ProjectAnswer::Discard};
        QVERIFY(controller.maybeSave());
        QVERIFY(!hasRecovery(manifest));
        QVERIFY(loadProject(manifest).state.transferFunctions.front().opacity.front().opacity !=
                0.375f);
        controller.close();
    }

    // Issue "Daily-use defects" 3.1: only Discard removes a crashed session's recovery file. Kept
    // for later, it outlives an autosave, a save and the close of the project it belongs to.
    void recoveryKeptForLaterIsNeitherOverwrittenNorRemoved() {
        const fs::path manifest = scratch_ / "p3b" / "k.penumbra";
        crashWithUnsavedWork(manifest, 0.375f);
        if (QTest::currentTestFailed()) return;
        const std::string crashed = readFile(recoveryPath(manifest));
        FakeWorkspace workspace;
        ProjectController controller(workspace);
        workspace.answers = {ProjectAnswer::Later};
        QVERIFY(controller.openProject(manifest));
        QCOMPARE(workspace.asked, std::vector<ProjectPrompt>{ProjectPrompt::Recover});
        QVERIFY(workspace.session()->transferFunction().opacity.front().opacity != 0.375f);
        changeTheTransferFunction(*workspace.session(), 0.125f);
        QVERIFY(!controller.autosaveNow());
        workspace.answers = {ProjectAnswer::Save};
        QVERIFY(controller.maybeSave());
        controller.close();
        QCOMPARE(readFile(recoveryPath(manifest)), crashed);
        // The next session can still recover it.
        FakeWorkspace next;
        ProjectController again(next);
        next.answers = {ProjectAnswer::Yes};
        QVERIFY(again.openProject(manifest));
        QCOMPARE(next.session()->transferFunction().opacity.front().opacity, 0.375f);
        again.close();
    }

    // Autosave is due once the interval has passed since the last load, save or autosave, and
    // only when something changed; the clock is the test's.
    void autosaveFollowsItsClock() {
        const fs::path manifest = scratch_ / "p4" / "d.penumbra";
        auto now = std::chrono::steady_clock::time_point{};
        FakeWorkspace workspace;
        ProjectController controller(workspace);
        controller.setClock([&] { return now; });
        controller.setAutosaveInterval(std::chrono::minutes(5));
        QVERIFY(controller.openDataset(dataset_));
        QVERIFY(controller.saveAs(manifest));  // the clock starts here
        changeTheTransferFunction(*workspace.session(), 0.25f);
        now += std::chrono::minutes(4);
        controller.tick();
        QVERIFY(!hasRecovery(manifest));
        now += std::chrono::minutes(1);
        controller.tick();
        QVERIFY(hasRecovery(manifest));
        // A save restarts the clock and removes the recovery file; unchanged work is not written.
        QVERIFY(controller.save());
        QVERIFY(!hasRecovery(manifest));
        now += std::chrono::minutes(10);
        controller.tick();
        QVERIFY(!hasRecovery(manifest));
        controller.close();
    }

    void aMissingVolumeCanBeLocated() {
        const fs::path manifest = scratch_ / "p5" / "e.penumbra";
        const fs::path moved = scratch_ / "p5-data";
        fs::create_directories(moved);
        fs::copy(dataset_, moved / "synth", fs::copy_options::recursive);
        {
            FakeWorkspace workspace;
            ProjectController controller(workspace);
            QVERIFY(controller.openDataset(moved / "synth"));
            QVERIFY(controller.saveAs(manifest));
            controller.close();
        }
        fs::rename(moved / "synth", moved / "renamed");
        FakeWorkspace workspace;
        ProjectController controller(workspace);
        workspace.answers = {ProjectAnswer::Cancel};
        QVERIFY(!controller.openProject(manifest));
        QCOMPARE(workspace.asked.back(), ProjectPrompt::MissingVolume);
        workspace.answers = {ProjectAnswer::Yes};
        workspace.located = QString::fromStdString((moved / "renamed" / "volume.pvol").string());
        QVERIFY(controller.openProject(manifest));
        QVERIFY(controller.modified());  // the new location is a change to save
        controller.close();
    }

  private:
    // A project saved from the dataset, then changed (first opacity `opacity`) and autosaved, and
    // the session gone without close or save, as in a crash: the recovery file holds the change.
    void crashWithUnsavedWork(const fs::path& manifest, float opacity) {
        FakeWorkspace workspace;
        auto controller = std::make_unique<ProjectController>(workspace);
        QVERIFY(controller->openDataset(dataset_));
        QVERIFY(controller->saveAs(manifest));
        changeTheTransferFunction(*workspace.session(), opacity);
        QVERIFY(controller->autosaveNow());
        QVERIFY(hasRecovery(manifest));
    }

    fs::path scratch_, dataset_;
};

QTEST_GUILESS_MAIN(ProjectControllerTest)
#include "test_project_controller.moc"
