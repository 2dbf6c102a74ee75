// The real 3D view on a GPU (label gpu): the workspace's View3D, its RenderService and the
// renderer that createRenderer chose and self-checked, in a top-level window on an X display
// (on the GPU machine: a carried Xvfb with the NVIDIA GLX vendor, tests/gpu/run-view3d.sh).
//   1. The final frame of the demo survey must come through the device-frame path (CUDA into the
//      view's GL pixel buffer) and match the CPU oracle's image of the same scene within the
//      parity tolerance. The frame is read back from that pixel buffer, so the check covers the
//      CUDA-GL copy, not only the renderer.
//   2. A scripted orbit: 60 mouse moves with the left button down, each waiting for its
//      interactive frame, then the release and the final frame. Prints the frame times.
// Without a device renderer it exits 77 (skipped), unless --allow-cpu: then the same run checks
// the host-copy path (that is how the script is tried on a machine without a GPU).
//   gpu_view3d [--edge N] [--size WxH] [--frames N] [--allow-cpu]
#include <QApplication>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QOpenGLWidget>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "Fixed8Renderer.h"
#include "penumbra/render/Backends.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/ImageDifference.h"
#include "penumbra/scene/DemoSurvey.h"
#include "penumbra/seismic/Dataset.h"
#include "penumbra/ui/SurveySession.h"
#include "views/View3D.h"
#include "workspace/RenderService.h"

using namespace penumbra;
using namespace penumbra::ui;

namespace {

struct Options {
    int edge = 256;
    int width = 1920, height = 1080;
    int frames = 60;
    bool allowCpu = false;
};

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--edge" && i + 1 < argc)
            o.edge = std::max(16, std::atoi(argv[++i]));
        else if (a == "--frames" && i + 1 < argc)
            o.frames = std::max(1, std::atoi(argv[++i]));
        else if (a == "--size" && i + 1 < argc)
            std::sscanf(argv[++i], "%dx%d", &o.width, &o.height);
        else if (a == "--allow-cpu")
            o.allowCpu = true;
        else {
            std::fprintf(stderr, "gpu_view3d: unknown argument '%s'\n", a.c_str());
            std::exit(2);
        }
    }
    return o;
}

std::vector<glm::vec4> toFloat(const QImage& rgba8) {
    std::vector<glm::vec4> pixels;
    pixels.reserve(static_cast<std::size_t>(rgba8.width()) * rgba8.height());
    for (int y = 0; y < rgba8.height(); ++y) {
        const uchar* row = rgba8.constScanLine(y);
        for (int x = 0; x < rgba8.width(); ++x)
            pixels.emplace_back(row[4 * x] / 255.0f, row[4 * x + 1] / 255.0f,
                                row[4 * x + 2] / 255.0f, row[4 * x + 3] / 255.0f);
    }
    return pixels;
}

// Runs the event loop until `done` or `timeoutMs`; false on timeout.
template <class Done>
bool waitFor(Done done, int timeoutMs) {
    QElapsedTimer clock;
    clock.start();
    while (!done()) {
        if (clock.elapsed() > timeoutMs) return false;
        QCoreApplication::processEvents(QEventLoop::AllEvents | QEventLoop::WaitForMoreEvents, 10);
    }
    return true;
}

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return -1.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
}

void sendMouse(QWidget* target, QEvent::Type type, QPoint at, Qt::MouseButtons buttons) {
    QMouseEvent event(type, QPointF(at), target->mapToGlobal(QPointF(at)), Qt::LeftButton, buttons,
                      Qt::NoModifier);
    QCoreApplication::sendEvent(target, &event);
}

// The shared objects this process has mapped from outside `prefix` (what a carried runtime did
// not bring: glibc, glvnd and the GPU driver on the GPU machine).
std::string loadedOutside(const std::string& prefix) {
    std::ifstream maps("/proc/self/maps");
    std::set<std::string> outside;
    for (std::string line; std::getline(maps, line);) {
        const auto slash = line.find('/');
        if (slash == std::string::npos) continue;
        const std::string path = line.substr(slash);
        if (path.find(".so") == std::string::npos || path.rfind(prefix, 0) == 0) continue;
        outside.insert(path);
    }
    std::string list;
    for (const auto& path : outside) list += (list.empty() ? "" : " ") + path;
    return list;
}

