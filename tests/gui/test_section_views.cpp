// The inline, crossline and time-slice views as an interpreter reads them: axes labelled with
// the survey's line numbers and Z, a colour bar at the clip, the time slice north up like the
// base map, wiggles, fixed scales, a zoom that survives browsing, and display settings that
// survive save and reopen.
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGroupBox>
#include <QLabel>
#include <QScrollBar>
#include <QSettings>
#include <QSpontaneKeyEvent>
#include <QWheelEvent>
#include <QtTest>

#include <cstring>

#include "QtTestSupport.h"
#include "WorkspaceTestSupport.h"
#include "docks/Docks.h"
#include "docks/HorizonsDock.h"
#include "docks/LineDock.h"
#include "docks/SectionDisplayDock.h"
#include "docks/SliceDock.h"
#include "penumbra/tf/Colormaps.h"
#include "views/LineView.h"
#include "views/View3D.h"
#include "workspace/MainWindow.h"

using namespace penumbra;
using namespace penumbra::ui;

namespace {

void turnWheel(QWidget* widget, QPointF at, int clicks) {
    QWheelEvent wheel(at, widget->mapToGlobal(at), QPoint(), QPoint(0, 120 * clicks), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QSpontaneKeyEvent::setSpontaneous(&wheel);
    qApp->notify(widget, &wheel);
}

bool dark(QRgb c) {
    return qRed(c) < 80 && qGreen(c) < 80 && qBlue(c) < 80;
}

bool near(QRgb a, std::array<uint8_t, 3> b, int tolerance) {
    return std::abs(qRed(a) - b[0]) <= tolerance && std::abs(qGreen(a) - b[1]) <= tolerance &&
           std::abs(qBlue(a) - b[2]) <= tolerance;
}

}  // namespace

class SectionViewsTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        test::startWorkspaceTests(QStringLiteral("section-views"));
        dataset_ =
            test::makeSyntheticDataset(test::qtScratchDir("section-views") / "synth", 40, 36, 48);
    }

    void init() {
        test::openWorkspace(window_, dataset_, {1600, 1000});
        if (QTest::currentTestFailed()) return;
    }

    void cleanup() { test::closeWorkspace(window_); }

    // Each tick's label is the line number (or Z) of the trace (or sample) under it, the plot's
    // edges are the first and last traces, and zooming keeps it so.
    void axisLabelsAreTheSurveysLineNumbersAndZ() {
        const Survey& s = window_->session()->survey();
        setOrientation(TimeSliceOrientation::Lines);
        for (SliceAxis axis : {SliceAxis::Inline, SliceAxis::Crossline, SliceAxis::Time}) {
            SliceView* view = window_->sliceDock(axis)->view();
            const LineRange& across = axis == SliceAxis::Crossline ? s.inlines : s.crosslines;
            for (int zoomed = 0; zoomed < 2; ++zoomed) {
                const QRectF plot = view->plotRect();
                const auto top = view->topTicks();
                const auto side = view->sideTicks();
                QVERIFY2(top.size() >= 2 && side.size() >= 2, axisName(axis));
                for (const auto& t : top) {
                    const SurveyPoint p = view->pointAt({t.position, plot.center().y()});
                    const double index = axis == SliceAxis::Crossline ? p.il : p.xl;
                    QVERIFY2(std::abs(across.lineAt(index) - t.value) < 0.01 * across.step,
                             qPrintable(QStringLiteral("%1 at %2").arg(t.text).arg(index)));
                    QCOMPARE(t.text, QString::number(t.value));
                }
                for (const auto& t : side) {
                    const SurveyPoint p = view->pointAt({plot.center().x(), t.position});
                    const double value =
                        axis == SliceAxis::Time ? s.inlines.lineAt(p.il) : s.z.valueAt(p.z);
                    QVERIFY2(std::abs(value - t.value) < 0.01, qPrintable(t.text));
                }
                if (!zoomed) {
                    // Unzoomed, the plot spans the whole slice: first trace to last.
                    const SurveyPoint left = view->pointAt({plot.left() + 0.5, plot.center().y()});
                    const SurveyPoint right =
                        view->pointAt({plot.right() - 0.5, plot.center().y()});
                    const double l = axis == SliceAxis::Crossline ? left.il : left.xl;
                    const double r = axis == SliceAxis::Crossline ? right.il : right.xl;
                    QCOMPARE(across.lineAt(std::round(l)), double(across.first));
                    QCOMPARE(across.lineAt(std::round(r)), double(across.last));
                    turnWheel(view, plot.center(), 4);
                    QVERIFY(view->zoom() > 2.0);
                }
            }
        }
        QCOMPARE(window_->sliceDock(SliceAxis::Inline)->view()->topTitle(), QStringLiteral("XL"));
        QCOMPARE(window_->sliceDock(SliceAxis::Inline)->view()->sideTitle(),
                 QStringLiteral("Time (ms)"));
        QCOMPARE(window_->sliceDock(SliceAxis::Crossline)->view()->topTitle(),
                 QStringLiteral("IL"));
    }

    // The colour bar spans ± the clip, in the colour map's colours, polarity included.
    void colourBarMatchesTheClip() {
        SliceView* view = window_->sliceDock(SliceAxis::Inline)->view();
        SurveySession* session = window_->session();
        auto check = [&](double clip, bool reversed) {
            const SliceView::ColourBar bar = view->colourBar();
            QCOMPARE(bar.top, clip);
            QCOMPARE(bar.bottom, -clip);
            QCOMPARE(bar.labels.front().text,
                     QString::number(clip, 'g', 4).replace(QLatin1Char('-'), QChar(0x2212)));
            QVERIFY(bar.labels.back().text.startsWith(QChar(0x2212)));
            const QImage shot = view->grab().toImage();
            const SeismicColormap map = session->sectionDisplay().colormap;
            const QPoint top = bar.bar.center().toPoint() - QPoint(0, bar.bar.height() / 2 - 2);
            const QPoint bottom = bar.bar.center().toPoint() + QPoint(0, bar.bar.height() / 2 - 2);
            // 2 px in from the ends of a 16-stop gradient: within 12 of the end colours.
            QVERIFY2(near(shot.pixel(top), colormapColour(map, reversed ? 0.0 : 1.0), 12),
                     qPrintable(QColor(shot.pixel(top)).name()));
            QVERIFY2(near(shot.pixel(bottom), colormapColour(map, reversed ? 1.0 : 0.0), 12),
                     qPrintable(QColor(shot.pixel(bottom)).name()));
        };
        check(session->clipAtPercentile(0.5), false);
        SectionDisplay d = session->sectionDisplay();
        d.clipPercentile = 5.0;
        session->setSectionDisplay(d);
        QVERIFY(session->sectionClip() < session->clipAtPercentile(0.5));
        check(session->clipAtPercentile(5.0), false);
        // Through the dock: an explicit ± amplitude and reversed polarity.
        SectionDisplayDock* dock = window_->sectionDisplayDock();
        dock->clipModeBox()->setCurrentIndex(1);
        const double amplitude = std::round(0.75 * largestAmplitude());
        dock->clipBox()->setValue(amplitude);
        dock->polarityBox()->setChecked(true);
        dock->colormapBox()->setCurrentIndex(
            dock->colormapBox()->findData(static_cast<int>(SeismicColormap::CoolWarm)));
        QCOMPARE(session->sectionDisplay().clipMode, ClipMode::Amplitude);
        check(amplitude, true);
    }

    // North up: the time slice's corner at the base map's north-west (top-left) corner is the
    // same trace, and the corners go round the same way (same handedness).
    void timeSliceIsNorthUpLikeTheBaseMap() {
        SliceView* time = window_->sliceDock(SliceAxis::Time)->view();
        const BaseMapView* map = window_->baseMapDock()->view();
        QVERIFY(time->mapOriented());
        const Survey& s = window_->session()->survey();
        const auto corners = s.corners();
        std::array<QPointF, 4> onMap, onSlice;
        for (std::size_t i = 0; i < 4; ++i) {
            onMap[i] = map->toWidget(corners[i].xy);
            onSlice[i] = time->positionOf(s.crosslines.indexOf(corners[i].xl),
                                          s.inlines.indexOf(corners[i].il));
            const SurveyPoint back = time->pointAt(onSlice[i]);
            QVERIFY(std::abs(back.il - s.inlines.indexOf(corners[i].il)) < 1e-6);
            QVERIFY(std::abs(back.xl - s.crosslines.indexOf(corners[i].xl)) < 1e-6);
        }
        auto northWest = [](const std::array<QPointF, 4>& p) {
            return std::min_element(
                       p.begin(), p.end(),
                       [](QPointF a, QPointF b) { return a.x() + a.y() < b.x() + b.y(); }) -
                   p.begin();
        };
        QCOMPARE(northWest(onSlice), northWest(onMap));
        auto turn = [](const std::array<QPointF, 4>& p) {
            const QPointF a = p[1] - p[0], b = p[2] - p[1];
            return a.x() * b.y() - a.y() * b.x() > 0;
        };
        QCOMPARE(turn(onSlice), turn(onMap));
        // For this F3-like survey: IL 100 / XL 300 is the south-west corner, so not top-left
        // (the line grid put it there).
        QVERIFY(northWest(onSlice) != 0);
        // The line grid remains a setting: inlines down, the first line top-left.
        setOrientation(TimeSliceOrientation::Lines);
        QVERIFY(!time->mapOriented());
        const QPointF first = time->positionOf(0, 0), last = time->positionOf(35, 39);
        QVERIFY(first.x() < last.x() && first.y() < last.y());
        QCOMPARE(time->topTitle(), QStringLiteral("XL"));
        QCOMPARE(time->sideTitle(), QStringLiteral("IL"));
    }

    // Wiggles draw: black traces with their positive lobes filled to the right of the trace's
    // centre (to the left with polarity reversed fills nothing there).
    void wiggleModeDraws() {
        SliceView* view = window_->sliceDock(SliceAxis::Inline)->view();
        SurveySession* session = window_->session();
        const QImage density = view->grab().toImage();
        window_->sectionDisplayDock()->modeBox()->setCurrentIndex(1);  // wiggle
        QCOMPARE(session->sectionDisplay().mode, SectionMode::Wiggle);
        const QImage wiggle = view->grab().toImage();
        QVERIFY(wiggle != density);
        const QRect plot = view->plotRect().toRect().adjusted(1, 1, -1, -1);
        auto darkShare = [&](const QImage& image) {
            int n = 0;
            for (int y = plot.top(); y < plot.bottom(); ++y)
                for (int x = plot.left(); x < plot.right(); ++x) n += dark(image.pixel(x, y));
            return double(n) / (plot.width() * plot.height());
        };
        QVERIFY2(darkShare(wiggle) > 0.05, qPrintable(QString::number(darkShare(wiggle))));
        QVERIFY2(darkShare(density) < 0.02, qPrintable(QString::number(darkShare(density))));
        // Just right of each trace's centre, where it is a clear peak, its filled lobe: dark
        // there far more often than where it is a clear trough; reversed polarity swaps them.
        const Volume& volume = session->volume();
        const int il = session->index(SliceAxis::Inline);
        const double clip = session->sectionClip();
        // A clear peak or trough: one whose lobe reaches at least 3 pixels from the centre (a
        // clip swings one trace spacing), so that the pixel 2 to the right is inside it.
        const double spacing = view->positionOf(1, 0).x() - view->positionOf(0, 0).x();
        const double clear = std::clamp(3.0 / spacing, 0.3, 0.9) * clip;
        auto darkRightOfCentre = [&](const QImage& image, bool peaks) {
            int dark_ = 0, all = 0;
            for (int c = 0; c < 36; ++c)
                for (int r = 1; r < 47; ++r) {
                    const float a = volume.amplitude(il, c, r);
                    if (peaks ? a < clear : a > -clear) continue;
                    ++all;
                    dark_ += dark(image.pixel((view->positionOf(c, r) + QPointF(2, 0)).toPoint()));
                }
            return all > 20 ? double(dark_) / all : -1.0;
        };
        const double peaks = darkRightOfCentre(wiggle, true),
                     troughs = darkRightOfCentre(wiggle, false);
        QVERIFY2(peaks > 0.8 && troughs >= 0 && troughs < 0.3,
                 qPrintable(QStringLiteral("peaks %1, troughs %2").arg(peaks).arg(troughs)));
        window_->sectionDisplayDock()->polarityBox()->setChecked(true);
        const QImage reversed = view->grab().toImage();
        const double reversedPeaks = darkRightOfCentre(reversed, true),
                     reversedTroughs = darkRightOfCentre(reversed, false);
        QVERIFY2(
            reversedTroughs > 0.8 && reversedPeaks < 0.3,
            qPrintable(
                QStringLiteral("peaks %1, troughs %2").arg(reversedPeaks).arg(reversedTroughs)));
    }

    // Fixed scales: 10 traces per cm across and 100 ms per cm down at the screen's resolution,
    // scroll bars where the section is larger than the view.
    void fixedScaleIsTracesAndMillisecondsPerCentimetre() {
        SectionDisplayDock* dock = window_->sectionDisplayDock();
        dock->scaleBox()->setCurrentIndex(1);
        dock->tracesPerCmBox()->setValue(10.0);
        dock->zPerCmBox()->setValue(100.0);
        SliceView* view = window_->sliceDock(SliceAxis::Inline)->view();
        const double perCm = view->logicalDpiX() / 2.54;
        QVERIFY(std::abs(view->positionOf(10, 0).x() - view->positionOf(0, 0).x() - perCm) < 0.01);
        const double samplesPerCm = 100.0 / window_->session()->survey().z.step;
        QVERIFY(std::abs(view->positionOf(0, samplesPerCm).y() - view->positionOf(0, 0).y() -
                         perCm) < 0.01);
        dock->tracesPerCmBox()->setValue(1.0);  // 36 traces: 36 cm, wider than any dock
        bool scrolls = false;
        for (QScrollBar* b : view->findChildren<QScrollBar*>())
            scrolls |= b->orientation() == Qt::Horizontal && b->isVisible() && b->maximum() > 0;
        QVERIFY(scrolls);
    }

    // Issue "Daily-use defects" 2.8: in fixed-scale mode each axis showed one tick label and the
    // zoom label stayed "100 %". Every axis labels at least its two ends' neighbourhood, and the
    // zoom label says the scale in traces and ms per cm.
    void fixedScaleLabelsItsAxesAndSaysItsScale() {
        SectionDisplayDock* dock = window_->sectionDisplayDock();
        dock->scaleBox()->setCurrentIndex(1);
        dock->tracesPerCmBox()->setValue(10.0);
        dock->zPerCmBox()->setValue(100.0);
        for (SliceAxis axis : {SliceAxis::Inline, SliceAxis::Crossline}) {
            SliceDock* slice = window_->sliceDock(axis);
            SliceView* view = slice->view();
            QCoreApplication::processEvents();
            // 36 traces at 10 per cm, 192 ms at 100 per cm: short axes, but room for both ends.
            for (const auto& ticks : {view->topTicks(), view->sideTicks()}) {
                QVERIFY2(ticks.size() >= 2, qPrintable(QString::number(ticks.size())));
                QVERIFY(ticks.back().position - ticks.front().position > 60.0);
            }
            const QString zoom = slice
                                     ->findChild<QLabel*>(QString::fromLatin1(axisName(axis)) +
                                                          QStringLiteral("Zoom"))
                                     ->text();
            QVERIFY2(zoom.contains(QStringLiteral("/cm")), qPrintable(zoom));
        }
    }

    // Zoom and pan stay while the interpreter browses slices.
    void zoomSurvivesASliceChange() {
        SliceDock* dock = window_->sliceDock(SliceAxis::Inline);
        SliceView* view = dock->view();
        turnWheel(view, view->plotRect().center() + QPointF(30, 20), 3);
        const double zoom = view->zoom();
        QVERIFY(zoom > 1.5);
        const QPointF corner = view->positionOf(0, 0);
        view->setFocus();
        QTest::keyClick(view, Qt::Key_PageUp);
        QTest::keyClick(view, Qt::Key_Up);
        QCOMPARE(view->zoom(), zoom);
        QCOMPARE(view->positionOf(0, 0), corner);
        QCOMPARE(dock->findChild<QLabel*>(QStringLiteral("inlineZoom"))->text(),
                 QStringLiteral("%1 %").arg(std::lround(zoom * 100)));
        // The step box: Up moves by the step, PageUp by ten of them.
        const int before = window_->session()->index(SliceAxis::Inline);
        dock->stepBox()->setValue(2);
        QTest::keyClick(view, Qt::Key_Down);
        QCOMPARE(window_->session()->index(SliceAxis::Inline), before - 2);
        // The go-to box takes a line number.
        dock->goToBox()->setValue(117);
        QCOMPARE(window_->session()->index(SliceAxis::Inline), 17);
    }

    // Every display setting survives save and reopen.
    void displaySettingsSurviveSaveAndReopen() {
        const auto manifest = test::qtScratchDir("section-views-save") / "display.penumbra";
        SectionDisplayDock* dock = window_->sectionDisplayDock();
        dock->colormapBox()->setCurrentIndex(
            dock->colormapBox()->findData(static_cast<int>(SeismicColormap::RedWhiteBlack)));
        dock->clipModeBox()->setCurrentIndex(1);
        const double amplitude = std::round(0.6 * largestAmplitude() * 10) / 10;
        dock->clipBox()->setValue(amplitude);
        dock->polarityBox()->setChecked(true);
        dock->modeBox()->setCurrentIndex(2);
        dock->orientationBox()->setCurrentIndex(1);
        dock->gridBox()->setChecked(true);
        dock->scaleBox()->setCurrentIndex(1);
        dock->tracesPerCmBox()->setValue(20.0);
        dock->zPerCmBox()->setValue(250.0);
        const SectionDisplay chosen = window_->session()->sectionDisplay();
        QCOMPARE(chosen.clipAmplitude, amplitude);
        QCOMPARE(chosen.mode, SectionMode::WiggleDensity);
        QVERIFY(window_->saveProjectAs(QString::fromStdString(manifest.string())));
        window_->close();
        window_ = std::make_unique<MainWindow>(render::Backend::Cpu);
        QVERIFY(window_->openProject(QString::fromStdString(manifest.string())));
        QVERIFY(window_->session()->sectionDisplay() == chosen);
        dock = window_->sectionDisplayDock();
        QCOMPARE(dock->colormapBox()->currentData().toInt(),
                 static_cast<int>(SeismicColormap::RedWhiteBlack));
        QCOMPARE(dock->clipBox()->value(), amplitude);
        QVERIFY(dock->polarityBox()->isChecked() && dock->gridBox()->isChecked());
        QCOMPARE(dock->modeBox()->currentIndex(), 2);
        QCOMPARE(dock->scaleBox()->currentIndex(), 1);
        QVERIFY(!window_->sliceDock(SliceAxis::Time)->view()->mapOriented());
    }

    // A survey streamed from its store, as one larger than memory opens: each view shows the
    // coarsest level at once, labelled as a preview, then the full resolution; the 3D view
    // refines until its bricks are in; picking is off, with the reason in the horizons dock.
    void aStreamedSurveyShowsPreviewsThenFullResolution() {
        const auto folder = test::qtScratchDir("section-views-streamed") / "store";
        SyntheticSpec spec;
        spec.shape = {150, 36, 48};  // two levels: 150 → 75 inlines
        SyntheticOutput output;
        output.store = true;
        output.storeOptions.brickSize = 16;
        writeSyntheticDataset(SyntheticModel(spec), folder, output);
        test::closeWorkspace(window_);
        window_ = std::make_unique<MainWindow>(render::Backend::Cpu);
        window_->setPromptHandler(
            [](MainWindow::Prompt, const QString&) { return QMessageBox::Discard; });
        window_->projectController()->setStoreAccess(StoreAccess::Streamed);
        window_->resize(1600, 1000);
        QVERIFY(window_->openPath(QString::fromStdString(folder.string())));
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        SurveySession* session = window_->session();
        QVERIFY(session->streamed());
        for (SliceAxis axis : {SliceAxis::Inline, SliceAxis::Crossline, SliceAxis::Time}) {
            SliceView* view = window_->sliceDock(axis)->view();
            QTRY_COMPARE(view->shownLevel(), 0);
            // The next slice: at once the level-1 preview, the size of the slice it becomes but
            // not the same picture.
            session->setIndex(axis, session->index(axis) + 1);
            QCOMPARE(view->shownLevel(), 1);
            const QImage preview = view->image();
            QTRY_COMPARE(view->shownLevel(), 0);
            QCOMPARE(view->image().size(), preview.size());
            QVERIFY(view->image() != preview);
        }
        QVERIFY(test::waitForFinalFrame(window_->view3D(), 0));
        QTRY_VERIFY_WITH_TIMEOUT(!window_->view3D()->refining() &&
                                     window_->view3D()->frameQuality() == render::Quality::Final,
                                 60000);
        // An arbitrary line: the line view says its traces are being read, then shows them, the
        // in-memory survey's section.
        const Survey& sv = session->survey();
        LineDock* lineDock = window_->workspace().lineDock();
        QCOMPARE(lineDock->addLineFromText(QStringLiteral("Across"),
                                           QStringLiteral("%1 %2\n%3 %4\n")
                                               .arg(sv.inlines.lineAt(3))
                                               .arg(sv.crosslines.lineAt(2))
                                               .arg(sv.inlines.lineAt(140))
                                               .arg(sv.crosslines.lineAt(33)),
                                           LineColumns::InlineCrossline),
                 QString());
        LineView* lineView = lineDock->view();
        if (!lineView->section())  // (a fast read may already be in)
            QVERIFY2(lineView->emptyReason().startsWith(QStringLiteral("Reading the line's")),
                     qPrintable(lineView->emptyReason()));
        QTRY_VERIFY(lineView->section() != nullptr);
        QVERIFY(lineView->emptyReason().isEmpty());
        const Dataset inMemory = openDataset(folder);
        const Slice2D expected = lineSection(inMemory.volume, lineView->section()->path);
        QVERIFY(std::memcmp(lineView->section()->section.values.data(), expected.values.data(),
                            expected.values.size() * sizeof(float)) == 0);
        QCOMPARE(lineView->image().width(), static_cast<int>(expected.width));
        auto* picking = window_->horizonsDock()->findChild<QGroupBox*>();
        QVERIFY(picking && !picking->isEnabled());
        QVERIFY(window_->horizonsDock()
                    ->findChild<QLabel*>(QStringLiteral("trackStatus"))
                    ->text()
                    .contains(QStringLiteral("streamed")));
    }

  private:
    double largestAmplitude() const {
        const VolumeStatistics& s = window_->session()->statistics();
        return std::max(std::abs(s.min), std::abs(s.max));
    }

    void setOrientation(TimeSliceOrientation orientation) {
        SectionDisplay d = window_->session()->sectionDisplay();
        d.timeSliceOrientation = orientation;
        window_->session()->setSectionDisplay(d);
    }

    std::filesystem::path dataset_;
    std::unique_ptr<MainWindow> window_;
};

QTEST_MAIN(SectionViewsTest)
#include "test_section_views.moc"
