// The interpretation workspace driven through real mouse and key events on the real widgets.
#include <cmath>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/TransverseMercator.hpp>
#include <QAbstractItemModelTester>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QSettings>
#include <QSlider>
#include <QSpinBox>
#include <QToolBar>
#include <QUndoStack>
#include <QtTest>

#include "QtTestSupport.h"
#include "WorkspaceTestSupport.h"
#include "dialogs/ImportWizard.h"
#include "docks/Docks.h"
#include "docks/SliceDock.h"
#include "docks/TransferFunctionDock.h"
#include "penumbra/seismic/Segy.h"
#include "penumbra/survey/Geodesy.h"
#include "views/View3D.h"
#include "workspace/MainWindow.h"
#include "workspace/RenderService.h"

using namespace penumbra;
using namespace penumbra::ui;

namespace {

// The F3 corner IL100/XL300 through an independent route: GeographicLib's transverse Mercator on
// ED50's ellipsoid, then the EPSG:1133 shift to WGS 84 (as in survey_tests).
LatLon independentWgs84(XY xy) {
    const GeographicLib::TransverseMercator tm(6378388.0, 1.0 / 297.0, 0.9996);
    double lat = 0, lon = 0;
    tm.Reverse(3.0, xy.x - 500000.0, xy.y, lat, lon);
    const GeographicLib::Geocentric ed50(6378388.0, 1.0 / 297.0);
    double X, Y, Z, h;
    ed50.Forward(lat, lon, 0.0, X, Y, Z);
    GeographicLib::Geocentric::WGS84().Reverse(X - 87.0, Y - 98.0, Z - 121.0, lat, lon, h);
    return {lat, lon};
}

}  // namespace

class WorkspaceTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        test::startWorkspaceTests(QStringLiteral("workspace"));
        dataset_ =
            test::makeSyntheticDataset(test::qtScratchDir("workspace") / "synth", 40, 36, 48);
    }

    void init() {
        test::openWorkspace(window_, dataset_, {1100, 760});
        if (QTest::currentTestFailed()) return;
        QVERIFY(test::waitForFinalFrame(window_->view3D(), 0));
    }

    void cleanup() { test::closeWorkspace(window_); }

    // A 1366×768 laptop screen holds the whole workspace, with slice and 3D views still usable:
    // the form-like docks scroll instead of adding their heights up (1199 px before, 2026-12-16).
    // 700 px leaves 68 for a taskbar and a title bar.
    void workspaceFitsALaptopScreen() {
        QVERIFY2(window_->minimumSizeHint().height() <= 700,
                 qPrintable(QString::number(window_->minimumSizeHint().height())));
        QVERIFY(window_->minimumSizeHint().width() <= 1366);
        QVERIFY(resizeToLaptopScreen());
        QVERIFY2(window_->view3D()->height() >= 300,
                 qPrintable(QString::number(window_->view3D()->height())));
        for (SliceAxis axis : {SliceAxis::Inline, SliceAxis::Crossline, SliceAxis::Time}) {
            const SliceView* view = window_->sliceDock(axis)->view();
            QVERIFY2(view->isVisible() && view->height() >= 150,
                     qPrintable(QString::number(view->height())));
        }
        // What does not fit scrolls: every control of the horizons dock can still be reached.
        auto* horizons = window_->findChild<QDockWidget*>(QStringLiteral("horizonsDock"));
        auto* scroll = qobject_cast<QScrollArea*>(horizons->widget());
        QVERIFY(scroll);
        QVERIFY(scroll->widget()->findChild<QPushButton*>() != nullptr);
    }

    // The base map's grid labels (seven-digit northings, six-digit eastings) do not run into one
    // another at the dock's laptop-screen width (they touched here and overlapped on the demo
    // survey, 2026-12-16).
    void baseMapGridLabelsDoNotOverlap() {
        QVERIFY(resizeToLaptopScreen());
        const BaseMapView* map = window_->findChild<BaseMapDock*>()->view();
        const double step = map->gridStep();
        const double magnitude = std::pow(10.0, std::floor(std::log10(step)));
        const double mantissa = step / magnitude;
        QVERIFY2(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 ||
                     std::abs(mantissa - 5) < 1e-9,
                 qPrintable(QString::number(step)));
        const double spacing = map->toWidget({step, 0}).x() - map->toWidget({0, 0}).x();
        const double widest =
            QFontMetricsF(map->labelFont()).horizontalAdvance(QStringLiteral("6080000"));
        // Each label starts 2 px right of its line: 6 px leave a gap of at least 4 px.
        QVERIFY2(spacing >= widest + 6,
                 qPrintable(
                     QStringLiteral("%1 px between lines, labels %2 px").arg(spacing).arg(widest)));
        QVERIFY(map->width() / spacing >= 1.0);  // at least one grid line across
    }

    void actionsAreSharedByMenuAndToolbar() {
        auto* toolbar = window_->findChild<QToolBar*>(QStringLiteral("mainToolBar"));
        QVERIFY(toolbar);
        const auto& a = window_->actions();
        for (QAction* action : {a.openProject, a.save, a.undo, a.redo, a.directionalOcclusion,
                                a.pickMode, a.track, a.export3d}) {
            QVERIFY(action);
            const QByteArray name = action->objectName().toUtf8();
            QVERIFY2(toolbar->actions().contains(action), name);  // the same object, not a copy
            // And in a menu (or a submenu) too: the one object serves both.
            bool inMenu = false;
            for (QMenu* menu : window_->menuBar()->findChildren<QMenu*>())
                if (menu->actions().contains(action)) inMenu = true;
            QVERIFY2(inMenu, name);
        }
        // The View menu toggles every dock.
        for (QDockWidget* dock : window_->findChildren<QDockWidget*>()) {
            QAction* toggle = dock->toggleViewAction();
            bool inMenu = false;
            for (QAction* a : window_->menuBar()->actions())
                if (a->menu() && a->menu()->actions().contains(toggle)) inMenu = true;
            QVERIFY2(inMenu, qPrintable(dock->objectName()));
        }
    }

    void movingASliceUpdatesTheOtherViewsAndThe3DPlane() {
        SliceView* inlineView = window_->sliceDock(SliceAxis::Inline)->view();
        SliceView* crosslineView = window_->sliceDock(SliceAxis::Crossline)->view();
        SliceView* timeView = window_->sliceDock(SliceAxis::Time)->view();
        const QPointF crosslineBefore = crosslineView->crosshair(),
                      timeBefore = timeView->crosshair();
        const int before = window_->session()->index(SliceAxis::Inline);
        const uint64_t frames = window_->view3D()->framesShown();
        inlineView->setFocus();
        QTest::keyClick(inlineView, Qt::Key_PageUp);  // 10 inlines
        QCOMPARE(window_->session()->index(SliceAxis::Inline), before + 10);
        // Inlines run across the crossline view, and north on the (north-up) time slice of this
        // F3-like survey: their crosshairs move.
        QVERIFY(crosslineView->crosshair().x() > crosslineBefore.x());
        QCOMPARE(crosslineView->crosshair().y(), crosslineBefore.y());
        QVERIFY(timeView->mapOriented());
        QVERIFY(timeView->crosshair().y() < timeBefore.y() - 5);
        // The 3D view's inline plane (storage axis 2) is at the new inline, and it re-rendered.
        const render::Scene scene = window_->session()->scene();
        QCOMPARE(scene.planes.size(), std::size_t{3});
        QCOMPARE(scene.planes[0].axis, 2);
        QCOMPARE(scene.planes[0].position, static_cast<float>(before + 10));
        QVERIFY(test::waitForFinalFrame(window_->view3D(), frames));
        QTest::keyClick(inlineView, Qt::Key_Up);
        QCOMPARE(window_->session()->index(SliceAxis::Inline), before + 11);
    }

    void draggingATransferFunctionPointChangesTheModelAndRerendersAndUndoRestoresIt() {
        TransferFunctionDock* dock = window_->transferFunctionDock();
        TransferFunctionCurve* editor = dock->editor();
        QAbstractItemModelTester tester(dock->model(),
                                        QAbstractItemModelTester::FailureReportingMode::QtTest);
        const TransferFunction original = window_->session()->transferFunction();
        const uint64_t requests = window_->renderService()->requestsMade();
        const uint64_t frames = window_->view3D()->framesShown();
        // Drag the second opacity point up and to the right.
        const QPoint from = editor->opacityPointPosition(1).toPoint();
        QTest::mousePress(editor, Qt::LeftButton, Qt::NoModifier, from);
        QTest::mouseMove(editor, from + QPoint(6, -25));
        QTest::mouseMove(editor, from + QPoint(12, -40));
        QTest::mouseRelease(editor, Qt::LeftButton, Qt::NoModifier, from + QPoint(12, -40));
        const TransferFunction edited = window_->session()->transferFunction();
        QVERIFY(edited != original);
        QCOMPARE(edited.opacity.size(), original.opacity.size());
        QVERIFY(edited.opacity[1].opacity > original.opacity[1].opacity + 0.1f);
        QVERIFY(edited.opacity[1].position > original.opacity[1].position);
        QVERIFY(window_->renderService()->requestsMade() > requests);  // re-rendered at once
        QVERIFY(test::waitForFinalFrame(window_->view3D(), frames));
        // The whole drag is one undo step.
        QCOMPARE(window_->undoStack()->count(), 1);
        window_->actions().undo->trigger();
        QVERIFY(window_->session()->transferFunction() == original);
        window_->actions().redo->trigger();
        QVERIFY(window_->session()->transferFunction() == edited);
        // A click on an empty spot adds a point; a right click on it removes it.
        const QPoint empty(editor->width() / 2 + 3, 20);
        QTest::mouseClick(editor, Qt::LeftButton, Qt::NoModifier, empty);
        QCOMPARE(window_->session()->transferFunction().opacity.size(),
                 original.opacity.size() + 1);
        QTest::mouseClick(editor, Qt::RightButton, Qt::NoModifier, empty);
        QCOMPARE(window_->session()->transferFunction().opacity.size(), original.opacity.size());
    }

    void changingIntervalOrConeAngleChangesTheImage() {
        RenderParamsDock* params = window_->renderParamsDock();
        View3D* view = window_->view3D();
        const QImage before = view->frame();
        uint64_t frames = view->framesShown();
        params->coneAngle()->setFocus();
        params->coneAngle()->selectAll();
        QTest::keyClicks(params->coneAngle(), QStringLiteral("60"));
        QTest::keyClick(params->coneAngle(), Qt::Key_Return);
        QCOMPARE(window_->session()->renderParams().coneAngleDegrees, 60.0f);
        QVERIFY(test::waitForFinalFrame(view, frames));
        const QImage wider = view->frame();
        QVERIFY(wider != before);
        frames = view->framesShown();
        params->interval()->setFocus();
        params->interval()->selectAll();
        QTest::keyClicks(params->interval(), QStringLiteral("4"));
        QTest::keyClick(params->interval(), Qt::Key_Return);
        QCOMPARE(window_->session()->renderParams().occlusionInterval, 4);
        QVERIFY(test::waitForFinalFrame(view, frames));
        QVERIFY(view->frame() != wider);
        // Both are undoable.
        window_->actions().undo->trigger();
        QCOMPARE(window_->session()->renderParams().occlusionInterval, 1);
    }

    // The samples per ray follow the step the final frame took: a streamed survey's frame at
    // level 2 steps 4× the set step, and the dock says so; a frame at the set step reads plainly.
    void samplesPerRayFollowTheFramesStep() {
        RenderParamsDock* params = window_->renderParamsDock();
        const QString plain = params->samplesPerRay()->text();
        QVERIFY2(plain.startsWith(QStringLiteral("up to ")) && !plain.contains(QStringLiteral("(")),
                 qPrintable(plain));
        const int samples = plain.mid(6).toInt();
        const float step = window_->session()->renderParams().step *
                           static_cast<float>(std::min(1.0, window_->session()->verticalScale()));
        params->showFrameTime(render::Quality::Final, 10.0, QStringLiteral("cpu"), 4.0f * step);
        const QString coarse = params->samplesPerRay()->text();
        QVERIFY2(coarse == QStringLiteral("up to %1 at level 2 (4× Δt)").arg((samples + 3) / 4),
                 qPrintable(coarse));
        params->showFrameTime(render::Quality::Interactive, 10.0, QStringLiteral("cpu"), 8 * step);
        QCOMPARE(params->samplesPerRay()->text(), coarse);  // interactive frames: not the final
        params->showFrameTime(render::Quality::Final, 10.0, QStringLiteral("cpu"), step);
        QCOMPARE(params->samplesPerRay()->text(), plain);
    }

    void cursorReadoutOverAKnownBin() {
        // The synthetic survey's IL 100 / XL 300 is the F3 corner (605835.47, 6073556.40).
        SliceView* inlineView = window_->sliceDock(SliceAxis::Inline)->view();
        window_->session()->setIndex(SliceAxis::Inline, 0);
        const QPoint at = inlineView->positionOf(0, 10).toPoint();  // crossline index 0, sample 10
        QTest::mouseMove(inlineView, at);
        const SurveyInfoDock* info = window_->surveyInfoDock();
        QTRY_COMPARE(info->field(QStringLiteral("IL")), QStringLiteral("100"));
        QVERIFY2(std::abs(info->field(QStringLiteral("XL")).toDouble() - 300.0) < 0.51,
                 qPrintable(info->field(QStringLiteral("XL"))));
        QVERIFY2(
            std::abs(info->field(QStringLiteral("Z")).split(' ').first().toDouble() - 40.0) < 2.1,
            qPrintable(info->field(QStringLiteral("Z"))));
        // X/Y of the point itself from the F3 transform (25 m bins along a 88.4° azimuth).
        const double xl = 300.0 + window_->session()->cursor()->xl;
        const double x = info->field(QStringLiteral("X")).toDouble(),
                     y = info->field(QStringLiteral("Y")).toDouble();
        QVERIFY2(std::abs(x - (605835.47 + (xl - 300.0) * 24.990579)) < 0.05,
                 qPrintable(info->field(QStringLiteral("X"))));
        QVERIFY2(std::abs(y - (6073556.40 + (xl - 300.0) * 0.698432)) < 0.05,
                 qPrintable(info->field(QStringLiteral("Y"))));
        const LatLon expected = independentWgs84({x, y});
        const double lat = info->field(QStringLiteral("Latitude")).toDouble(),
                     lon = info->field(QStringLiteral("Longitude")).toDouble();
        // Within 10 m: 1e-4° of latitude is 11 m.
        QVERIFY2(geodesicInverse({lat, lon}, expected).distance < 10.0,
                 qPrintable(info->field(QStringLiteral("Latitude"))));
        QVERIFY(info->field(QStringLiteral("MGRS")).startsWith(QStringLiteral("31U")));
        QVERIFY(window_->cursorReadout()->text().contains(QStringLiteral("IL 100  XL 300")));
    }

    void importWizardOnF3YieldsTheRightGeometry() {
        const auto f3 = test::qtDataDir() / "f3.sgy";
        PENUMBRA_QT_REQUIRE_DATA(f3);
        const auto out = test::qtScratchDir("workspace-import") / "f3-dataset";
        ImportWizard wizard(window_.get(), QString::fromStdString(f3.string()));
        wizard.show();
        QVERIFY(wizard.textHeader()->toPlainText().size() > 1000);  // 40 lines of 80 characters
        wizard.next();
        QVERIFY2(wizard.geometryPreview()->text().contains(QStringLiteral("IL 111–133 (23)")),
                 qPrintable(wizard.geometryPreview()->text()));
        QVERIFY(wizard.geometryPreview()->text().contains(QStringLiteral("XL 875–892 (18)")));
        QVERIFY(wizard.geometryPreview()->text().contains(QStringLiteral("75 samples at 4000")));
        // A wrong inline byte shows the problem live, the right one brings the geometry back.
        wizard.inlineByte()->setValue(115);  // the sample count: one value for every trace
        QVERIFY(wizard.geometryPreview()->text().contains(QStringLiteral("Cannot use")));
        wizard.inlineByte()->setValue(189);
        QVERIFY(wizard.scan().has_value());
        wizard.next();
        QTest::keyClicks(wizard.crsEdit(), QStringLiteral("EPSG:23031"));
        QVERIFY2(wizard.crsPreview()->text().contains(QStringLiteral("ED50")),
                 qPrintable(wizard.crsPreview()->text()));
        wizard.outputEdit()->setText(QString::fromStdString(out.string()));
        QVERIFY(wizard.runImport());
        const Dataset d = openDataset(out);
        QCOMPARE(d.survey.inlines.first, 111);
        QCOMPARE(d.survey.inlines.last, 133);
        QCOMPARE(d.survey.crosslines.first, 875);
        QCOMPARE(d.survey.crosslines.last, 892);
        QCOMPARE(d.survey.z.count, 75);
        QCOMPARE(d.survey.epsg, std::optional<int>(23031));
        QCOMPARE(d.volume.amplitude(0, 5, 32), 6922.0f);
        // And it opens in the workspace.
        QVERIFY(window_->openPath(QString::fromStdString(out.string())));
        QCOMPARE(window_->session()->survey().inlines.first, 111);
    }

    // Importing over a dataset asks first; declining (or cancelling) keeps the old dataset whole.
    void importWizardAsksBeforeReplacingADataset() {
        const auto dir = test::qtScratchDir("workspace-replace");
        const auto old = test::makeSyntheticDataset(dir / "dataset", 24, 20, 48);
        SyntheticSpec spec;
        spec.shape = {30, 26, 40};
        spec.seed = 9;
        SyntheticModel model(spec);
        Volume amplitudes = Volume::allocate(spec.shape, VoxelType::Float32);
        model.fill(amplitudes);
        writeSegy(dir / "new.sgy", amplitudes, model.survey());
        ImportWizard wizard(window_.get(), QString::fromStdString((dir / "new.sgy").string()));
        wizard.outputEdit()->setText(QString::fromStdString(old.string()));
        QStringList asked;
        wizard.setReplaceHandler([&](const QString& question) {
            asked << question;
            return QMessageBox::Cancel;
        });
        QVERIFY(wizard.scan().has_value());
        QVERIFY(!wizard.runImport());
        QCOMPARE(asked.size(), 1);
        QVERIFY2(asked[0].contains(QStringLiteral("already holds a dataset")),
                 qPrintable(asked[0]));
        QCOMPARE(openDataset(old).volume.shape().inlines, int64_t{24});
        QVERIFY(std::filesystem::exists(old / "horizon_1.txt"));
        wizard.setReplaceHandler([](const QString&) { return QMessageBox::Yes; });
        QVERIFY(wizard.runImport());
        QCOMPARE(openDataset(old).volume.shape().inlines, int64_t{30});
        QVERIFY(!std::filesystem::exists(old / "horizon_1.txt"));  // nothing of the old one
    }

    void dockStatePersistsAcrossARestart() {
        QDockWidget* baseMap = window_->findChild<QDockWidget*>(QStringLiteral("baseMapDock"));
        QVERIFY(baseMap && baseMap->isVisible());
        baseMap->toggleViewAction()->trigger();
        QVERIFY(!baseMap->isVisible());
        window_->close();  // saves geometry and dock state
        window_ = std::make_unique<MainWindow>(render::Backend::Cpu);
        QVERIFY(window_->openPath(QString::fromStdString(dataset_.string())));
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QDockWidget* again = window_->findChild<QDockWidget*>(QStringLiteral("baseMapDock"));
        QVERIFY(again);
        QVERIFY(!again->isVisible());
        QVERIFY(window_->findChild<QDockWidget*>(QStringLiteral("inlineDock"))->isVisible());
        // Recent files remember the dataset.
        QVERIFY(window_->recentFiles().contains(
            QFileInfo(QString::fromStdString(dataset_.string())).absoluteFilePath()));
    }

    void exportsImagesOfTheViews() {
        const auto dir = test::qtScratchDir("workspace-export");
        const QString png = QString::fromStdString((dir / "view3d.png").string());
        QVERIFY(window_->exportView(QStringLiteral("3d"), png, 320, 200));
        QImage image(png);
        QCOMPARE(image.size(), QSize(320, 200));
        QVERIFY(window_->exportView(QStringLiteral("inline"),
                                    QString::fromStdString((dir / "inline.tif").string())));
        QVERIFY(std::filesystem::file_size(dir / "inline.tif") > 1000);
        // Issue "Daily-use defects" 2.10: sections exported at a size of their own (not the
        // screen's), the view's aspect kept, under a title naming the survey and the line.
        SliceView* section = window_->sliceDock(SliceAxis::Inline)->view();
        const QString title = window_->exportTitle(QStringLiteral("inline"));
        const int line = window_->session()->survey().inlines.first +
                         window_->session()->index(SliceAxis::Inline) *
                             window_->session()->survey().inlines.step;
        QVERIFY2(title.contains(QStringLiteral("inline %1").arg(line)), qPrintable(title));
        const QString big = QString::fromStdString((dir / "inline-big.png").string());
        QVERIFY(window_->exportView(QStringLiteral("inline"), big, 2400));
        const QImage exported(big);
        QCOMPARE(exported.width(), 2400);
        const double aspect = double(section->height()) / section->width();
        QVERIFY2(
            exported.height() > int(2400 * aspect) + 20,  // the section, and the title above
            qPrintable(QStringLiteral("%1 × %2").arg(exported.width()).arg(exported.height())));
        QVERIFY(exported.height() < int(2400 * aspect) + 200);
        const QString untitled = QString::fromStdString((dir / "inline-untitled.png").string());
        QVERIFY(window_->exportView(QStringLiteral("inline"), untitled, 2400, 0, QString()));
        QCOMPARE(QImage(untitled).height(),
                 int(std::lround(section->height() * 2400.0 / section->width())));
        QVERIFY(window_->exportView(QStringLiteral("3d"),
                                    QString::fromStdString((dir / "view3d.exr").string()), 64, 48));
        QVERIFY(std::filesystem::exists(dir / "view3d.exr"));
    }

  private:
    // 1366×768 less a taskbar and a title bar.
    bool resizeToLaptopScreen() {
        window_->resize(1366, 700);
        return QTest::qWaitFor([this] { return window_->size() == QSize(1366, 700); });
    }

    std::filesystem::path dataset_;
    std::unique_ptr<MainWindow> window_;
};

QTEST_MAIN(WorkspaceTest)
#include "test_workspace.moc"
