// What kept an interpreter from using the workspace daily (issue "Interpretation-grade 2D views",
// part 2): each defect found driving the real app, as a test through the real widgets.
#include <cmath>
#include <fstream>
#include <limits>

#include <QAbstractSpinBox>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QSpontaneKeyEvent>
#include <QStatusBar>
#include <QTableWidget>
#include <QToolBar>
#include <QToolButton>
#include <QUndoStack>
#include <QWheelEvent>
#include <QtTest>

#include "QtTestSupport.h"
#include "WorkspaceTestSupport.h"
#include "dialogs/AttributeDialog.h"
#include "dialogs/ImportWizard.h"
#include "docks/Docks.h"
#include "docks/HorizonsDock.h"
#include "docks/LineDock.h"
#include "docks/SectionDisplayDock.h"
#include "docks/SliceDock.h"
#include "docks/TransferFunctionDock.h"
#include "models/HorizonPicking.h"
#include "penumbra/core/AtomicFile.h"
#include "penumbra/horizons/MapGrid.h"
#include "penumbra/scene/RenderScene.h"
#include "penumbra/seismic/Dataset.h"
#include "penumbra/seismic/Import.h"
#include "penumbra/seismic/Segy.h"
#include "views/SliceView.h"
#include "views/View3D.h"
#include "workspace/Application.h"
#include "workspace/MainWindow.h"

using namespace penumbra;
using namespace penumbra::ui;