// For each pixel of the shown frame off the oracle's by more than the outlier threshold (at most
// 8, the worst first): where it is, both values, the nearest oracle value among its 8 neighbours,
// and the nearest among oracle images with the camera moved by a tenth of a pixel up, down, left
// and right. A pixel that a tenth of a pixel's move brings within the tolerance sits on an edge
// of the scene (a plane's or a surface's rim), where the two backends' rounding of the hit test
// decides between two colours. Last, the oracle with 8-bit trilinear weights, as the texture
// unit has them.
void describeOutliers(const QImage& shown, const std::vector<uint8_t>& oracle8,
                      const render::Scene& scene) {
    const int w = shown.width(), h = shown.height();
    auto channelDiff = [](const uchar* a, const uint8_t* b) {
        int worst = 0;
        for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(int(a[c]) - int(b[c])));
        return worst;
    };
    const int threshold = static_cast<int>(0.03 * 255.0);
    std::vector<std::pair<int, int>> outliers;  // (difference, pixel index)
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int diff =
                channelDiff(shown.constScanLine(y) + 4 * x, oracle8.data() + 4 * (y * w + x));
            if (diff > threshold) outliers.emplace_back(diff, y * w + x);
        }
    std::sort(outliers.rbegin(), outliers.rend());
    if (outliers.size() > 8) outliers.resize(8);

    const float pixelDegrees = scene.camera.fieldOfViewDegrees / static_cast<float>(h);
    const float moves[4][2] = {{0.1f, 0}, {-0.1f, 0}, {0, 0.1f}, {0, -0.1f}};
    std::vector<std::vector<uint8_t>> moved;
    for (const auto& m : moves) {
        render::Scene s = scene;
        s.camera.orbit(m[0] * pixelDegrees, m[1] * pixelDegrees);
        render::Image image;
        image.resize(w, h);
        render::CpuRenderer().render(s, image);
        moved.push_back(image.toRgba8(s.params.background));
    }
    // The oracle with the texture unit's 8-bit trilinear weights emulated (gpu_parity's
    // comparison): near it where the exact oracle is far, the cause is the weights.
    render::Image fixed8Image;
    fixed8Image.resize(w, h);
    render::test::Fixed8Renderer(render::CpuRenderer::Weights::Fixed8Round)
        .render(scene, fixed8Image);
    const std::vector<uint8_t> fixed8 = fixed8Image.toRgba8(scene.params.background);
    for (const auto& [diff, index] : outliers) {
        const int x = index % w, y = index / w;
        const uchar* got = shown.constScanLine(y) + 4 * x;
        const uint8_t* want = oracle8.data() + 4 * index;
        int nearestNeighbour = 255;
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const int nx = x + dx, ny = y + dy;
                if ((dx || dy) && nx >= 0 && ny >= 0 && nx < w && ny < h)
                    nearestNeighbour = std::min(
                        nearestNeighbour, channelDiff(got, oracle8.data() + 4 * (ny * w + nx)));
            }
        int nearestMoved = 255;
        for (const auto& image : moved)
            nearestMoved = std::min(nearestMoved, channelDiff(got, image.data() + 4 * index));
        std::printf(
            "  outlier (%d, %d): shown %d %d %d %d, oracle %d %d %d %d (off by %d/255); nearest "
            "neighbour of the oracle off by %d/255; oracle with the camera moved 0.1 px off by "
            "%d/255; oracle with 8-bit weights off by %d/255\n",
            x, y, got[0], got[1], got[2], got[3], want[0], want[1], want[2], want[3], diff,
            nearestNeighbour, nearestMoved, channelDiff(got, fixed8.data() + 4 * index));
    }
}

}  // namespace

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QCoreApplication::setOrganizationName(QStringLiteral("PenumbraGpuView3d"));
    const Options options = parse(argc, argv);
    std::printf("display: %s\n", qPrintable(QGuiApplication::platformName()));

    std::string chosen;
    std::unique_ptr<render::Renderer> renderer;
    try {
        renderer = render::createRenderer(render::Backend::Auto, &chosen);
    } catch (const std::exception& e) {
        std::printf("FAIL: no renderer: %s\n", e.what());
        return 1;
    }
    std::printf("renderer: %s\n", chosen.c_str());
    const bool device = renderer->deviceImages() != nullptr;
    if (!device && !options.allowCpu) {
        std::printf("SKIP: no self-checked device renderer (%s)\n", chosen.c_str());
        return 77;
    }
    if (!View3D::openGlAvailable()) {
        std::printf("FAIL: the display gives no OpenGL context\n");
        return 1;
    }

    const auto folder = ensureDemoSurvey(options.edge);
    std::printf("survey: demo %d³ float32, window %d×%d\n", options.edge, options.width,
                options.height);
    SurveySession session(openDataset(folder));
    RenderService service(std::move(renderer), chosen);
    View3D view(&service);
    view.resize(options.width, options.height);
    view.setSession(&session);
    view.show();

    int status = 0;
    uint64_t finals = 0, interactives = 0;
    std::vector<double> interactiveMs;
    double finalMs = -1;
    QObject::connect(&view, &View3D::frameShown,
                     [&](render::Quality quality, double ms, const QString&) {
                         if (quality == render::Quality::Final)
                             ++finals, finalMs = ms;
                         else
                             ++interactives, interactiveMs.push_back(ms);
                     });
    if (!waitFor([&] { return finals > 0; }, 120000)) {
        std::printf("FAIL: no final frame within 120 s (%s)\n", qPrintable(view.pathDescription()));
        return 1;
    }
    std::printf("image path: %s\n", qPrintable(view.pathDescription()));
    if (device && !view.usesDeviceFrames()) {
        std::printf("FAIL: a device renderer, but frames come through host memory\n");
        status = 1;
    }

    // 1. The frame as it reached GL against the CPU oracle on the same scene. Both are 8-bit
    //    composites over the same background; rounding moves a channel by 1/255 only where the two
    //    values straddle a step, so the measure stays within the float images' parity tolerance.
    const QImage shown = view.shownFrame();
    if (shown.isNull()) {
        std::printf("FAIL: no frame to read back\n");
        return 1;
    }
    const render::Scene scene = view.sceneAt(render::Quality::Final);
    std::printf(
        "scene: %s, %zu slice planes, %zu horizons (reveal %.2f), camera %s az %.1f el %.1f, "
        "step %.2f, occlusion interval %d\n",
        render::toString(scene.params.shading), scene.planes.size(), scene.surfaces.size(),
        scene.params.surfaceReveal, scene.camera.orthographic ? "orthographic" : "perspective",
        scene.camera.azimuthDegrees, scene.camera.elevationDegrees, scene.params.step,
        scene.params.occlusionInterval);
    render::CpuRenderer oracle;
    render::Image expected;
    expected.resize(shown.width(), shown.height());
    oracle.render(scene, expected);
    const std::vector<uint8_t> oracle8 = expected.toRgba8(scene.params.background);
    QImage oracleImage(oracle8.data(), shown.width(), shown.height(), QImage::Format_RGBA8888);
    const render::ChannelDifference d = render::compareImages(
        toFloat(shown.convertToFormat(QImage::Format_RGBA8888)), toFloat(oracleImage));
    const bool parity = render::withinParityTolerance(d);
    std::printf(
        "parity %s: frame %d×%d against the CPU oracle: max |Δ| r %.4f g %.4f b %.4f a %.4f, mean "
        "%.5f %.5f %.5f, %.0f of %d pixels over 0.03 (tolerance max %.3f, mean %.4f)\n",
        parity ? "ok" : "FAIL", shown.width(), shown.height(), d.max[0], d.max[1], d.max[2],
        d.max[3], d.mean[0], d.mean[1], d.mean[2],
        d.outlierFraction * shown.width() * shown.height(), shown.width() * shown.height(),
        render::kParityMaxDifference, render::kParityMeanDifference);
    if (!parity) status = 1;
    if (d.outlierFraction > 0)
        describeOutliers(shown.convertToFormat(QImage::Format_RGBA8888), oracle8, scene);

    // 2. Orbit while dragging: one interactive frame per move, then the final frame.
    QWidget* target = &view;
    const QPoint start(options.width / 2, options.height / 2);
    interactiveMs.clear();
    std::vector<double> wallMs;
    sendMouse(target, QEvent::MouseButtonPress, start, Qt::LeftButton);
    QElapsedTimer drag;
    drag.start();
    for (int i = 1; i <= options.frames; ++i) {
        const uint64_t before = interactives;
        QElapsedTimer frame;
        frame.start();
        sendMouse(target, QEvent::MouseMove, start + QPoint(6 * i, (i % 10) - 5), Qt::LeftButton);
        if (!waitFor([&] { return interactives > before; }, 30000)) {
            std::printf("FAIL: no interactive frame for move %d within 30 s\n", i);
            return 1;
        }
        wallMs.push_back(static_cast<double>(frame.nsecsElapsed()) / 1e6);
    }
    const double dragSeconds = static_cast<double>(drag.nsecsElapsed()) / 1e9;
    const uint64_t finalsBefore = finals;
    QElapsedTimer settle;
    settle.start();
    sendMouse(target, QEvent::MouseButtonRelease, start + QPoint(6 * options.frames, 0),
              Qt::NoButton);
    if (!waitFor([&] { return finals > finalsBefore; }, 120000)) {
        std::printf("FAIL: no final frame after the drag within 120 s\n");
        return 1;
    }
    const double settleMs = static_cast<double>(settle.nsecsElapsed()) / 1e6;
    std::printf(
        "orbit: %d moves in %.2f s (%.1f frames/s on screen); interactive frame render "
        "median %.2f ms, p90 %.2f ms; move to frame on screen median %.2f ms, p90 %.2f "
        "ms\n",
        options.frames, dragSeconds, options.frames / dragSeconds, percentile(interactiveMs, 0.5),
        percentile(interactiveMs, 0.9), percentile(wallMs, 0.5), percentile(wallMs, 0.9));
    std::printf(
        "final frame after release: render %.2f ms, on screen after %.0f ms (of which the "
        "view waits 250 ms of idle before asking)\n",
        finalMs, settleMs);
    if (const char* carry = std::getenv("PENUMBRA_VIEW3D_CARRY"))
        std::printf("libraries from outside %s: %s\n", carry, loadedOutside(carry).c_str());
    std::printf("%s\n", status == 0 ? "gpu_view3d passed" : "gpu_view3d FAILED");
    return status;
}
