// The 3D view and horizon controls an interpreter needs next to the 2D views: a Z scale, view
// presets, tick labels on the box, slice planes in the 2D views' colours, horizons that show
// through the volume, horizon line styles on the sections, and tracking that says why it stopped.
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QSpinBox>
#include <QUndoStack>
#include <QtTest>

#include <memory>
#include <mutex>
#include <thread>

#include "QtTestSupport.h"
#include "WorkspaceTestSupport.h"
#include "docks/Docks.h"
#include "docks/HorizonsDock.h"
#include "docks/LightDial.h"
#include "docks/SectionDisplayDock.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/scene/RenderScene.h"
#include "penumbra/tf/Colormaps.h"
#include "views/View3D.h"
#include "workspace/MainWindow.h"

using namespace penumbra;
using namespace penumbra::ui;
using render::CpuRenderer;

namespace {

QAction* action(MainWindow* window, const char* name) {
    return window->findChild<QAction*>(QString::fromLatin1(name));
}

// The ticks of one box axis, in the order of their values.
std::vector<View3D::BoxTick> ticksOf(const View3D* view, int axis) {
    std::vector<View3D::BoxTick> ticks;
    for (const auto& t : view->boxTicks())
        if (t.axis == axis && !t.title) ticks.push_back(t);
    std::sort(ticks.begin(), ticks.end(), [](auto& a, auto& b) { return a.value < b.value; });
    return ticks;
}

// +1 when the ticks' screen coordinate (x or y) grows with their value, −1 when it shrinks, 0
// when it does neither throughout.
int direction(const std::vector<View3D::BoxTick>& ticks, bool vertical) {
    int sign = 0;
    for (std::size_t i = 1; i < ticks.size(); ++i) {
        const double d = vertical ? ticks[i].at.y() - ticks[i - 1].at.y()
                                  : ticks[i].at.x() - ticks[i - 1].at.x();
        const int s = d > 0.5 ? 1 : d < -0.5 ? -1 : 0;
        if (s == 0 || (sign != 0 && s != sign)) return 0;
        sign = s;
    }
    return sign;
}

render::Image renderScene(const render::Scene& scene) {
    render::CpuRenderer renderer(2);
    render::Image image;
    image.resize(96, 96);
    renderer.render(scene, image);
    return image;
}

// The CPU renderer, reporting a render time proportional to the frame's pixels (no clock: the
// time is what the view adapts to, so the test decides it).
class TimedTestRenderer final : public render::Renderer {
  public:
    explicit TimedTestRenderer(double pixelsPerMs) : pixelsPerMs_(pixelsPerMs) {}
    std::string name() const override { return "timed-test"; }
    render::RenderStats render(const render::Scene& scene, render::Image& image) override {
        render::RenderStats stats = cpu_.render(scene, image);
        stats.milliseconds = double(image.width) * image.height / pixelsPerMs_;
        stats.backend = name();
        return stats;
    }

  private:
    render::CpuRenderer cpu_{1};
    double pixelsPerMs_;
};

render::DeviceBackend timedBackend(double pixelsPerMs) {
    return {[](std::string* detail) { return *detail = "timed test renderer", true; },
            [pixelsPerMs]() -> std::unique_ptr<render::Renderer> {
                return std::make_unique<TimedTestRenderer>(pixelsPerMs);
            }};
}

// The CPU renderer behind a gate the test opens and closes: while it is closed a frame waits,
// unless it is cancelled, so the test decides which frames are in progress when.
class GatedTestRenderer final : public render::Renderer {
  public:
    struct Gate {
        std::mutex mutex;
        bool open = true;
        int started = 0, cancelled = 0, interactiveRendered = 0;
    };
    explicit GatedTestRenderer(std::shared_ptr<Gate> gate) : gate_(std::move(gate)) {}
    std::string name() const override { return "gated-test"; }
    render::RenderStats render(const render::Scene& scene, render::Image& image) override {
        {
            std::lock_guard lock(gate_->mutex);
            ++gate_->started;
        }
        for (;;) {
            {
                std::lock_guard lock(gate_->mutex);
                if (gate_->open) break;
            }
            if (cancelRequested()) {
                std::lock_guard lock(gate_->mutex);
                ++gate_->cancelled;
                render::RenderStats stats;
                stats.cancelled = true;
                return stats;
            }
            std::this_thread::yield();
        }
        render::RenderStats stats = cpu_.render(scene, image);
        stats.backend = name();
        std::lock_guard lock(gate_->mutex);
        if (scene.params.quality == render::Quality::Interactive) ++gate_->interactiveRendered;
        return stats;
    }

