// Workspace benchmark (label bench), offscreen: time from start to the first interactive and the
// first final 3D frame on the demo survey; the slice dock's update time for a 1024 × 1024 slice
// (extraction + colouring); the CPU 3D frame times at both quality levels at the window's size,
// with their peers outside the workspace (the same scenes on a CpuRenderer of the same threads).
//   bench_ui [demo edge]
#include <QApplication>
#include <QElapsedTimer>
#include <QSlider>
#include <QTimer>

#include <cstdio>

#include "docks/SliceDock.h"
#include "penumbra/core/Error.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/scene/DemoSurvey.h"
#include "penumbra/synthetic/Synthetic.h"
#include "views/View3D.h"
#include "workspace/MainWindow.h"

using namespace penumbra;
using namespace penumbra::ui;

namespace {

// Runs the event loop until done() or timeoutMs, waiting for events as the application's own
// loop does. (processEvents with a time limit returns at once when nothing is pending: a loop of
// those spins a core, one of the two the renderer's threads were measured on.)
template <typename Done>
void runEventsUntil(Done done, int timeoutMs) {
    QElapsedTimer clock;
    clock.start();
    QTimer tick;  // wakes the wait, so that the timeout is seen
    tick.start(50);
    while (!done() && clock.elapsed() < timeoutMs)
        QCoreApplication::processEvents(QEventLoop::AllEvents | QEventLoop::WaitForMoreEvents);
}

}  // namespace

int main(int argc, char** argv) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    QCoreApplication::setOrganizationName(QStringLiteral("PenumbraBench"));
    const int edge = argc > 1 ? std::atoi(argv[1]) : 256;
    const auto demo = ensureDemoSurvey(edge);  // generated once, not timed

    QElapsedTimer clock;
    clock.start();
    MainWindow window(render::Backend::Cpu);
    window.resize(1440, 900);
    window.openPath(QString::fromStdString(demo.string()));
    window.show();
    double firstInteractive = -1, firstFinal = -1, interactiveMs = -1, finalMs = -1;
    QObject::connect(window.view3D(), &View3D::frameShown,
                     [&](render::Quality q, double ms, const QString&) {
                         if (q == render::Quality::Interactive && firstInteractive < 0)
                             firstInteractive = clock.elapsed(), interactiveMs = ms;
                         if (q == render::Quality::Final && firstFinal < 0)
                             firstFinal = clock.elapsed(), finalMs = ms;
                     });
    runEventsUntil([&] { return firstFinal >= 0; }, 120000);
    const QSize viewSize = window.view3D()->size();
    // Median frame times over 8 orbit steps (interactive, adapting to its budget from the second
    // on) and their final frames.
    std::vector<double> interactive, final;
    QSize interactiveSize;
    QObject::disconnect(window.view3D(), &View3D::frameShown, nullptr, nullptr);
    QObject::connect(window.view3D(), &View3D::frameShown,
                     [&](render::Quality q, double ms, const QString&) {
                         (q == render::Quality::Interactive ? interactive : final).push_back(ms);
                         if (q == render::Quality::Interactive)
                             interactiveSize = window.view3D()->frame().size();
                     });
    std::vector<render::Scene> finalScenes;
    for (int i = 0; i < 8; ++i) {
        render::Camera camera = window.session()->camera();
        camera.orbit(8.0f, 0.0f);
        window.session()->setCamera(camera);
        const std::size_t finals = final.size();
        runEventsUntil([&] { return final.size() > finals; }, 60000);
        finalScenes.push_back(window.view3D()->sceneAt(render::Quality::Final));
    }
    auto median = [](std::vector<double> v) {
        if (v.empty()) return -1.0;
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    };
    // The peers, same run: the interactive frame at the fixed half size (before the budget), and
    // the same sampling the full volume instead of the coarse level.
    std::vector<double> halfSize, halfSizeFull;
    {
        const render::Scene scene = window.view3D()->sceneAt(render::Quality::Interactive);
        render::CpuRenderer cpu(2), full(2);
        full.setInteractiveCoarseLevel(false);
        render::Image image;
        image.resize(viewSize.width() / 2, viewSize.height() / 2);
        for (int i = 0; i < 5; ++i) {
            halfSize.push_back(cpu.render(scene, image).milliseconds);
            halfSizeFull.push_back(full.render(scene, image).milliseconds);
        }
    }
    // And the final frames' scenes rendered alone, outside the workspace, after a first render
    // that builds the renderer's copies of the volume.
    std::vector<double> finalAlone;
    {
        render::CpuRenderer cpu(2);
        render::Image image;
        image.resize(viewSize.width(), viewSize.height());
        cpu.render(finalScenes.front(), image);
        for (const render::Scene& scene : finalScenes)
            finalAlone.push_back(cpu.render(scene, image).milliseconds);
    }
    std::printf(
        "| demo | window | 3D view | first interactive frame (ms from start) | first final frame "
        "(ms from start) | interactive frame (ms) | its size (last) | peer: interactive at half "
        "size (ms) | peer: the same on the full volume (ms) | final frame (ms) | peer: the "
        "final frames' scenes rendered alone (ms) |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    std::printf(
        "| %d³ float32 | 1440×900 | %d×%d | %.0f | %.0f | %.0f | %d×%d | %.0f | %.0f | %.0f | %.0f "
        "|\n",
        edge, viewSize.width(), viewSize.height(), firstInteractive, firstFinal,
        median(interactive), interactiveSize.width(), interactiveSize.height(), median(halfSize),
        median(halfSizeFull), median(final), median(finalAlone));
    window.close();

    // Slice dock on a 1024 × 1024 slice: 8 inlines of 1024 crosslines × 1024 samples.
    std::fflush(stdout);
    SyntheticSpec spec;
    spec.shape = {8, 1024, 1024};
    spec.seed = 2;
    SyntheticModel model(spec);
    const auto folder = std::filesystem::temp_directory_path() / "penumbra-bench-1024-slice";
    try {
        openDataset(folder);  // generated by an earlier run
    } catch (const Error&) {
        SyntheticOutput output;
        output.existing = ExistingDataset::Replace;
        writeSyntheticDataset(model, folder, output);
    }
    MainWindow sliceWindow(render::Backend::Cpu);
    sliceWindow.resize(1440, 1100);
    sliceWindow.openPath(QString::fromStdString(folder.string()));
    sliceWindow.show();
    QCoreApplication::processEvents();
    SliceDock* dock = sliceWindow.sliceDock(SliceAxis::Inline);
    std::vector<double> update, paint;
    for (int i = 0; i < 12; ++i) {
        dock->slider()->setValue(i % 4);
        update.push_back(dock->view()->lastUpdateMilliseconds());
        QElapsedTimer p;
        p.start();
        dock->view()->repaint();
        paint.push_back(static_cast<double>(p.nsecsElapsed()) / 1e6);
    }
    std::printf(
        "\n| slice | dock view | update: extract + colour (ms, median) | repaint (ms, median) "
        "|\n|---|---|---|---|\n");
    std::printf("| 1024 × 1024 inline (float32) | %d×%d | %.2f | %.2f |\n", dock->view()->width(),
                dock->view()->height(), median(update), median(paint));
    return 0;
}
