// `penumbra render --project` draws the project's saved 3D view exactly as the workspace shows
// it (issue "A suite module a host application can embed", part 1): both render what the one
// scene builder makes of the project's view state. Each row edits a project's view in the
// workspace (what a user would: Z scale, slices, camera, colouring, shading), saves it, waits for
// the final frame, and compares it with the command line's image of the saved project, pixel for
// pixel on the CPU renderer.
#include <QImage>
#include <QProcess>
#include <QtTest>

#include <memory>
#include <set>

#include "QtTestSupport.h"
#include "WorkspaceTestSupport.h"
#include "penumbra/ui/SurveySession.h"
#include "views/View3D.h"
#include "workspace/MainWindow.h"

using namespace penumbra;
using namespace penumbra::ui;
namespace fs = std::filesystem;

namespace {

// Runs penumbra-cli; its output when it fails.
QString runCli(const QStringList& arguments) {
    QProcess process;
    process.start(QStringLiteral(PENUMBRA_CLI_PATH), arguments);
    if (!process.waitForFinished(120000)) return QStringLiteral("did not finish");
    if (process.exitStatus() != QProcess::NormalExit || process.exitCode() != 0)
        return QString::fromLocal8Bit(process.readAllStandardError());
    return {};
}

enum Edit { None = 0, ZScale = 1, Slices = 2, Orbit = 4, Amplitude = 8, NoPlanes = 16, Ea = 32 };

}  // namespace

class RenderProjectTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() { test::startWorkspaceTests(QStringLiteral("gui_render_project")); }

    void projectRendersAsTheWorkspaceShowsIt_data() {
        QTest::addColumn<int>("edits");
        QTest::newRow("as created") << int(None);
        QTest::newRow("Z scale 0.4 (step scaled), slices moved, orbited")
            << int(ZScale | Slices | Orbit);
        QTest::newRow("horizons by amplitude, no planes, EA") << int(Amplitude | NoPlanes | Ea);
    }

    void projectRendersAsTheWorkspaceShowsIt() {
        QFETCH(int, edits);
        const fs::path dir = test::qtScratchDir(QTest::currentDataTag());
        const fs::path dataset = test::makeSyntheticDataset(dir / "dataset", 40, 36, 56);
        const QString manifest = QString::fromStdString((dir / "project/p.penumbra").string());
        QString failure =
            runCli({QStringLiteral("new-project"), QStringLiteral("--volume"),
                    QString::fromStdString(dataset.string()), QStringLiteral("--horizon"),
                    QString::fromStdString((dataset / "horizon_1.txt").string()),
                    QStringLiteral("--horizon"),
                    QString::fromStdString((dataset / "horizon_2.txt").string()),
                    QStringLiteral("--out"), manifest});
        QVERIFY2(failure.isEmpty(), qPrintable(failure));

        QImage shown;
        {
            auto window = std::make_unique<MainWindow>(render::Backend::Cpu);
            window->setPromptHandler(
                [](MainWindow::Prompt, const QString&) { return QMessageBox::Discard; });
            window->resize(1200, 820);
            QVERIFY(window->openPath(manifest));
            window->show();
            QVERIFY(QTest::qWaitForWindowExposed(window.get()));
            SurveySession* session = window->session();
            QVERIFY(session);
            if (edits & ZScale) session->setVerticalScale(0.4);
            if (edits & Slices) {
                session->setIndex(SliceAxis::Inline, 9);
                session->setIndex(SliceAxis::Crossline, 27);
                session->setIndex(SliceAxis::Time, 40);
            }
            if (edits & Orbit) {
                render::Camera camera = session->camera();
                camera.orbit(-47.0f, 11.5f);
                camera.zoom(1.3f);
                session->setCamera(camera);
            }
            if (edits & Amplitude)
                session->setHorizonColouring(SurveySession::HorizonColouring::Amplitude);
            if (edits & NoPlanes) session->setSlicePlanesShown(false);
            if (edits & Ea) {
                render::RenderParams params = session->renderParams();
                params.shading = render::Shading::EmissionAbsorption;
                session->setRenderParams(params);
            }
            QVERIFY(window->saveProject());
            View3D* view = window->view3D();
            const uint64_t before = view->framesShown();
            view->requestRender();
            QVERIFY(test::waitForFinalFrame(view, before));
            shown = view->frame().convertToFormat(QImage::Format_RGBA8888);
            window->close();
        }
        QVERIFY(!shown.isNull());
        // A frame of the survey, not of an empty view.
        std::set<QRgb> colours;
        for (int y = 0; y < shown.height(); y += 3)
            for (int x = 0; x < shown.width(); x += 3) colours.insert(shown.pixel(x, y));
        QVERIFY2(colours.size() > 200, qPrintable(QString::number(colours.size())));

        const QString out = QString::fromStdString((dir / "cli.png").string());
        failure =
            runCli({QStringLiteral("render"), QStringLiteral("--project"), manifest,
                    QStringLiteral("--backend"), QStringLiteral("cpu"), QStringLiteral("--width"),
                    QString::number(shown.width()), QStringLiteral("--height"),
                    QString::number(shown.height()), QStringLiteral("--out"), out});
        QVERIFY2(failure.isEmpty(), qPrintable(failure));
        const QImage rendered = QImage(out).convertToFormat(QImage::Format_RGBA8888);
        QCOMPARE(rendered.size(), shown.size());
        int differing = 0;
        for (int y = 0; y < shown.height(); ++y)
            for (int x = 0; x < shown.width(); ++x)
                differing += shown.pixel(x, y) != rendered.pixel(x, y);
        QCOMPARE(differing, 0);
    }

    void cleanup() { QSettings().clear(); }
};

QTEST_MAIN(RenderProjectTest)
#include "test_render_project.moc"