  private:
    render::CpuRenderer cpu_{1};
    std::shared_ptr<Gate> gate_;
};

}  // namespace

class ViewControlsTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        test::startWorkspaceTests(QStringLiteral("view-controls"));
        // More samples than traces: a tall column at Z scale 1.
        dataset_ =
            test::makeSyntheticDataset(test::qtScratchDir("view-controls") / "synth", 30, 24, 90);
    }

    void init() {
        test::openWorkspace(window_, dataset_, {1400, 900});
        if (QTest::currentTestFailed()) return;
    }

    void cleanup() { test::closeWorkspace(window_); }

    // Issue "Light from any direction", §4: dragging the sun on the dial is one undo entry that
    // changes the frame and is saved with the project; undo brings the headlight's frame back,
    // bit for bit; a light behind the volume is said, on the dock and in the view.
    void draggingTheSunChangesTheImageAndIsSavedAndUndone() {
        SurveySession* session = window_->session();
        View3D* view = window_->view3D();
        RenderParamsDock* dock = window_->renderParamsDock();
        QVERIFY(session->light().headlight());
        QVERIFY(test::waitForFinalFrame(view, 0));
        const QImage headlit = view->frame();
        LightDial* dial = dock->lightDial();
        dock->show();
        dock->raise();
        QVERIFY(QTest::qWaitForWindowExposed(dial->window()));
        const int entries = window_->undoStack()->count();
        // From the centre (the headlight) up and to the left, in three moves.
        const QPoint centre = dial->toWidget(ProjectLight{}).toPoint();
        QTest::mousePress(dial, Qt::LeftButton, {}, centre);
        for (int i = 1; i <= 3; ++i) QTest::mouseMove(dial, centre + QPoint(-6 * i, -5 * i));
        QTest::mouseRelease(dial, Qt::LeftButton, {}, centre + QPoint(-18, -15));
        const ProjectLight dragged = session->light();
        QCOMPARE(dragged.frame, LightFrame::View);
        QVERIFY2(dragged.azimuthDegrees < -5.0 && dragged.elevationDegrees > 5.0,
                 qPrintable(QStringLiteral("%1° / %2°")
                                .arg(dragged.azimuthDegrees)
                                .arg(dragged.elevationDegrees)));
        QCOMPARE(window_->undoStack()->count(), entries + 1);  // one entry for the drag
        QCOMPARE(dock->lightAzimuth()->value(), dragged.azimuthDegrees);
        const uint64_t shown = view->framesShown();
        QVERIFY(test::waitForFinalFrame(view, shown));
        const QImage lit = view->frame();
        QVERIFY(lit != headlit);
        QVERIFY(std::abs(session->scene().params.light.x) > 0.05f);

        const auto manifest = test::qtScratchDir("view-controls-light") / "light.penumbra";
        QVERIFY(window_->saveProjectAs(QString::fromStdString(manifest.string())));
        QCOMPARE(loadProject(manifest).state.view.light, dragged);

        window_->undoStack()->undo();
        QVERIFY(session->light().headlight());
        QVERIFY(!dock->headlight()->isEnabled());
        QVERIFY(test::waitForFinalFrame(view, view->framesShown()));
        QCOMPARE(view->frame(), headlit);

        // On the survey's compass the dial knows which suns this view takes as they are: some,
        // not all (the view looks down at 40°; a sun low behind the viewer is too far off).
        int allowed = 0, moved = 0;
        for (double a = 5.0; a < 360.0; a += 10.0)
            for (double e = 5.0; e < 90.0; e += 10.0) {
                const ProjectLight sun{LightFrame::Survey, a, e};
                const bool takes = dial->allowed(sun);
                QCOMPARE(takes, !render::effectiveLight(
                                     lightDirection(sun, session->camera(), session->volumeView(),
                                                    session->survey()),
                                     session->renderParams().coneAngleDegrees)
                                     .limited);
                (takes ? allowed : moved) += 1;
            }
        QVERIFY2(allowed > 0 && moved > 0,
                 qPrintable(QStringLiteral("%1 / %2").arg(allowed).arg(moved)));

        // A light from behind: the renderer tilts it to the limit and the dock says so.
        session->setLight({LightFrame::View, 160.0, 0.0});
        QVERIFY(dock->lightNote()->isVisible());
        QVERIFY2(dock->lightNote()->text().contains(QStringLiteral("behind the volume")),
                 qPrintable(dock->lightNote()->text()));
        QVERIFY(test::waitForFinalFrame(view, view->framesShown()));
        // Reopened, the saved sun is back.
        window_->close();
        window_ = std::make_unique<MainWindow>(render::Backend::Cpu);
        QVERIFY(window_->openProject(QString::fromStdString(manifest.string())));
        QCOMPARE(window_->session()->light(), dragged);
        QCOMPARE(window_->renderParamsDock()->lightElevation()->value(), dragged.elevationDegrees);
    }

    // The survey opens with its box no taller than wide; the dock's Z scale changes the box, the
    // render step follows it below 1, and it survives save and reopen.
    void zScaleShapesTheBoxAndIsSaved() {
        SurveySession* session = window_->session();
        QCOMPARE(session->verticalScale(), 30.0 / 90.0);
        auto boxHeight = [&] {
            return glm::length(glm::vec3(session->volumeView().voxelToWorld[0])) *
                   session->volumeView().dims.x;
        };
        QVERIFY(std::abs(boxHeight() - 30.0) < 1e-3);
        QDoubleSpinBox* box = window_->renderParamsDock()->verticalScale();
        QCOMPARE(box->value(), std::round(100.0 * 30.0 / 90.0) / 100.0);
        box->setValue(2.0);
        QCOMPARE(session->verticalScale(), 2.0);
        QVERIFY(std::abs(boxHeight() - 180.0) < 1e-3);
        QCOMPARE(session->scene().params.step, session->renderParams().step);
        box->setValue(0.5);
        QCOMPARE(session->scene().params.step, 0.5f * session->renderParams().step);
        QVERIFY(!window_->undoStack()->canUndo());  // a way of looking, like the camera
        const auto manifest = test::qtScratchDir("view-controls-save") / "z.penumbra";
        QVERIFY(window_->saveProjectAs(QString::fromStdString(manifest.string())));
        window_->close();
        window_ = std::make_unique<MainWindow>(render::Backend::Cpu);
        QVERIFY(window_->openProject(QString::fromStdString(manifest.string())));
        QCOMPARE(window_->session()->verticalScale(), 0.5);
        QCOMPARE(window_->renderParamsDock()->verticalScale()->value(), 0.5);
    }

    // Issue "Daily-use defects" 2.7: a larger Z scale left the camera where it was, and the
    // taller box left the view until Ctrl+0. Each change refits the camera from the same
    // direction: every corner of the box stays on screen.
    void zScaleRefitsTheCamera() {
        SurveySession* session = window_->session();
        View3D* view = window_->view3D();
        auto cornersOnScreen = [&] {
            const render::Camera& c = session->camera();
            const glm::mat4 m = c.projection(float(view->width()) / float(view->height())) *
                                c.view() * session->volumeView().voxelToWorld;
            const glm::ivec3 d = session->volumeView().dims;
            for (int k = 0; k < 8; ++k) {
                const glm::vec4 q =
                    m * glm::vec4((k & 1) ? d.x - 0.5f : -0.5f, (k & 2) ? d.y - 0.5f : -0.5f,
                                  (k & 4) ? d.z - 0.5f : -0.5f, 1.0f);
                if (!(q.w > 0.0f && std::abs(q.x / q.w) <= 1.0f && std::abs(q.y / q.w) <= 1.0f))
                    return false;
            }
            return true;
        };
        QVERIFY(cornersOnScreen());
        const float azimuth = session->camera().azimuthDegrees;
        for (const double scale : {4.0, 12.0, 0.05, 1.0}) {
            window_->renderParamsDock()->verticalScale()->setValue(scale);
            QCOMPARE(session->verticalScale(), scale);
            QVERIFY2(cornersOnScreen(), qPrintable(QStringLiteral("Z scale %1").arg(scale)));
            QCOMPARE(session->camera().azimuthDegrees, azimuth);
        }
    }

    // Inline, crossline and top presets look along the survey's axes: the box's tick labels run
    // the way an interpreter reads them (line numbers to the right, Z down, inlines up on top).
    void viewPresetsAndBoxTicksFollowTheSurveyAxes() {
        View3D* view = window_->view3D();
        const Survey& s = window_->session()->survey();
        action(window_.get(), "view-inline")->trigger();
        QCOMPARE(direction(ticksOf(view, 1), false), 1);  // crosslines to the right
        QCOMPARE(direction(ticksOf(view, 0), true), 1);   // time down
        action(window_.get(), "view-crossline")->trigger();
        QCOMPARE(direction(ticksOf(view, 2), false), 1);  // inlines to the right
        QCOMPARE(direction(ticksOf(view, 0), true), 1);
        action(window_.get(), "view-top")->trigger();
        QCOMPARE(direction(ticksOf(view, 1), false), 1);
        QCOMPARE(direction(ticksOf(view, 2), true), -1);  // inlines up, like the base map
        // Every label is a line number (or Z) that exists, written as it is.
        for (int axis = 0; axis < 3; ++axis) {
            action(window_.get(), axis == 2 ? "view-crossline" : "view-inline")->trigger();
            const auto ticks = ticksOf(view, axis);
            QVERIFY2(ticks.size() >= 2, qPrintable(QString::number(axis)));
            for (const auto& t : ticks) {
                const double index = axis == 0   ? s.z.indexOf(t.value)
                                     : axis == 1 ? s.crosslines.indexOf(t.value)
                                                 : s.inlines.indexOf(t.value);
                QVERIFY(std::abs(index - std::round(index)) < 1e-9);
                QVERIFY(QRectF(view->rect()).contains(t.at));
                QCOMPARE(t.text, QString::number(t.value, 'g', 10));
            }
        }
        // Reset goes back to the opening view.
        const render::Camera opening =
            framingCamera(window_->session()->volumeView(), 120.0f, 40.0f);
        action(window_.get(), "reset-camera")->trigger();
        QCOMPARE(window_->session()->camera().azimuthDegrees, opening.azimuthDegrees);
    }

    // The 3D planes take the 2D views' colour map, clip and polarity.
    void slicePlanesUseTheSectionColours() {
        SurveySession* session = window_->session();
        auto check = [&] {
            const render::Scene scene = session->scene();
            const std::size_t n = scene.transfer.entries.size();
            QCOMPARE(scene.planeColours.size(), n);
            const SectionDisplay& d = session->sectionDisplay();
            const double clip = session->sectionClip();
            for (std::size_t i = 0; i < n; i += n / 16) {
                const double amplitude =
                    scene.transfer.valueMin +
                    (scene.transfer.valueMax - scene.transfer.valueMin) * double(i) / double(n - 1);
                double t = std::clamp(0.5 + 0.5 * amplitude / clip, 0.0, 1.0);
                if (d.polarityReversed) t = 1.0 - t;
                const auto c = colormapColour(d.colormap, t);
                for (int k = 0; k < 3; ++k)
                    QVERIFY(std::abs(scene.planeColours[i][k] - c[k] / 255.0f) < 1e-6f);
            }
        };
        check();
        SectionDisplayDock* dock = window_->sectionDisplayDock();
        dock->colormapBox()->setCurrentIndex(
            dock->colormapBox()->findData(static_cast<int>(SeismicColormap::Grey)));
        dock->polarityBox()->setChecked(true);
        dock->clipModeBox()->setCurrentIndex(1);
        dock->clipBox()->setValue(0.25 * session->displayClip());
        QCOMPARE(session->sectionDisplay().colormap, SeismicColormap::Grey);
        check();
        // Amplitudes beyond the clip saturate: the first entry is the reversed map's positive end.
        QVERIFY(std::abs(session->scene().planeColours.front()[0] -
                         colormapColour(SeismicColormap::Grey, 1.0)[0] / 255.0f) < 1e-6f);
    }

    // A horizon inside the dense default volume shows in the 3D view at the default absorption.
    void horizonShowsThroughTheDefaultVolume() {
        SurveySession* session = window_->session();
        QCOMPARE(session->renderParams().absorption, 1.0f);
        QVERIFY(session->renderParams().surfaceReveal > 0.0f);
        session->setSlicePlanesShown(false);
        action(window_.get(), "view-top")->trigger();
        auto entry = session->newHorizonEntry();
        for (std::size_t t = 0; t < entry.horizon.grid.z.size(); ++t) {
            entry.horizon.grid.z[t] = static_cast<float>(session->survey().z.valueAt(60));
            entry.horizon.grid.cells[t] = HorizonCell::Tracked;
        }
        const int index = session->insertHorizon(std::move(entry));
        auto centre = [&] {
            const render::Image image = renderScene(session->scene());
            return image.at(48, 48);
        };
        const glm::vec4 shown = centre();
        session->setHorizonVisible(index, false);
        const glm::vec4 without = centre();
        session->setHorizonVisible(index, true);
        render::RenderParams plain = session->renderParams();
        plain.surfaceReveal = 0.0f;
        session->setRenderParams(plain);
        const glm::vec4 hidden = centre();
        const auto difference = [](glm::vec4 a, glm::vec4 b) {
            return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
        };
        // The plain composite barely shows it, 60 samples down; the reveal does.
        QVERIFY2(difference(shown, without) > 0.2f,
                 qPrintable(QString::number(difference(shown, without))));
        QVERIFY(difference(shown, without) > 4.0f * difference(hidden, without));
    }

    // The line width and style of a horizon on the sections are set in the dock and saved.
    void horizonLineStyleIsSetAndSaved() {
        SurveySession* session = window_->session();
        session->insertHorizon(session->newHorizonEntry(QStringLiteral("Top reservoir")));
        HorizonsDock* dock = window_->horizonsDock();
        auto* width = dock->findChild<QDoubleSpinBox*>(QStringLiteral("horizonLineWidth"));
        auto* style = dock->findChild<QComboBox*>(QStringLiteral("horizonLineStyle"));
        QVERIFY(width && style);
        width->setValue(4.5);
        style->setCurrentIndex(2);
        QCOMPARE(session->horizonEntry(0).line.width, 4.5);
        QCOMPARE(session->horizonEntry(0).line.style, LineStyle::Dotted);
        const auto manifest = test::qtScratchDir("view-controls-line") / "line.penumbra";
        QVERIFY(window_->saveProjectAs(QString::fromStdString(manifest.string())));
        window_->close();
        window_ = std::make_unique<MainWindow>(render::Backend::Cpu);
        QVERIFY(window_->openProject(QString::fromStdString(manifest.string())));
        QCOMPARE(window_->session()->horizonEntry(0).line.width, 4.5);
        QCOMPARE(window_->session()->horizonEntry(0).line.style, LineStyle::Dotted);
        dock = window_->horizonsDock();
        QCOMPARE(dock->findChild<QComboBox*>(QStringLiteral("horizonLineStyle"))->currentIndex(),
                 2);
    }

    // Tracking that stops early says why, and what to loosen.
    void trackingSaysWhyItStopped() {
        SurveySession* session = window_->session();
        const Survey& s = session->survey();
        auto entry = session->newHorizonEntry();
        entry.horizon.seeds = {{s.inlines.lineAt(15), s.crosslines.lineAt(12), s.z.valueAt(45)}};
        entry.tracker.minCorrelation = 0.99;
        entry.tracker.stages = 1;
        session->insertHorizon(std::move(entry));
        HorizonsDock* dock = window_->horizonsDock();
        QSignalSpy messages(dock, &HorizonsDock::message);
        QSignalSpy done(dock, &HorizonsDock::trackingFinished);
        dock->track();
        QVERIFY(done.wait(60000));
        const QString summary = messages.last().first().toString();
        QVERIFY2(summary.contains(QStringLiteral("Stopped at")), qPrintable(summary));
        QVERIFY2(summary.contains(QStringLiteral("; try a")), qPrintable(summary));
        QVERIFY2(summary.contains(QStringLiteral("below 0.99")) ||
                     summary.contains(QStringLiteral("amplitude change above")) ||
                     summary.contains(QStringLiteral("within ±")),
                 qPrintable(summary));
        // Its controls are back for the next try (they stayed greyed out after a track once).
        QVERIFY(dock->findChild<QPushButton*>(QStringLiteral("trackButton"))->isEnabled());
        for (QSpinBox* box : dock->findChildren<QSpinBox*>())
            QVERIFY2(box->isEnabled(), qPrintable(box->objectName()));
    }

    // Dragging stays at 30 frames a second where the renderer is slow: the interactive frames
    // shrink until they fit the budget (never below a quarter of the view), a fast renderer keeps
    // them at half size, and the final frame is always full size.
    void interactiveFramesKeepToTheirBudget() {
        struct Drag {
            QSize view, interactive, final;
            double interactiveMs = 0;
        };
        auto drag = [&](double pixelsPerMs, int moves, Drag& out) {
            MainWindow window(render::Backend::Auto, timedBackend(pixelsPerMs));
            window.resize(1400, 900);
            QVERIFY(window.openPath(QString::fromStdString(dataset_.string())));
            window.show();
            View3D* view = window.view3D();
            int shown = 0;
            connect(view, &View3D::frameShown, this,
                    [&](render::Quality q, double ms, const QString&) {
                        if (q != render::Quality::Interactive) return;
                        ++shown, out.interactive = view->frame().size(), out.interactiveMs = ms;
                    });
            for (int i = 0; i < moves; ++i) {
                const int before = shown;
                render::Camera camera = window.session()->camera();
                camera.orbit(5.0f, 0.0f);
                window.session()->setCamera(camera);
                QTRY_VERIFY_WITH_TIMEOUT(shown > before, 30000);
            }
            out.view = view->size() * view->devicePixelRatioF();
            QTRY_VERIFY_WITH_TIMEOUT(
                view->frameQuality() == render::Quality::Final && view->frame().size() == out.view,
                30000);
            out.final = view->frame().size();
        };
        // 1000 pixels a millisecond: a half-size frame (about 100 K pixels here) would take
        // 100 ms, three times the budget.
        Drag slow;
        drag(1000.0, 6, slow);
        if (QTest::currentTestFailed()) return;
        QVERIFY2(slow.interactiveMs <= View3D::kInteractiveBudgetMs * 1.15,
                 qPrintable(QString::number(slow.interactiveMs)));
        QVERIFY2(
            slow.interactive.width() < slow.view.width() / 2 &&
                slow.interactive.width() >= slow.view.width() / 4 - 1,
            qPrintable(
                QStringLiteral("%1 of %2").arg(slow.interactive.width()).arg(slow.view.width())));
        QCOMPARE(slow.final, slow.view);
        // Far inside the budget: half size, as before.
        Drag fast;
        drag(1e9, 4, fast);
        if (QTest::currentTestFailed()) return;
        QVERIFY2(
            std::abs(fast.interactive.width() - fast.view.width() / 2) <= 1,
            qPrintable(
                QStringLiteral("%1 of %2").arg(fast.interactive.width()).arg(fast.view.width())));
        QCOMPARE(fast.final, fast.view);
    }

    // The rest before the final frame follows that frame's cost: the longest until a final frame
    // of the survey has been timed, then twice its render time within [16, 250] ms, so that a
    // fast renderer's final frame follows the release at once.
    void theFinalFramesWaitFollowsItsCost() {
        // Reported costs of about 0 ms, 10–100 ms (the view's 0.2–2 M pixels at 20 000 a
        // millisecond) and 200 ms or more.
        for (double pixelsPerMs : {1e9, 2e4, 1e3}) {
            MainWindow window(render::Backend::Auto, timedBackend(pixelsPerMs));
            window.resize(1400, 900);
            QVERIFY(window.openPath(QString::fromStdString(dataset_.string())));
            View3D* view = window.view3D();
            QCOMPARE(view->finalFrameDelay(), View3D::kMaxFinalDelayMs);  // nothing timed yet
            double finalMs = -1.0;
            connect(view, &View3D::frameShown, this,
                    [&](render::Quality q, double ms, const QString&) {
                        if (q == render::Quality::Final) finalMs = ms;
                    });
            window.show();
            QTRY_VERIFY_WITH_TIMEOUT(finalMs >= 0.0, 30000);
            const long expected =
                std::clamp(std::lround(2.0 * finalMs), long(View3D::kMinFinalDelayMs),
                           long(View3D::kMaxFinalDelayMs));
            QCOMPARE(long(view->finalFrameDelay()), expected);
            if (pixelsPerMs == 1e9) QCOMPARE(expected, long(View3D::kMinFinalDelayMs));
            if (pixelsPerMs == 2e4)
                QVERIFY2(expected > View3D::kMinFinalDelayMs && expected < View3D::kMaxFinalDelayMs,
                         qPrintable(QString::number(finalMs)));
            if (pixelsPerMs == 1e3) QCOMPARE(expected, long(View3D::kMaxFinalDelayMs));
            // A move and its rest: the final frame comes again, at the same cost.
            finalMs = -1.0;
            render::Camera camera = window.session()->camera();
            camera.orbit(5.0f, 0.0f);
            window.session()->setCamera(camera);
            QTRY_VERIFY_WITH_TIMEOUT(finalMs >= 0.0, 30000);
            QCOMPARE(long(view->finalFrameDelay()), expected);
        }
    }

    // A drag whose moves come faster than its frames: each move used to cancel the frame in
    // progress, so none was shown until the mouse rested. The interactive frame in progress now
    // finishes and is shown; the next one is of the latest move.
    void aDragFasterThanItsFramesShowsItsFrames() {
        auto gate = std::make_shared<GatedTestRenderer::Gate>();
        const render::DeviceBackend gated{
            [](std::string* detail) { return *detail = "gated test renderer", true; },
            [gate]() -> std::unique_ptr<render::Renderer> {
                return std::make_unique<GatedTestRenderer>(gate);
            }};
        auto read = [&](int GatedTestRenderer::Gate::*field) {
            std::lock_guard lock(gate->mutex);
            return (*gate).*field;
        };
        MainWindow window(render::Backend::Auto, gated);
        window.resize(1000, 700);
        QVERIFY(window.openPath(QString::fromStdString(dataset_.string())));
        window.show();
        View3D* view = window.view3D();
        QTRY_VERIFY_WITH_TIMEOUT(
            view->frameQuality() == render::Quality::Final && !view->frame().isNull(), 30000);
        int interactiveShown = 0;
        connect(view, &View3D::frameShown, this, [&](render::Quality q, double, const QString&) {
            if (q == render::Quality::Interactive) ++interactiveShown;
        });
        // No final frame while the moves come, however slowly this machine runs them: one would
        // cancel the interactive frame at the gate (it did, under a parallel test run).
        view->setFinalFrameDelay(3600 * 1000);
        const int startedBefore = read(&GatedTestRenderer::Gate::started);
        const int cancelledBefore = read(&GatedTestRenderer::Gate::cancelled);
        {
            std::lock_guard lock(gate->mutex);
            gate->open = false;
        }
        auto move = [&] {
            render::Camera camera = window.session()->camera();
            camera.orbit(5.0f, 0.0f);
            window.session()->setCamera(camera);
        };
        move();  // its frame starts and waits at the gate
        QTRY_VERIFY_WITH_TIMEOUT(read(&GatedTestRenderer::Gate::started) > startedBefore, 30000);
        move();
        move();  // two moves while the first frame is in progress
        {
            std::lock_guard lock(gate->mutex);
            gate->open = true;
        }
        QTRY_VERIFY_WITH_TIMEOUT(interactiveShown >= 2, 30000);
        QCOMPARE(read(&GatedTestRenderer::Gate::cancelled) - cancelledBefore, 0);
        // The frame in progress and the latest move's; the move in between was never rendered.
        view->setFinalFrameDelay(0);  // the rest's wait, running since the last move, ends now
        QTRY_VERIFY_WITH_TIMEOUT(view->frameQuality() == render::Quality::Final, 30000);
        QCOMPARE(interactiveShown, 2);
    }

    // The CPU renderer's coarse level of a survey goes with the survey: opening another one
    // releases it, also when the new survey is too narrow to have one of its own.
    void openingAnotherSurveyReleasesTheCoarseLevel() {
        const auto scratch = test::qtScratchDir("view-controls-coarse");
        const auto wide =
            test::makeSyntheticDataset(scratch / "wide", CpuRenderer::kCoarseLevelMinEdge + 8,
                                       CpuRenderer::kCoarseLevelMinEdge + 6, 40);
        auto* cpu = dynamic_cast<render::CpuRenderer*>(&window_->renderService()->renderer());
        QVERIFY(cpu);
        View3D* view = window_->view3D();
        QVERIFY(window_->openPath(QString::fromStdString(wide.string())));
        QVERIFY(test::waitForFinalFrame(view, view->framesShown()));
        QVERIFY(cpu->holdsCoarseLevel());  // the interactive frame before the final one made it
        const auto narrow = test::makeSyntheticDataset(scratch / "narrow", 30, 24, 40);
        QVERIFY(window_->openPath(QString::fromStdString(narrow.string())));
        QVERIFY(test::waitForFinalFrame(view, view->framesShown()));
        QVERIFY(!cpu->holdsCoarseLevel());
    }

  private:
    std::filesystem::path dataset_;
    std::unique_ptr<MainWindow> window_;
};

QTEST_MAIN(ViewControlsTest)
#include "test_view_controls.moc"