namespace {

// A wheel turn as the window system delivers it: spontaneous, so that QApplication gives focus
// by the widget's policy and passes an ignored event on to the parent, as for a real mouse.
void turnWheel(QWidget* widget, int clicks) {
    const QPointF at(widget->width() / 2.0, widget->height() / 2.0);
    QWheelEvent wheel(at, widget->mapToGlobal(at), QPoint(), QPoint(0, 120 * clicks), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QSpontaneKeyEvent::setSpontaneous(&wheel);
    qApp->notify(widget, &wheel);
}

// The mouse moving over a widget with no button down. QTest::mouseMove moves the platform
// cursor instead, which reaches a widget only where the window lies on the (offscreen) screen.
void hover(QWidget* widget, QPointF at) {
    QMouseEvent move(QEvent::MouseMove, at, widget->mapToGlobal(at), Qt::NoButton, Qt::NoButton,
                     Qt::NoModifier);
    QSpontaneKeyEvent::setSpontaneous(&move);
    qApp->notify(widget, &move);
}

QString valueOf(QWidget* control) {
    if (auto* combo = qobject_cast<QComboBox*>(control)) return combo->currentText();
    return qobject_cast<QAbstractSpinBox*>(control)->text();
}

// A command with a name as long as the workspace's longest, to change the Undo label.
class NamedEdit : public QUndoCommand {
  public:
    explicit NamedEdit(const QString& text) : QUndoCommand(text) {}
};

}  // namespace

class DailyUseTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        test::startWorkspaceTests(QStringLiteral("daily-use"));
        dataset_ =
            test::makeSyntheticDataset(test::qtScratchDir("daily-use") / "synth", 40, 36, 48);
    }

    void init() {
        // A laptop screen less a taskbar and a title bar.
        test::openWorkspace(window_, dataset_, {1366, 700});
        if (QTest::currentTestFailed()) return;
        QVERIFY(QTest::qWaitForWindowActive(window_.get()));
    }

    void cleanup() { test::closeWorkspace(window_); }

    // Issue "Daily-use defects" 3.3: float32 samples that are NaN or infinite, and statistics
    // that are NaN (a damaged header), crashed the workspace: the planes classified a NaN, the
    // sections indexed their colour table with a NaN clip. Now the sections show those samples in
    // the no-data colour, the rest as before, and the 3D view renders its final frame.
    void nonFiniteSamplesAndStatisticsShowAsNoData() {
        Dataset dataset = openDataset(dataset_);
        QCOMPARE(dataset.volume.type(), VoxelType::Float32);
        const VolumeShape shape = dataset.volume.shape();
        Volume salted = Volume::allocate(shape, VoxelType::Float32, dataset.volume.mapping());
        std::copy_n(dataset.volume.f32(), shape.voxelCount(), salted.mutableF32());
        const int64_t il = shape.inlines / 2, xl = shape.crosslines / 3;
        for (int64_t z = 10; z < 20; ++z)
            salted.mutableF32()[salted.index(il, xl, z)] = std::nanf("");
        salted.mutableF32()[salted.index(il, xl, 25)] = std::numeric_limits<float>::infinity();
        salted.mutableF32()[salted.index(il, xl, 26)] = -std::numeric_limits<float>::infinity();
        dataset.volume = std::move(salted);
        for (double* v : {&dataset.info.statistics.min, &dataset.info.statistics.max,
                          &dataset.info.statistics.mean, &dataset.info.statistics.rms})
            *v = std::nan("");
        auto session = std::make_unique<SurveySession>(std::move(dataset));
        SurveySession* s = session.get();
        window_->openSession(std::move(session));
        s->setIndex(SliceAxis::Inline, static_cast<int>(il));
        QCOMPARE(s->sectionClip(), 1.0);  // NaN statistics: a clip of 1, never NaN
        SliceView* view = window_->sliceDock(SliceAxis::Inline)->view();
        QTRY_COMPARE(view->image().size(),
                     QSize(static_cast<int>(shape.crosslines), static_cast<int>(shape.samples)));
        const QRgb noData = view->image().pixel(static_cast<int>(xl), 12);
        for (int z : {10, 15, 19, 25, 26})
            QCOMPARE(view->image().pixel(static_cast<int>(xl), z), noData);
        QCOMPARE(noData, qRgb(70, 70, 74));
        for (int z : {5, 22, 30}) QVERIFY(view->image().pixel(static_cast<int>(xl), z) != noData);
        QVERIFY(test::waitForFinalFrame(window_->view3D(), window_->view3D()->framesShown()));
    }

    // Defect 1: the wheel over the horizons dock changed its Event combo (Peak → "Zero crossing
    // + → −") without a word. No combo or spin box of any dock takes the wheel without focus;
    // with focus (clicked or tabbed into) it still does.
    void wheelLeavesUnfocusedDockControlsAlone() {
        int checked = 0;
        for (QDockWidget* dock : window_->findChildren<QDockWidget*>()) {
            dock->show();   // the line dock starts hidden
            dock->raise();  // tabbed docks: the wheel reaches what is on screen
            QTRY_VERIFY(dock->widget() && dock->widget()->isVisible());
            QList<QWidget*> controls;
            for (QComboBox* c : dock->findChildren<QComboBox*>()) controls << c;
            for (QAbstractSpinBox* s : dock->findChildren<QAbstractSpinBox*>()) controls << s;
            for (QWidget* control : controls) {
                if (!control->isEnabled() || !control->isVisible()) continue;
                control->clearFocus();
                const QString before = valueOf(control);
                turnWheel(control, -1);
                turnWheel(control, 1);
                turnWheel(control, 1);
                QVERIFY2(valueOf(control) == before,
                         qPrintable(control->objectName() + QStringLiteral(": ") + before +
                                    QStringLiteral(" → ") + valueOf(control)));
                QVERIFY2(!control->hasFocus(), qPrintable(control->objectName()));
                ++checked;
            }
        }
        QVERIFY2(checked >= 12, qPrintable(QString::number(checked)));
        // The event combo the interpreter hit (with a horizon, as then), once it has focus.
        window_->actions().newHorizon->trigger();
        auto* event =
            window_->horizonsDock()->findChild<QComboBox*>(QStringLiteral("horizonEvent"));
        QVERIFY(event);
        window_->horizonsDock()->raise();
        QVERIFY(QTest::qWaitForWindowActive(window_.get()));
        QTRY_VERIFY(event->isVisible());
        event->setFocus(Qt::MouseFocusReason);
        QTRY_VERIFY(event->hasFocus());
        const int index = event->currentIndex();
        turnWheel(event, index == 0 ? -1 : 1);  // Qt: wheel down is the next item
        QVERIFY(event->currentIndex() != index);
    }

    // Defect 2: every slice step was an undo entry (4 steps of browsing took 5 Ctrl+Z to reach a
    // transfer-function edit). Browsing is navigation: one Ctrl+Z undoes the last edit.
    void sliceBrowsingLeavesTheUndoHistoryAlone() {
        SurveySession* session = window_->session();
        const render::RenderParams original = session->renderParams();
        QDoubleSpinBox* cone = window_->renderParamsDock()->coneAngle();
        cone->setFocus();
        cone->selectAll();
        QTest::keyClicks(cone, QStringLiteral("45"));
        QTest::keyClick(cone, Qt::Key_Return);
        QCOMPARE(session->renderParams().coneAngleDegrees, 45.0f);
        const int edits = window_->undoStack()->count();
        QCOMPARE(edits, 1);
        SliceView* inlineView = window_->sliceDock(SliceAxis::Inline)->view();
        inlineView->setFocus();
        const int start = session->index(SliceAxis::Inline);
        for (int step = 0; step < 4; ++step) QTest::keyClick(inlineView, Qt::Key_Up);
        QTest::keyClick(inlineView, Qt::Key_PageDown);
        window_->sliceDock(SliceAxis::Crossline)->slider()->setValue(3);
        QCOMPARE(session->index(SliceAxis::Inline), start + 4 - 10);
        QCOMPARE(session->index(SliceAxis::Crossline), 3);
        QCOMPARE(window_->undoStack()->count(), edits);
        window_->actions().undo->trigger();
        QCOMPARE(session->renderParams().coneAngleDegrees, original.coneAngleDegrees);
        // Undo did not move the slices back: they are where the user left them.
        QCOMPARE(session->index(SliceAxis::Inline), start - 6);
        QCOMPARE(session->index(SliceAxis::Crossline), 3);
    }

    // Defect 3: the toolbar's buttons moved sideways as the Undo label changed length, so that a
    // user clicked the wrong one. The labels are fixed; the full text is in the tooltip.
    void toolbarButtonsStayPutAsTheUndoTextChanges() {
        auto* toolbar = window_->findChild<QToolBar*>(QStringLiteral("mainToolBar"));
        QVERIFY(toolbar);
        auto places = [toolbar] {
            QList<QRect> out;
            for (QAction* a : toolbar->actions())
                if (QWidget* w = toolbar->widgetForAction(a)) out << w->geometry();
            return out;
        };
        QTRY_VERIFY(!places().isEmpty());
        const QList<QRect> empty = places();
        window_->undoStack()->push(new NamedEdit(QStringLiteral("Change horizon event")));
        QCoreApplication::processEvents();
        QCOMPARE(places(), empty);
        window_->undoStack()->push(new NamedEdit(QStringLiteral("Paint 412 picks")));
        window_->actions().undo->trigger();
        QCoreApplication::processEvents();
        QCOMPARE(places(), empty);
        QVERIFY2(
            window_->actions().undo->toolTip().contains(QStringLiteral("Change horizon event")),
            qPrintable(window_->actions().undo->toolTip()));
        QVERIFY2(window_->actions().redo->toolTip().contains(QStringLiteral("Paint 412 picks")),
                 qPrintable(window_->actions().redo->toolTip()));
    }

    // Defect 4: the toolbar's "3D View…" button only exported an image; it says so now.
    void theExportButtonSaysItExports() {
        auto* toolbar = window_->findChild<QToolBar*>(QStringLiteral("mainToolBar"));
        auto* button =
            qobject_cast<QToolButton*>(toolbar->widgetForAction(window_->actions().export3d));
        QVERIFY(button);
        QVERIFY2(button->text().contains(QStringLiteral("Export")), qPrintable(button->text()));
        QVERIFY2(button->text().contains(QStringLiteral("3D")), qPrintable(button->text()));
    }

    // Issue "Daily-use defects" 2.6: the F3 crossline view showed a horizontal scroll bar at
    // 100 % that scrolled nothing. At 100 % (fit) no view shows a bar, at any window size.
    void noScrollBarsAtTheFittedZoom() {
        const auto f3 = test::qtDataDir() / "f3.sgy";
        PENUMBRA_QT_REQUIRE_DATA(f3);
        QVERIFY(openImported(f3, "daily-use-f3-bars"));
        for (int width = 1100; width <= 1900; width += 23) {
            window_->resize(width, 700 + (width % 200));
            QCoreApplication::processEvents();
            for (SliceAxis axis : {SliceAxis::Inline, SliceAxis::Crossline, SliceAxis::Time}) {
                SliceView* view = window_->sliceDock(axis)->view();
                QVERIFY2(!view->scrollBarsShown(),
                         qPrintable(QStringLiteral("%1 view %2 × %3 in a %4 px window")
                                        .arg(QString::fromLatin1(axisName(axis)))
                                        .arg(view->width())
                                        .arg(view->height())
                                        .arg(width)));
            }
        }
    }

    // Defect 5: after importing F3 the crossline dock was so narrow that its slider collapsed to
    // a bare handle. Every slice dock keeps a usable slider and its go-to box.
    void sliceDocksKeepTheirSlidersAfterImportingF3() {
        const auto f3 = test::qtDataDir() / "f3.sgy";
        PENUMBRA_QT_REQUIRE_DATA(f3);
        QVERIFY(openImported(f3, "daily-use-f3"));
        QCoreApplication::processEvents();
        for (SliceAxis axis : {SliceAxis::Inline, SliceAxis::Crossline, SliceAxis::Time}) {
            SliceDock* dock = window_->sliceDock(axis);
            QTRY_VERIFY(dock->slider()->isVisible());
            QVERIFY2(dock->slider()->width() >= 100,
                     qPrintable(QStringLiteral("%1: slider %2 px in a %3 px dock")
                                    .arg(QString::fromLatin1(axisName(axis)))
                                    .arg(dock->slider()->width())
                                    .arg(dock->width())));
            QVERIFY(dock->goToBox()->isVisible());
            QVERIFY(dock->goToBox()->width() >= dock->goToBox()->minimumSizeHint().width());
        }
        QCOMPARE(window_->sliceDock(SliceAxis::Crossline)->goToBox()->value(), 875 + 9);
    }

    // Defect 6: the curve editor's minimum label hid its minus sign under the first control
    // point (both ends read "6049"). The scale sits under the colour strip, clear of every point.
    void transferFunctionScaleShowsItsSignClearOfThePoints() {
        TransferFunctionCurve* editor = window_->transferFunctionDock()->editor();
        const TransferFunction& tf = window_->session()->transferFunction();
        QVERIFY(tf.valueMin < 0 && tf.valueMax > 0);
        const auto labels = editor->valueLabels();
        QVERIFY(labels.size() >= 2);
        QCOMPARE(labels[0].text,
                 QString::number(tf.valueMin, 'g', 4).replace(QLatin1Char('-'), QChar(0x2212)));
        QVERIFY(labels[0].text.startsWith(QChar(0x2212)));
        QCOMPARE(labels[1].text, QString::number(tf.valueMax, 'g', 4));
        for (const auto& label : labels) {
            QVERIFY2(editor->rect().contains(label.rect.toAlignedRect()), qPrintable(label.text));
            // Points are drawn 4 px round; colour markers 5 px either side and 9 px up.
            for (int i = 0; i < static_cast<int>(tf.opacity.size()); ++i) {
                const QPointF p = editor->opacityPointPosition(i);
                QVERIFY2(!label.rect.intersects(QRectF(p - QPointF(5, 5), QSizeF(10, 10))),
                         qPrintable(label.text));
            }
            for (int i = 0; i < static_cast<int>(tf.colors.size()); ++i) {
                const QPointF p = editor->colorPointPosition(i);
                QVERIFY2(!label.rect.intersects(QRectF(p.x() - 6, p.y() - 20, 12, 20)),
                         qPrintable(label.text));
            }
        }
    }

    // Defect 10: on the base map the scale bar ran over the northing labels and the corner
    // labels were cut off at the right edge. Every text lies inside the map, none on another.
    void baseMapTextStaysInsideAndApart() {
        BaseMapView* map = window_->baseMapDock()->view();
        for (const QSize size : {QSize(300, 220), QSize(220, 180), QSize(480, 300)}) {
            map->resize(size);  // the dock's widget: sizes a user can drag the dock to
            const BaseMapView::Layout l = map->layout();
            QVERIFY(l.northings.size() >= 1 && l.eastings.size() >= 1);
            std::vector<std::pair<QString, QRectF>> texts;
            for (const auto& t : l.northings) texts.push_back({t.text, t.rect});
            for (const auto& t : l.eastings) texts.push_back({t.text, t.rect});
            for (const auto& t : l.corners) {
                QVERIFY2(l.plot.contains(t.rect), qPrintable(t.text));
                texts.push_back({t.text, t.rect});
            }
            texts.push_back({QStringLiteral("scale bar"), l.scaleBar});
            texts.push_back({QStringLiteral("north arrow"), l.northArrow});
            for (std::size_t i = 0; i < texts.size(); ++i) {
                QVERIFY2(QRectF(map->rect()).contains(texts[i].second),
                         qPrintable(texts[i].first + QStringLiteral(" leaves the map")));
                for (std::size_t j = i + 1; j < texts.size(); ++j)
                    QVERIFY2(!texts[i].second.intersects(texts[j].second),
                             qPrintable(texts[i].first + QStringLiteral(" on ") + texts[j].first));
            }
        }
    }

    // Issue "Beyond one volume and one horizon at a time" §4: contours on the base map. The dock's
    // "Contours" box draws the active horizon's contours at a round interval (or the one typed),
    // each fifth heavier and labelled inside the map; a dipping plane's contours are straight
    // lines at the expected traces, drawn where they should be.
    void baseMapShowsTheActiveHorizonsContours() {
        SurveySession* session = window_->session();
        session->insertHorizon(session->newHorizonEntry(QStringLiteral("Dipping")));
        Horizon h = session->horizon(0);
        // Z = 100 + 10·il ms: over 40 inlines, 100 … 490 ms.
        for (int64_t il = 0; il < h.grid.inlines; ++il)
            for (int64_t xl = 0; xl < h.grid.crosslines; ++xl)
                h.grid.set(il, xl, float(100.0 + 10.0 * double(il)), HorizonCell::Tracked);
        session->setHorizon(0, h);
        session->setActiveHorizon(0);
        BaseMapDock* dock = window_->baseMapDock();
        BaseMapView* map = dock->view();
        auto* shown = dock->findChild<QCheckBox*>(QStringLiteral("contoursShown"));
        auto* interval = dock->findChild<QDoubleSpinBox*>(QStringLiteral("contourInterval"));
        QVERIFY(shown && interval);
        QVERIFY(map->contours().empty());  // off by default
        shown->click();
        QVERIFY(map->contoursShown());
        QCOMPARE(map->contourInterval(), 50.0);            // about ten over 390 ms
        QCOMPARE(map->contours().size(), std::size_t(8));  // 100, 150, …, 450
        for (const ContourLevel& level : map->contours())
            for (const ContourSegment& seg : level.segments)
                QVERIFY(std::abs(seg.il0 - (level.value - 100.0) / 10.0) < 1e-9);
        // Labels on the index contours (multiples of 250 ms: 250), inside the plot.
        const auto labels = map->contourLabels();
        QVERIFY(!labels.empty());
        for (const auto& t : labels) {
            QCOMPARE(t.text, QStringLiteral("250"));
            QVERIFY(map->layout().plot.contains(t.rect));
        }
        // Drawn: the pixel on the 250 ms index contour (inline index 15, away from the current
        // inline's and crossline's lines and from the labels) is darker than the horizon's colour
        // between two contours (index 17.5), on a map large enough to tell them apart.
        const Survey& sv = session->survey();
        auto pixelAt = [&](double il, double xl) {
            return map->toWidget(
                sv.transform.toXY(sv.inlines.lineAt(il), sv.crosslines.lineAt(xl)));
        };
        map->resize(900, 800);
        const QImage shot = map->grab().toImage();
        const QPoint on = pixelAt(15.0, 4.0).toPoint(), off = pixelAt(17.5, 4.0).toPoint();
        QVERIFY2((on - off).manhattanLength() >= 8, "the map is too small to tell");
        QVERIFY2(qGray(shot.pixel(on)) + 40 < qGray(shot.pixel(off)),
                 qPrintable(QStringLiteral("%1 against %2")
                                .arg(qGray(shot.pixel(on)))
                                .arg(qGray(shot.pixel(off)))));
        // A typed interval: every 100 ms, 100 … 400.
        interval->setValue(100.0);
        QCOMPARE(map->contourInterval(), 100.0);
        QCOMPARE(map->contours().size(), std::size_t(4));
        // Off again: nothing.
        shown->click();
        QVERIFY(map->contours().empty());
    }

    // Issue "Beyond one volume and one horizon at a time" §4: the base map shows the isochron from
    // the active horizon down to another, with its legend and contours, and exports it as a grid
    // that reads back as the thickness.
    void baseMapShowsAnIsochronAndExportsIt() {
        SurveySession* session = window_->session();
        session->insertHorizon(session->newHorizonEntry(QStringLiteral("Top")));
        session->insertHorizon(session->newHorizonEntry(QStringLiteral("Base")));
        Horizon top = session->horizon(0), base = session->horizon(1);
        // Top flat at 100 ms, base at 100 + 5·il ms: the thickness 5·il, 0 … 195 ms.
        for (int64_t il = 0; il < top.grid.inlines; ++il)
            for (int64_t xl = 0; xl < top.grid.crosslines; ++xl) {
                top.grid.set(il, xl, 100.0f, HorizonCell::Tracked);
                base.grid.set(il, xl, float(100.0 + 5.0 * double(il)), HorizonCell::Tracked);
            }
        session->setHorizon(0, top);
        session->setHorizon(1, base);
        session->setActiveHorizon(0);
        BaseMapDock* dock = window_->baseMapDock();
        BaseMapView* map = dock->view();
        auto* choice = dock->findChild<QComboBox*>(QStringLiteral("mapContent"));
        QVERIFY(choice);
        QCOMPARE(choice->count(), 3);  // the horizon itself, then an isochron to each
        QCOMPARE(map->legendEnds().first, QStringLiteral("100 ms"));  // the flat top's Z
        choice->setCurrentIndex(2);
        emit choice->activated(2);
        QCOMPARE(map->isochronBase(), 1);
        QCOMPARE(map->mapTitle(), QStringLiteral("Isochron Top → Base"));
        QCOMPARE(map->legendEnds(),
                 std::make_pair(QStringLiteral("0 ms"), QStringLiteral("195 ms")));
        QVERIFY(!map->horizonImage().isNull());
        // Thin in the first depth colour, thick in the last.
        const QImage& image = map->horizonImage();
        const auto thin = depthColour(0.0), thick = depthColour(1.0);
        QCOMPARE(QColor(image.pixel(3, 0)).rgb() & 0xffffff,
                 qRgb(thin[0], thin[1], thin[2]) & 0xffffff);
        QCOMPARE(QColor(image.pixel(3, image.height() - 1)).rgb() & 0xffffff,
                 qRgb(thick[0], thick[1], thick[2]) & 0xffffff);
        // Contours of the thickness: every 20 ms (auto for 195 ms), along the inlines.
        dock->findChild<QCheckBox*>(QStringLiteral("contoursShown"))->click();
        QVERIFY(!map->contours().empty());
        for (const ContourLevel& level : map->contours())
            for (const ContourSegment& seg : level.segments)
                QVERIFY(std::abs(seg.il0 - level.value / 5.0) < 1e-9);
        // Exported as ZMAP+, read back: the thickness at the grid's nodes.
        const auto file = test::qtScratchDir("daily-use-isochron") / "isochron.zmap";
        QCOMPARE(dock->exportMap(QString::fromStdString(file.string())), QString());
        const MapGrid grid = readMapGrid(file, MapGridFormat::ZmapPlus);
        QCOMPARE(QString::fromStdString(grid.name), QStringLiteral("Isochron Top → Base"));
        const HorizonGrid back = horizonFromMapGrid(grid, session->survey());
        int compared = 0;
        for (int64_t il = 1; il + 1 < back.inlines; ++il)
            for (int64_t xl = 1; xl + 1 < back.crosslines; ++xl)
                if (back.defined(il, xl)) {
                    // Bilinear twice over a plane: the plane itself, to float rounding.
                    QVERIFY(std::abs(back.at(il, xl) - 5.0 * double(il)) < 1e-3);
                    ++compared;
                }
        QVERIFY(compared > back.inlines * back.crosslines / 2);
        // Back to the horizon itself.
        choice->setCurrentIndex(0);
        emit choice->activated(0);
        QCOMPARE(map->mapTitle(), QStringLiteral("Top"));
        QCOMPARE(map->legendEnds().first, QStringLiteral("100 ms"));
    }

    // Issue "Beyond one volume and one horizon at a time" §3: a line drawn on the base map (clicks,
    // then a double-click) becomes an undoable line, its dock shows the section along it, and
    // where the line passes through a survey trace the section's trace is that trace.
    void drawingALineOnTheBaseMapShowsItsSection() {
        SurveySession* session = window_->session();
        BaseMapDock* mapDock = window_->baseMapDock();
        BaseMapView* map = mapDock->view();
        auto* draw = mapDock->findChild<QToolButton*>(QStringLiteral("drawLine"));
        QVERIFY(draw);
        map->resize(700, 600);
        const Survey& sv = session->survey();
        auto pixelAt = [&](double il, double xl) {
            return map->toWidget(sv.transform.toXY(sv.inlines.lineAt(il), sv.crosslines.lineAt(xl)))
                .toPoint();
        };
        draw->click();
        QVERIFY(map->drawing());
        QTest::mouseClick(map, Qt::LeftButton, Qt::NoModifier, pixelAt(3, 2));
        QTest::mouseClick(map, Qt::LeftButton, Qt::NoModifier, pixelAt(30, 20));
        QCOMPARE(map->drawnNodes().size(), std::size_t(2));
        QTest::mouseDClick(map, Qt::LeftButton, Qt::NoModifier, pixelAt(12, 33));
        QVERIFY(!map->drawing());
        QVERIFY(!draw->isChecked());
        QCOMPARE(session->lineCount(), 1);
        QCOMPARE(session->activeLine(), 0);
        const ArbitraryLine drawn = session->line(0);
        QCOMPARE(drawn.nodes.size(), std::size_t(3));
        // Each node where it was clicked, to within the pixel a click is rounded to.
        const double pixelInLines =
            1.0 / (map->toWidget(sv.transform.toXY(sv.inlines.lineAt(1), 0)) -
                   map->toWidget(sv.transform.toXY(sv.inlines.lineAt(0), 0)))
                      .manhattanLength();
        QVERIFY(std::abs(sv.inlines.indexOf(drawn.nodes[1].inlineNumber) - 30) < 2 * pixelInLines);
        QVERIFY(std::abs(sv.crosslines.indexOf(drawn.nodes[1].crosslineNumber) - 20) <
                2 * pixelInLines);
        auto* lineDock = window_->workspace().lineDock();
        QVERIFY(lineDock->isVisible());
        LineView* view = lineDock->view();
        QVERIFY(view->section());
        QCOMPARE(view->image().width(), static_cast<int>(view->section()->path.traces.size()));
        QCOMPARE(view->image().height(), sv.z.count);
        QCOMPARE(view->nodeLabels().size(), std::size_t(3));
        // Nodes closer than their labels are wide (the last two here, in a narrow dock): the
        // labels do not overlap.
        view->resize(260, 300);
        const auto labels = view->nodeLabels();
        QVERIFY(!labels[0].box.isEmpty());
        // Centred over their traces, as they were drawn before, two of them would overlap.
        bool centredOverlap = false;
        for (std::size_t i = 1; i < labels.size(); ++i) {
            const double w = labels[i].box.isEmpty() ? 0.0 : labels[i].box.width();
            const double previous = labels[i - 1].box.width();
            centredOverlap =
                centredOverlap || std::abs(labels[i].x - labels[i - 1].x) < (w + previous) / 2;
        }
        QVERIFY(centredOverlap);
        for (std::size_t i = 1; i < labels.size(); ++i)
            for (std::size_t j = 0; j < i; ++j)
                QVERIFY2(labels[i].box.isEmpty() || !labels[i].box.intersects(labels[j].box),
                         qPrintable(labels[i].text + QStringLiteral(" over ") + labels[j].text));
        // Undo takes the line away, redo brings it back.
        window_->workspace().undoStack()->undo();
        QCOMPARE(session->lineCount(), 0);
        QVERIFY(!view->section());
        QVERIFY(!view->emptyReason().isEmpty());
        window_->workspace().undoStack()->redo();
        QCOMPARE(session->line(0), drawn);

        // Typed nodes on the survey's traces: the section's trace at a node is the survey's.
        const QString typed = QStringLiteral("%1 %2\n%3 %4\n")
                                  .arg(sv.inlines.lineAt(5))
                                  .arg(sv.crosslines.lineAt(4))
                                  .arg(sv.inlines.lineAt(25))
                                  .arg(sv.crosslines.lineAt(30));
        QCOMPARE(
            lineDock->addLineFromText(QStringLiteral("Typed"), typed, LineColumns::InlineCrossline),
            QString());
        QCOMPARE(session->activeLine(), 1);
        QCOMPARE(lineDock->lineChoice()->currentText(), QStringLiteral("Typed"));
        const auto section = view->section();
        QVERIFY(section);
        std::vector<float> trace(static_cast<std::size_t>(sv.z.count));
        for (int node = 0; node < 2; ++node) {
            const int column = section->path.nodeTraces[static_cast<std::size_t>(node)];
            session->volume().readTrace(node ? 25 : 5, node ? 30 : 4, trace.data());
            for (int z = 0; z < sv.z.count; ++z)
                QCOMPARE(section->section.at(column, z), trace[static_cast<std::size_t>(z)]);
        }
        QCOMPARE(view->nodeLabels()[1].text,
                 QStringLiteral("%1/%2").arg(sv.inlines.lineAt(25)).arg(sv.crosslines.lineAt(30)));
        // A typing error names the row; nothing is added.
        const QString problem =
            lineDock->addLineFromText(QStringLiteral("Bad"), QStringLiteral("100 300\n100 abc\n"),
                                      LineColumns::InlineCrossline);
        QVERIFY2(problem.contains(QStringLiteral("row 2")), qPrintable(problem));
        QCOMPARE(session->lineCount(), 2);
        // Export and import again: the same nodes.
        const auto file = test::qtScratchDir("daily-use-lines") / "typed.txt";
        QCOMPARE(lineDock->exportActiveLine(QString::fromStdString(file.string()),
                                            LineColumns::InlineCrossline),
                 QString());
        QCOMPARE(lineDock->importLine(QString::fromStdString(file.string()),
                                      LineColumns::InlineCrossline),
                 QString());
        QCOMPARE(session->lineCount(), 3);
        QCOMPARE(session->line(2).nodes, session->line(1).nodes);
        // The base map draws the active line: a pixel on it (a third of the way along) is its
        // orange, where the plain map is blue-grey.
        map->resize(700, 600);
        session->setActiveLine(1);
        const QImage shot = map->grab().toImage();
        const QPoint along = pixelAt(5 + 20.0 / 3, 4 + 26.0 / 3);
        const QColor c = shot.pixelColor(along);
        QVERIFY2(c.red() > 180 && c.blue() < 120,
                 qPrintable(QStringLiteral("%1,%2,%3").arg(c.red()).arg(c.green()).arg(c.blue())));
    }

    // With picking on, a click on the line's section adds a seed to the active horizon at the
    // nearest survey trace, snapped to the event as on the other sections; undo takes it back.
    void pickingOnAnArbitraryLine() {
        SurveySession* session = window_->session();
        const Survey& sv = session->survey();
        session->insertHorizon(session->newHorizonEntry(QStringLiteral("On the line")));
        session->insertLine({"Picked",
                             {{sv.inlines.lineAt(5), sv.crosslines.lineAt(4)},
                              {sv.inlines.lineAt(25), sv.crosslines.lineAt(30)}}});
        auto* lineDock = window_->workspace().lineDock();
        lineDock->show();
        LineView* view = lineDock->view();
        view->resize(900, 400);
        QVERIFY(view->section());
        session->setPickingEnabled(true);
        const int column = view->section()->path.nodeTraces[1];
        const QPoint at = view->positionOf(column, 20).toPoint();
        const auto point = view->pointAt(at);
        QVERIFY(point);
        QVERIFY(std::abs(point->il - 25) < 0.5 && std::abs(point->xl - 30) < 0.5);
        // What the inline and crossline views' rule gives at that point.
        Horizon expected = session->horizon(0);
        QCOMPARE(
            pickSeed(*session, expected, *point, session->horizonEntry(0).tracker.searchWindow),
            PickOutcome::Picked);
        QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, at);
        const HorizonGrid& grid = session->horizon(0).grid;
        QVERIFY(grid.defined(25, 30));
        QCOMPARE(grid.at(25, 30), expected.grid.at(25, 30));
        QCOMPARE(window_->workspace().undoStack()->undoText(), QStringLiteral("Pick on line"));
        window_->workspace().undoStack()->undo();
        QVERIFY(!session->horizon(0).grid.defined(25, 30));
        // A drag paints a pick on each trace it crosses, as one undo step.
        QUndoStack* undo = window_->workspace().undoStack();
        const int steps = undo->index();
        QTest::mousePress(view, Qt::LeftButton, {}, view->positionOf(2, 20).toPoint());
        for (int c = 3; c <= 14; ++c) QTest::mouseMove(view, view->positionOf(c, 20).toPoint());
        QTest::mouseRelease(view, Qt::LeftButton, {}, view->positionOf(14, 20).toPoint());
        QCOMPARE(undo->index(), steps + 1);
        QVERIFY(undo->undoText().startsWith(QStringLiteral("Paint")));
        // The seeds the same rule gives at the stroke's points, one per trace.
        Horizon simulated = session->horizon(0);
        simulated.seeds.clear();
        for (int c = 2; c <= 14; ++c)
            pickSeed(*session, simulated, *view->pointAt(view->positionOf(c, 20).toPoint()),
                     session->horizonEntry(0).tracker.searchWindow);
        const std::size_t painted = session->horizon(0).seeds.size();
        QCOMPARE(painted, simulated.seeds.size());
        QVERIFY2(painted >= 3, qPrintable(QString::number(painted)));
        // Ctrl+click on a painted seed removes it (and its cell), nothing else.
        const HorizonPick seed = session->horizon(0).seeds[painted / 2];
        const double il = sv.inlines.indexOf(seed.il), xl = sv.crosslines.indexOf(seed.xl);
        int seedColumn = -1;
        const auto& traces = view->section()->path.traces;
        for (std::size_t c = 0; c < traces.size() && seedColumn < 0; ++c)
            if (std::abs(traces[c].il - il) <= 0.5 && std::abs(traces[c].xl - xl) <= 0.5)
                seedColumn = static_cast<int>(c);
        QVERIFY(seedColumn >= 0);
        QTest::mouseClick(view, Qt::LeftButton, Qt::ControlModifier,
                          view->positionOf(seedColumn, sv.z.indexOf(seed.z)).toPoint());
        QCOMPARE(session->horizon(0).seeds.size(), painted - 1);
        QVERIFY(!session->horizon(0).grid.defined(std::lround(il), std::lround(xl)));
        QCOMPARE(undo->undoText(), QStringLiteral("Remove pick"));
    }

    // Lines are saved with the project and come back as they were, the chosen one too.
    void linesAreSavedAndReopened() {
        SurveySession* session = window_->session();
        const Survey& sv = session->survey();
        session->insertLine({"North-south",
                             {{sv.inlines.lineAt(2), sv.crosslines.lineAt(3)},
                              {sv.inlines.lineAt(35.5), sv.crosslines.lineAt(3)}}});
        session->insertLine({"Dog-leg",
                             {{sv.inlines.lineAt(1), sv.crosslines.lineAt(1)},
                              {sv.inlines.lineAt(20), sv.crosslines.lineAt(30)},
                              {sv.inlines.lineAt(39), sv.crosslines.lineAt(2.25)}}});
        session->setActiveLine(0);
        const auto manifest = test::qtScratchDir("daily-use-lines-reopen") / "lines.penumbra";
        QVERIFY(window_->saveProjectAs(QString::fromStdString(manifest.string())));
        const std::vector<ArbitraryLine> saved{session->line(0), session->line(1)};
        test::closeWorkspace(window_);
        test::openWorkspace(window_, manifest, {1366, 700});
        SurveySession* reopened = window_->session();
        QCOMPARE(reopened->lineCount(), 2);
        QCOMPARE(reopened->line(0), saved[0]);
        QCOMPARE(reopened->line(1), saved[1]);
        QCOMPARE(reopened->activeLine(), 0);
        QVERIFY(window_->workspace().lineDock()->view()->section());
        QVERIFY(!window_->isProjectModified());
    }

    // Issue "Beyond one volume and one horizon at a time" §1: Analysis ▸ Compute Attribute runs
    // with progress into a new dataset beside the survey; a cancel leaves no half volume, and a
    // dataset that was there stays as it was.
    void computingAnAttributeShowsProgressAndCancels() {
        namespace fs = std::filesystem;
        QVERIFY(window_->workspace().actions().computeAttribute);
        AttributeDialog dialog(dataset_, window_.get());
        // The default folder: beside the survey's, named after it and the attribute.
        const fs::path beside = dataset_.parent_path() / (dataset_.filename().string() + "-");
        QCOMPARE(dialog.outputEdit()->text(), QString::fromStdString(beside.string() + "envelope"));
        QVERIFY(!dialog.windowBox()->isEnabled());
        dialog.kindBox()->setCurrentIndex(dialog.kindBox()->findText(QStringLiteral("Semblance")));
        QVERIFY(dialog.windowBox()->isEnabled());
        QCOMPARE(dialog.outputEdit()->text(),
                 QString::fromStdString(beside.string() + "semblance"));
        const fs::path out = test::qtScratchDir("daily-use-attribute") / "semblance";
        dialog.outputEdit()->setText(QString::fromStdString(out.string()));
        std::vector<double> steps;
        connect(&dialog, &AttributeDialog::progressed, this, [&](double f) { steps.push_back(f); });
        QVERIFY(dialog.runCompute());
        QVERIFY2(steps.size() >= 5, qPrintable(QString::number(steps.size())));
        QVERIFY(std::is_sorted(steps.begin(), steps.end()));
        QCOMPARE(dialog.written(), std::optional<fs::path>(out));
        const Dataset semblance = openDataset(out);
        QCOMPARE(semblance.volume.shape(), openDataset(dataset_).volume.shape());
        for (int64_t i = 0; i < semblance.volume.shape().voxelCount(); i += 97) {
            const float v = semblance.volume.f32()[i];
            QVERIFY2(v >= 0.0f && v <= 1.0f + 1e-6f, qPrintable(QString::number(v)));
        }
        const auto sizeBefore = fs::file_size(out / kStoreFileName);
        // Again as the envelope over it, cancelled a tenth of the way: asked first, then nothing.
        dialog.kindBox()->setCurrentIndex(0);
        dialog.outputEdit()->setText(QString::fromStdString(out.string()));
        int asked = 0;
        dialog.setAskReplace([&](const QString&) { return ++asked, true; });
        dialog.setProgressObserver([](double f) { return f < 0.1; });
        QVERIFY(!dialog.runCompute());
        QCOMPARE(asked, 1);
        QCOMPARE(fs::file_size(out / kStoreFileName), sizeBefore);
        QVERIFY(readTextFile(out / kAttributeFileName).find("semblance") != std::string::npos);
        for (const auto& entry : fs::directory_iterator(out.parent_path()))
            QCOMPARE(QString::fromStdString(entry.path().filename().string()),
                     QStringLiteral("semblance"));  // no staging folder left behind
    }

    // Defect 9: "Colour by: Depth" was offered on a time survey.
    void horizonColouringNamesTheSurveysZ() {
        auto* colouring =
            window_->horizonsDock()->findChild<QComboBox*>(QStringLiteral("horizonColouring"));
        QVERIFY(colouring);
        QCOMPARE(window_->session()->survey().z.domain, ZDomain::Time);
        QCOMPARE(colouring->itemText(0), QStringLiteral("Time"));
        for (int i = 0; i < colouring->count(); ++i)
            QVERIFY2(!colouring->itemText(i).contains(QStringLiteral("Depth")),
                     qPrintable(colouring->itemText(i)));
    }

    // Issue "Daily-use defects" 3.7: a frame that could not be rendered (a damaged brick of a
    // streamed survey) left the view saying "interactive" and refining for ever. The view and
    // the status bar say why, until a frame succeeds.
    void aFailedRenderIsSaidOnTheViewAndInTheStatusBar() {
        View3D* view = window_->view3D();
        QVERIFY(test::waitForFinalFrame(view, 0));
        SurveySession* session = window_->session();
        const render::RenderParams good = session->renderParams();
        render::RenderParams bad = good;
        bad.coneAngleDegrees = 95.0f;  // refused by the renderer: a frame that fails
        session->setRenderParams(bad);
        QTRY_VERIFY(!view->renderFailure().isEmpty());
        QVERIFY2(view->renderFailure().contains(QStringLiteral("cone angle")),
                 qPrintable(view->renderFailure()));
        QVERIFY(!view->refining());
        QTRY_VERIFY(
            window_->statusBar()->currentMessage().contains(QStringLiteral("cannot render")));
        session->setRenderParams(good);
        QVERIFY(test::waitForFinalFrame(view, view->framesShown()));
        QVERIFY(view->renderFailure().isEmpty());
    }

    // Issue "Daily-use defects" 2.1: "3D and map colour by: Amplitude along it" recoloured the
    // horizon in 3D but the base map kept its time colours and its time legend. The map now draws
    // the 3D view's colours, and its legend the transfer function's amplitude range.
    void baseMapFollowsTheHorizonColouring() {
        SurveySession* session = window_->session();
        session->insertHorizon(session->newHorizonEntry(QStringLiteral("Flat")));
        Horizon h = session->horizon(0);
        for (int64_t il = 0; il < h.grid.inlines; ++il)
            for (int64_t xl = 0; xl < h.grid.crosslines; ++xl)
                h.grid.set(il, xl, float(session->survey().z.valueAt(10.0 + 0.2 * double(il))),
                           HorizonCell::Tracked);
        session->setHorizon(0, h);
        session->setActiveHorizon(0);
        auto* map = window_->baseMapDock()->findChild<BaseMapView*>(QStringLiteral("baseMapView"));
        QVERIFY(map);
        const QImage byTime = map->horizonImage();
        QVERIFY(!byTime.isNull());
        QVERIFY(map->legendEnds().first.endsWith(QStringLiteral(" ms")));
        auto* colouring =
            window_->horizonsDock()->findChild<QComboBox*>(QStringLiteral("horizonColouring"));
        colouring->setCurrentIndex(1);
        QCOMPARE(session->horizonColouring(), SurveySession::HorizonColouring::Amplitude);
        const QImage byAmplitude = map->horizonImage();
        QVERIFY(byAmplitude != byTime);
        const auto data = session->surfaceData(session->horizonEntry(0));
        for (const auto& [il, xl] : {std::pair{0, 0}, {5, 7}, {20, 30}}) {
            const uint8_t* c = data->colours.data() + 3 * h.grid.index(il, xl);
            QCOMPARE(byAmplitude.pixel(xl, il), qRgba(c[0], c[1], c[2], 230));
        }
        const TransferFunction& tf = session->transferFunction();
        QCOMPARE(map->legendEnds(), std::pair(QString::number(tf.valueMin, 'g', 4),
                                              QString::number(tf.valueMax, 'g', 4)));
    }

    // Issue "Daily-use defects" 2.2: face-on to the inlines (Ctrl+1), which run north here, the
    // compass pointed east (right), and a small orbit flipped it west: it was north projected on
    // the screen, which the view looks along. The compass is now horizontal and turns with the
    // view's azimuth alone: straight ahead (up) there, as in the top view of the same azimuth,
    // steady under a small orbit, and a quarter turn away in the crossline view.
    void compassPointsAheadInTheInlineView() {
        View3D* view = window_->view3D();
        const auto& a = window_->actions();
        a.viewTop->trigger();
        const QPointF top = view->northArrow().value();
        QVERIFY2(top.y() < -0.95, qPrintable(QStringLiteral("top view: %1, %2")
                                                 .arg(top.x())
                                                 .arg(top.y())));  // inlines run north: up
        a.viewInline->trigger();
        const QPointF faceOn = view->northArrow().value();
        QVERIFY2(QPointF::dotProduct(faceOn, top) > 0.999,
                 qPrintable(QStringLiteral("inline view: %1, %2").arg(faceOn.x()).arg(faceOn.y())));
        render::Camera camera = window_->session()->camera();
        for (const float degrees : {-4.0f, 4.0f}) {
            render::Camera turned = camera;
            turned.orbit(degrees, 2.0f);
            window_->session()->setCamera(turned);
            QVERIFY(QPointF::dotProduct(view->northArrow().value(), faceOn) > 0.99);
        }
        a.viewCrossline->trigger();
        QVERIFY(std::abs(QPointF::dotProduct(view->northArrow().value(), faceOn)) < 0.05);
    }

    // Defect 13: the readout showed fractional crosslines (884.37). It shows the nearest trace's
    // line numbers, and the X/Y of the point itself.
    void readoutShowsTheNearestTraceAndTheExactPosition() {
        SliceView* inlineView = window_->sliceDock(SliceAxis::Inline)->view();
        window_->session()->setIndex(SliceAxis::Inline, 2);
        // 30 % of the way from crossline index 3 to 4, i.e. XL 303.3 (the synthetic XLs start at
        // 300, step 1); the nearest trace is XL 303.
        hover(inlineView, inlineView->positionOf(3.3, 10.0));
        const SurveyInfoDock* info = window_->surveyInfoDock();
        QTRY_VERIFY(info->field(QStringLiteral("XL")) != QStringLiteral("–"));
        QCOMPARE(info->field(QStringLiteral("IL")), QStringLiteral("102"));
        QCOMPARE(info->field(QStringLiteral("XL")), QStringLiteral("303"));
        const SurveyPoint cursor = *window_->session()->cursor();
        const Survey& s = window_->session()->survey();
        const XY exact =
            s.transform.toXY(s.inlines.lineAt(cursor.il), s.crosslines.lineAt(cursor.xl));
        QVERIFY(std::abs(cursor.xl - 3.0) > 0.1);  // the mouse is between traces
        // Two decimals: the readout is exact to 0.005 m.
        QVERIFY2(std::abs(info->field(QStringLiteral("X")).toDouble() - exact.x) <= 0.005,
                 qPrintable(info->field(QStringLiteral("X"))));
        QVERIFY2(std::abs(info->field(QStringLiteral("Y")).toDouble() - exact.y) <= 0.005,
                 qPrintable(info->field(QStringLiteral("Y"))));
        const QString line = window_->cursorReadout()->text();
        QVERIFY2(line.contains(QStringLiteral("IL 102  XL 303")), qPrintable(line));
    }

    // Defect 14: longitude and MGRS needed horizontal scrolling in the readout: the dock could be
    // made narrower than its values. At its narrowest they still fit.
    void readoutFitsItsDockWithoutScrolling() {
        SurveyInfoDock* dock = window_->surveyInfoDock();
        window_->resizeDocks({dock}, {1}, Qt::Horizontal);
        QTRY_VERIFY(dock->width() < 400);
        SliceView* inlineView = window_->sliceDock(SliceAxis::Inline)->view();
        hover(inlineView, inlineView->positionOf(20.0, 10.0));
        const SurveyInfoDock* info = window_->surveyInfoDock();
        QTRY_VERIFY(info->field(QStringLiteral("MGRS")).startsWith(QStringLiteral("31U")));
        QCoreApplication::processEvents();
        auto* scroll = qobject_cast<QScrollArea*>(info->widget());
        QVERIFY(scroll);
        QTRY_COMPARE(scroll->horizontalScrollBar()->maximum(), 0);
        for (const char* name : {"Longitude", "Latitude", "MGRS", "X", "Y"}) {
            auto* label = scroll->widget()->findChild<QLabel*>(
                QStringLiteral("readout%1").arg(QString::fromLatin1(name)));
            QVERIFY2(label, name);
            // Issue "Daily-use defects" 2.10: latitude and longitude name their datum.
            if (QByteArray(name).startsWith('L')) {
                auto* form = qobject_cast<QFormLayout*>(label->parentWidget()->layout());
                QVERIFY(form);
                auto* title = qobject_cast<QLabel*>(form->labelForField(label));
                QVERIFY(title && title->text().endsWith(QStringLiteral("(WGS84)")));
            }
            const QRect inScroll(label->mapTo(scroll, QPoint(0, 0)), label->size());
            const int needed = label->fontMetrics().horizontalAdvance(label->text());
            QVERIFY2(
                label->width() >= needed && inScroll.left() + needed <= scroll->viewport()->width(),
                qPrintable(QStringLiteral("%1 needs %2 px, has %3 (ends at %4 of %5)")
                               .arg(QString::fromLatin1(name))
                               .arg(needed)
                               .arg(label->width())
                               .arg(inScroll.left() + needed)
                               .arg(scroll->viewport()->width())));
        }
    }

    // Defect 15: Help had only About. It lists every shortcut (the actions' and the views' own
    // keys and mouse gestures, slice zoom reset among them).
    void helpListsTheKeyboardShortcuts() {
        auto* shortcuts = window_->findChild<QAction*>(QStringLiteral("keyboard-shortcuts"));
        QVERIFY(shortcuts);
        QMenu* help = nullptr;
        for (QAction* a : window_->menuBar()->actions())
            if (a->menu() && a->menu()->actions().contains(shortcuts)) help = a->menu();
        QVERIFY(help);
        QVERIFY(help->title().contains(QStringLiteral("Help")));
        shortcuts->trigger();
        QWidget* dialog = window_->findChild<QWidget*>(QStringLiteral("keyboardShortcuts"));
        QVERIFY(dialog);
        QTRY_VERIFY(dialog->isVisible());
        QString text;
        for (QLabel* label : dialog->findChildren<QLabel*>()) text += label->text() + u'\n';
        for (QAction* a : window_->findChildren<QAction*>()) {
            if (a->shortcut().isEmpty()) continue;
            QVERIFY2(
                text.contains(a->shortcut().toString(QKeySequence::NativeText).toHtmlEscaped()),
                qPrintable(a->objectName() + QStringLiteral(" ") + a->shortcut().toString()));
        }
        for (const char* gesture : {"PgUp", "Double-click", "Wheel"})
            QVERIFY2(text.contains(QLatin1String(gesture)), gesture);
        // Issue "Daily-use defects" 2.10: Ctrl+E is listed by its menu path, as the menu says it.
        QVERIFY2(text.contains(QStringLiteral("Export Image ▸ 3D View")), qPrintable(text));
        shortcuts->trigger();  // the same dialog again, not a second one
        QCOMPARE(window_->findChildren<QWidget*>(QStringLiteral("keyboardShortcuts")).size(), 1);
        // Each slice dock shows its zoom and has a Fit button that says the double-click does it.
        SliceDock* dock = window_->sliceDock(SliceAxis::Inline);
        auto* fit = dock->findChild<QToolButton*>(QStringLiteral("inlineFit"));
        QVERIFY(fit);
        QVERIFY2(fit->toolTip().contains(QStringLiteral("Double-click")),
                 qPrintable(fit->toolTip()));
        auto* zoom = dock->findChild<QLabel*>(QStringLiteral("inlineZoom"));
        QVERIFY(zoom);
        QCOMPARE(zoom->text(), QStringLiteral("100 %"));
        SliceView* view = dock->view();
        turnWheel(view, 3);
        QVERIFY(view->zoom() > 1.5);
        QCOMPARE(zoom->text(), QStringLiteral("%1 %").arg(std::lround(view->zoom() * 100)));
        QTest::mouseClick(fit, Qt::LeftButton);
        QCOMPARE(view->zoom(), 1.0);
        QCOMPARE(zoom->text(), QStringLiteral("100 %"));
    }

    // Defect 12: the slice colour map and clip were not saved in the project. They are, with
    // the rest of the section display, and every slice view shows them again on reopening.
    void sliceColourMapAndClipSurviveSaveAndReopen() {
        const auto manifest = test::qtScratchDir("daily-use-display") / "display.penumbra";
        SectionDisplayDock* dock = window_->sectionDisplayDock();
        dock->colormapBox()->setCurrentIndex(dock->colormapBox()->findText(QStringLiteral("Grey")));
        dock->clipBox()->setValue(2.5);
        QCOMPARE(window_->session()->sectionDisplay().colormap, SeismicColormap::Grey);
        QVERIFY(window_->saveProjectAs(QString::fromStdString(manifest.string())));
        window_->close();
        window_ = std::make_unique<MainWindow>(render::Backend::Cpu);
        QVERIFY(window_->openProject(QString::fromStdString(manifest.string())));
        QCOMPARE(window_->session()->sectionDisplay().colormap, SeismicColormap::Grey);
        QCOMPARE(window_->session()->sectionDisplay().clipPercentile, 2.5);
        QCOMPARE(window_->sectionDisplayDock()->colormapBox()->currentText(),
                 QStringLiteral("Grey"));
        QCOMPARE(window_->sectionDisplayDock()->clipBox()->value(), 2.5);
        for (SliceAxis axis : {SliceAxis::Inline, SliceAxis::Crossline, SliceAxis::Time}) {
            const QImage& image = window_->sliceDock(axis)->view()->image();
            for (const QPoint p : {QPoint(0, 0), QPoint(image.width() / 2, image.height() / 3)}) {
                const QRgb c = image.pixel(p);
                QVERIFY2(qRed(c) == qGreen(c) && qGreen(c) == qBlue(c), axisName(axis));
            }
        }
    }

    // Issue "Daily-use defects" 2.9: a colour map or clip change did not mark the project as
    // modified, yet Quit wrote it silently. Display changes are edits: the title marks them,
    // Quit asks, and Discard leaves the project file as it was saved.
    void displayChangesAreEditsThatCloseAsksAbout() {
        const auto manifest = test::qtScratchDir("daily-use-display-edit") / "display.penumbra";
        QVERIFY(window_->saveProjectAs(QString::fromStdString(manifest.string())));
        const std::string saved = [&] {
            std::ifstream in(manifest);
            return std::string(std::istreambuf_iterator<char>(in), {});
        }();
        QVERIFY(!window_->isProjectModified());
        SectionDisplayDock* dock = window_->sectionDisplayDock();
        dock->colormapBox()->setCurrentIndex(dock->colormapBox()->findText(QStringLiteral("Grey")));
        QVERIFY(window_->isProjectModified());
        QVERIFY(window_->isWindowModified());  // the title's [*]
        dock->colormapBox()->setCurrentIndex(0);
        dock->clipBox()->setValue(dock->clipBox()->value() + 1.0);
        QVERIFY(window_->isProjectModified());
        QStringList asked;
        window_->setPromptHandler([&](MainWindow::Prompt prompt, const QString&) {
            asked << QString::number(static_cast<int>(prompt));
            return QMessageBox::Discard;
        });
        QVERIFY(window_->close());
        QCOMPARE(asked, QStringList{
                            QString::number(static_cast<int>(MainWindow::Prompt::UnsavedChanges))});
        std::ifstream in(manifest);
        QCOMPARE(std::string(std::istreambuf_iterator<char>(in), {}), saved);
    }

    // Defect 11: a corrupt project or a missing dataset on the command line showed an error and
    // then the app exited; cancelling "Locate volume" exited silently. The error is shown, and
    // the demo survey opens in its place with a line that says so.
    void aFileThatDoesNotOpenAtStartLeavesTheDemoOpen() {
        namespace fs = std::filesystem;
        const fs::path dir = test::qtScratchDir("daily-use-start");
        const fs::path demo = test::makeSyntheticDataset(dir / "demo", 20, 18, 32, 11);
        { std::ofstream(dir / "corrupt.penumbra") << "{ \"format\": \"penumbra-project\", "; }
        fs::copy(dataset_, dir / "volume", fs::copy_options::recursive);
        {
            MainWindow saving(render::Backend::Cpu);
            QVERIFY(saving.openPath(QString::fromStdString((dir / "volume").string())));
            QVERIFY(
                saving.saveProjectAs(QString::fromStdString((dir / "moved.penumbra").string())));
            saving.projectController()->close();
        }
        fs::remove_all(dir / "volume");
        const std::pair<fs::path, const char*> cases[] = {
            {dir / "corrupt.penumbra", "corrupt.penumbra"},
            {dir / "moved.penumbra", "volume"},  // its volume is gone; Locate is cancelled
            {dir / "no-such-dataset", "no-such-dataset"}};
        for (const auto& [given, named] : cases) {
            MainWindow window(render::Backend::Cpu);
            QStringList said;
            window.setPromptHandler([&](MainWindow::Prompt prompt, const QString& text) {
                said << text;
                return prompt == MainWindow::Prompt::MissingVolume ? QMessageBox::Yes
                                                                   : QMessageBox::Cancel;
            });
            window.setLocateVolumeHandler([](const QString&) { return QString(); });
            const QString path = QString::fromStdString(given.string());
            QVERIFY2(openAtStart(window, path, false, [&] { return demo; }), qPrintable(path));
            QVERIFY(window.session());
            QCOMPARE(window.session()->volume().shape().inlines, int64_t{20});  // the demo
            QVERIFY2(said.join(u'\n').contains(QLatin1String(named)), qPrintable(said.join(u'\n')));
            const QString line = window.statusBar()->currentMessage();
            QVERIFY2(line.contains(path) && line.contains(QStringLiteral("demo")),
                     qPrintable(line));
        }
    }

    // Defect 7: the import wizard. A non-SEG-Y file, or a truncated one whose headers are
    // intact, showed blank headers and no message on page 1.
    void importWizardSaysWhyAFileCannotBeImported() {
        const auto dir = test::qtScratchDir("daily-use-wizard-bad");
        const auto segy = writeSmallSegy(dir / "small.sgy");
        const auto truncated = dir / "truncated.sgy";
        std::filesystem::copy_file(segy, truncated);
        std::filesystem::resize_file(truncated, std::filesystem::file_size(segy) - 100);
        {
            ImportWizard wizard(window_.get(), QString::fromStdString(truncated.string()));
            wizard.show();
            QVERIFY2(wizard.textHeader()->toPlainText().size() > 1000, "headers shown");
            QVERIFY(wizard.binaryHeaderTable()->rowCount() > 3);
            QVERIFY(wizard.fileProblem()->isVisible());
            QVERIFY2(wizard.fileProblem()->text().contains(QStringLiteral("truncated")) &&
                         wizard.fileProblem()->text().contains(
                             QString::fromStdString(truncated.string())),
                     qPrintable(wizard.fileProblem()->text()));
        }
        const auto notSegy = dir / "notes.txt";
        std::ofstream(notSegy) << "Well tops for F3, by hand.\n";
        ImportWizard wizard(window_.get(), QString::fromStdString(notSegy.string()));
        wizard.show();
        QVERIFY2(wizard.fileProblem()->isVisible() &&
                     wizard.fileProblem()->text().contains(QStringLiteral("too small to be SEG-Y")),
                 qPrintable(wizard.fileProblem()->text()));
        QVERIFY(!wizard.button(QWizard::NextButton)->isEnabled());
        // A good file clears the message and opens the way on.
        wizard.fileEdit()->setText(QString::fromStdString(segy.string()));
        QTest::keyClick(wizard.fileEdit(), Qt::Key_Return);
        QVERIFY(!wizard.fileProblem()->isVisible());
        QVERIFY(wizard.button(QWizard::NextButton)->isEnabled());
    }

    // Issue "Daily-use defects" 2.3: a text file and a 50 kB truncated SEG-Y said "Cannot
    // import…" on page 1 while Next stayed enabled (only a file under 3600 bytes disabled it).
    // 2.4: Import proposed writing the dataset into the SEG-Y's own folder.
    void importWizardStopsAtAFileItCannotImport() {
        const auto dir = test::qtScratchDir("daily-use-wizard-stop");
        const auto segy = writeSmallSegy(dir / "small.sgy");
        const auto truncated = dir / "truncated.sgy";
        std::filesystem::copy_file(segy, truncated);
        std::filesystem::resize_file(truncated, std::filesystem::file_size(segy) - 100);
        const auto text = dir / "notes.txt";
        {
            std::ofstream out(text);
            for (int i = 0; i < 2000; ++i) out << "Well tops for F3, line " << i << ", by hand.\n";
        }
        QVERIFY(std::filesystem::file_size(text) > 50000);
        for (const auto& bad : {truncated, text}) {
            ImportWizard wizard(window_.get(), QString::fromStdString(bad.string()));
            wizard.show();
            QVERIFY2(wizard.fileProblem()->isVisible() &&
                         wizard.fileProblem()->text().startsWith(QStringLiteral("Cannot import")),
                     bad.c_str());
            QVERIFY2(!wizard.button(QWizard::NextButton)->isEnabled(), bad.c_str());
        }
        ImportWizard wizard(window_.get(), QString::fromStdString(segy.string()));
        wizard.show();
        QVERIFY(wizard.button(QWizard::NextButton)->isEnabled());
        const QString proposed = wizard.outputEdit()->text();
        QVERIFY2(proposed.startsWith(ImportWizard::defaultProjectsFolder() + QLatin1Char('/')) &&
                     !proposed.startsWith(QString::fromStdString(dir.string())),
                 qPrintable(proposed));
    }

    // Issue "Daily-use defects" 2.10: the CRS message grew to two lines while typing and moved
    // the row below it under the mouse. Its two lines are reserved from the start.
    void importWizardCrsMessageKeepsTheRowsBelowInPlace() {
        const auto segy = writeSmallSegy(test::qtScratchDir("daily-use-wizard-crs") / "small.sgy");
        ImportWizard wizard(window_.get(), QString::fromStdString(segy.string()));
        wizard.show();
        wizard.next();
        wizard.next();
        QTRY_VERIFY(wizard.outputEdit()->isVisible());
        wizard.crsEdit()->setText(QString());
        QCoreApplication::processEvents();
        const int below = wizard.outputEdit()->mapTo(&wizard, QPoint(0, 0)).y();
        const int oneLine = wizard.crsPreview()->height();
        wizard.crsEdit()->setText(QStringLiteral("EPSG:4326"));  // geographic: a long refusal
        QCoreApplication::processEvents();
        QVERIFY2(wizard.crsPreview()->heightForWidth(wizard.crsPreview()->width()) >
                     wizard.crsPreview()->fontMetrics().lineSpacing(),
                 qPrintable(wizard.crsPreview()->text()));  // the message does take two lines
        QCOMPARE(wizard.crsPreview()->height(), oneLine);
        QCOMPARE(wizard.outputEdit()->mapTo(&wizard, QPoint(0, 0)).y(), below);
    }

    // Defect 7: Return in the path field skipped page 1; "Cannot use these settings" left Next
    // enabled on the geometry page.
    void importWizardPagesWaitForTheirInput() {
        const auto dir = test::qtScratchDir("daily-use-wizard-pages");
        const auto segy = writeSmallSegy(dir / "small.sgy");
        ImportWizard wizard(window_.get());
        wizard.show();
        QVERIFY(QTest::qWaitForWindowExposed(&wizard));
        QVERIFY(!wizard.button(QWizard::NextButton)->isEnabled());  // no file yet
        wizard.fileEdit()->setFocus();
        QTest::keyClicks(wizard.fileEdit(), QString::fromStdString(segy.string()));
        QTest::keyClick(wizard.fileEdit(), Qt::Key_Return);
        QCOMPARE(wizard.currentId(), wizard.pageIds().first());     // still on page 1
        QVERIFY(wizard.textHeader()->toPlainText().size() > 1000);  // and the file is loaded
        wizard.next();
        QVERIFY(wizard.button(QWizard::NextButton)->isEnabled());
        wizard.inlineByte()->setValue(115);  // the sample count: one value for every trace
        QVERIFY(wizard.geometryPreview()->text().contains(QStringLiteral("Cannot use")));
        QVERIFY(!wizard.button(QWizard::NextButton)->isEnabled());
        wizard.inlineByte()->setValue(189);
        QVERIFY(wizard.button(QWizard::NextButton)->isEnabled());
    }

    // Defect 7: Ctrl+I proposed the output folder "//-dataset"; the CRS placeholder looked like
    // a value; the binary header's column title was cut to "inary header fiel".
    void importWizardProposesOnlySensibleText() {
        const auto dir = std::filesystem::absolute(test::qtScratchDir("daily-use-wizard-text"));
        const auto segy = writeSmallSegy(dir / "small.sgy");
        ImportWizard wizard(window_.get());
        wizard.show();
        for (const QString& partial : {QStringLiteral("/"), QString::fromStdString(dir.string())}) {
            wizard.fileEdit()->setText(partial);
            QTest::keyClick(wizard.fileEdit(), Qt::Key_Return);
            QVERIFY2(wizard.outputEdit()->text().isEmpty(),
                     qPrintable(wizard.outputEdit()->text()));
        }
        wizard.fileEdit()->setText(QString::fromStdString(segy.string()));
        QTest::keyClick(wizard.fileEdit(), Qt::Key_Return);
        QCOMPARE(wizard.outputEdit()->text(),
                 ImportWizard::defaultProjectsFolder() + QStringLiteral("/small-dataset"));
        const QString placeholder = wizard.crsEdit()->placeholderText();
        QVERIFY2(!QRegularExpression(QStringLiteral("^EPSG:\\d+$")).match(placeholder).hasMatch() &&
                     placeholder.contains(QStringLiteral("none")),
                 qPrintable(placeholder));
        QHeaderView* header = wizard.binaryHeaderTable()->horizontalHeader();
        const QString title = wizard.binaryHeaderTable()->horizontalHeaderItem(0)->text();
        QCOMPARE(title, QStringLiteral("Binary header field"));
        const int needed = header->fontMetrics().horizontalAdvance(title) + 8;
        QVERIFY2(
            header->sectionSize(0) >= needed,
            qPrintable(QStringLiteral("%1 px for %2").arg(header->sectionSize(0)).arg(needed)));
        QCOMPARE(header->sectionPosition(0) - header->offset(), 0);  // not scrolled aside
    }

    // Defect 8: New Project from SEG-Y asked where to save before the wizard, in the SEG-Y's own
    // (perhaps read-only) folder. The wizard asks on its last page, in the projects folder.
    void newProjectAsksWhereToSaveAtTheEnd() {
        const auto dir = std::filesystem::absolute(test::qtScratchDir("daily-use-new-project"));
        const auto segy = writeSmallSegy(dir / "small.sgy");
        ImportWizard wizard(window_.get(), QString::fromStdString(segy.string()),
                            ImportWizard::Purpose::NewProject);
        QVERIFY(wizard.projectEdit());
        const QString proposed = wizard.projectManifest();
        QVERIFY2(proposed.startsWith(ImportWizard::defaultProjectsFolder() + u'/') &&
                     proposed.endsWith(QStringLiteral("/small/small.penumbra")),
                 qPrintable(proposed));
        QVERIFY(!proposed.startsWith(QString::fromStdString(dir.string())));
        // The volume follows the project's folder.
        const QString manifest = QString::fromStdString((dir / "elsewhere" / "mine").string());
        wizard.projectEdit()->setText(manifest);
        QCOMPARE(wizard.projectManifest(), manifest + QStringLiteral(".penumbra"));
        QCOMPARE(wizard.outputEdit()->text(),
                 QString::fromStdString((dir / "elsewhere" / "volumes" / "mine").string()));
        // The window's New Project runs that wizard and saves where it says.
        QVERIFY(
            window_->newProjectFromSegy(QString::fromStdString(segy.string()), manifest, false));
        QCOMPARE(window_->projectPath(), manifest + QStringLiteral(".penumbra"));
        QVERIFY(std::filesystem::exists(dir / "elsewhere" / "volumes" / "mine" / "dataset.json"));
    }

  private:
    // Imports an F3-georeferenced SEG-Y into a scratch folder of its own and opens it.
    bool openImported(const std::filesystem::path& segy, const char* scratch) {
        const auto out = test::qtScratchDir(scratch) / "f3-dataset";
        ImportOptions options;
        options.epsg = 23031;
        importSegy(segy, out, options);
        return window_->openPath(QString::fromStdString(out.string()));
    }

    static std::filesystem::path writeSmallSegy(const std::filesystem::path& file) {
        SyntheticSpec spec;
        spec.shape = {12, 10, 40};
        spec.seed = 5;
        SyntheticModel model(spec);
        Volume amplitudes = Volume::allocate(spec.shape, VoxelType::Float32);
        model.fill(amplitudes);
        writeSegy(file, amplitudes, model.survey());
        return file;
    }

    std::filesystem::path dataset_;
    std::unique_ptr<MainWindow> window_;
};

QTEST_MAIN(DailyUseTest)
#include "test_daily_use.moc"
