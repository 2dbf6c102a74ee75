// The 3D view on a display with OpenGL (Mesa llvmpipe under Xvfb). With the CPU renderer it makes
// no GL surface (which would have Qt composite the whole window through GL at every repaint):
// it paints the rendered frame with QPainter, and says so. With a renderer that keeps its
// frames on the device (a test renderer standing in for CUDA, given to the window through the
// device-backend seam) it renders only through that renderer, asks it for device frames, copies
// them into the pixel buffer it registered with that renderer, and shows them from the texture.
// And --backend cpu never asks the device backend anything.
#include <QLabel>
#include <QOpenGLContext>
#include <QOpenGLWidget>
#include <QtTest>

#include <atomic>
#include <mutex>

#include "QtTestSupport.h"
#include "penumbra/render/Backends.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/DeviceImages.h"
#include "views/View3D.h"
#include "workspace/MainWindow.h"

using namespace penumbra;
using namespace penumbra::ui;

namespace {

struct HostKeptImage final : render::DeviceImage {
    std::vector<uint8_t> rgba;
    int w = 0, h = 0;
    int width() const override { return w; }
    int height() const override { return h; }
};

struct RecordedTarget final : render::PixelBufferTarget {
    unsigned int buffer = 0;
    int w = 0, h = 0;
    int width() const override { return w; }
    int height() const override { return h; }
};

// The CPU renderer behind the device-frame interface: its "device" images live in host memory and
// are "copied" into the GL buffer with glBufferSubData. Device frames get a full red channel, so
// that the screen shows whether they (and not a host frame) reached it.
class DeviceFrameTestRenderer final : public render::Renderer, public render::DeviceImageRendering {
  public:
    std::string name() const override { return "test-device"; }
    render::RenderStats render(const render::Scene& scene, render::Image& image) override {
        ++hostRenders;
        return cpu_.render(scene, image);
    }
    render::DeviceImageRendering* deviceImages() override { return this; }
    std::shared_ptr<const render::DeviceImage> renderDeviceImage(
        const render::Scene& scene, int width, int height, render::RenderStats& stats) override {
        ++deviceRenders;
        render::Image image;
        image.resize(width, height);
        stats = cpu_.render(scene, image);
        stats.backend = name();
        auto kept = std::make_shared<HostKeptImage>();
        kept->rgba = image.toRgba8(scene.params.background);
        for (std::size_t i = 0; i < kept->rgba.size(); i += 4) kept->rgba[i] = 255;
        kept->w = width;
        kept->h = height;
        return kept;
    }
    std::unique_ptr<render::PixelBufferTarget> registerPixelBuffer(unsigned int buffer, int width,
                                                                   int height) override {
        auto target = std::make_unique<RecordedTarget>();
        target->buffer = buffer;
        target->w = width;
        target->h = height;
        std::lock_guard lock(mutex_);
        registered.push_back(buffer);
        return target;
    }
    void copyToPixelBuffer(const render::DeviceImage& image,
                           render::PixelBufferTarget& target) override {
        const auto& kept = dynamic_cast<const HostKeptImage&>(image);
        const auto& into = dynamic_cast<RecordedTarget&>(target);
        QOpenGLFunctions* gl = QOpenGLContext::currentContext()->functions();
        gl->glBindBuffer(GL_PIXEL_UNPACK_BUFFER, into.buffer);
        gl->glBufferSubData(GL_PIXEL_UNPACK_BUFFER, 0, static_cast<GLsizeiptr>(kept.rgba.size()),
                            kept.rgba.data());
        gl->glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
        std::lock_guard lock(mutex_);
        copiedInto.push_back(into.buffer);
    }

    std::atomic<int> hostRenders{0}, deviceRenders{0};
    std::vector<unsigned int> registered, copiedInto;  // under mutex_ (GUI thread only, in fact)

  private:
    render::CpuRenderer cpu_{1};
    std::mutex mutex_;
};

}  // namespace

class View3DGlTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        if (QGuiApplication::platformName() == QLatin1String("offscreen"))
            QSKIP("needs a display with OpenGL (run under xvfb-run)");
        QStandardPaths::setTestModeEnabled(true);
        dataset_ =
            test::makeSyntheticDataset(test::qtScratchDir("view3d-gl") / "synth", 32, 32, 40);
    }

    void paintsCpuFramesWithoutOpenGl() {
        MainWindow window(render::Backend::Cpu);
        window.resize(900, 640);
        QVERIFY(window.openPath(QString::fromStdString(dataset_.string())));
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        View3D* view = window.view3D();
        QVERIFY(!view->usesOpenGl());
        QVERIFY(window.findChildren<QOpenGLWidget*>().isEmpty());
        // A final frame of the view's size: the window's layout may still resize the view after
        // a first final frame (a loaded machine shows that one before the resize's).
        QTRY_VERIFY_WITH_TIMEOUT(
            view->framesShown() > 0 && view->frameQuality() == render::Quality::Final &&
                view->frame().size() == view->size() * view->devicePixelRatioF(),
            60000);
        QVERIFY2(view->pathDescription().startsWith(QStringLiteral("QPainter (frames in host")),
                 qPrintable(view->pathDescription()));
        const auto* status = window.findChild<QLabel*>(QStringLiteral("frameTime"));
        QVERIFY2(status->text().contains(QStringLiteral("cpu, host copy")),
                 qPrintable(status->text()));
        // The frame holds the volume: many distinct colours, not a blank background.
        const QImage& frame = view->frame();
        QCOMPARE(frame.size(), view->size() * view->devicePixelRatioF());
        QSet<QRgb> colours;
        for (int y = 0; y < frame.height(); y += 4)
            for (int x = 0; x < frame.width(); x += 4) colours.insert(frame.pixel(x, y));
        QVERIFY2(colours.size() > 200, qPrintable(QString::number(colours.size())));
        // And on screen: the view's pixels as the display shows them hold it too.
        const QImage shown = window.screen()
                                 ->grabWindow(view->winId(), 0, 0, view->width(), view->height())
                                 .toImage();
        QSet<QRgb> onScreen;
        for (int y = 0; y < shown.height(); y += 4)
            for (int x = 0; x < shown.width(); x += 4) onScreen.insert(shown.pixel(x, y));
        QVERIFY2(onScreen.size() > 200, qPrintable(QString::number(onScreen.size())));
    }

    // The view renders only through the service's renderer, and puts its device frames on screen
    // through the pixel buffer registered with that renderer.
    void deviceFramesGoThroughTheServicesRendererAndItsTarget() {
        DeviceFrameTestRenderer* made = nullptr;
        int checkRenders = 0;
        const render::DeviceBackend device{[](std::string* detail) {
                                               if (detail) *detail = "test device";
                                               return true;
                                           },
                                           [&]() -> std::unique_ptr<render::Renderer> {
                                               auto renderer =
                                                   std::make_unique<DeviceFrameTestRenderer>();
                                               made = renderer.get();
                                               return renderer;
                                           }};
        MainWindow window(render::Backend::Auto, device);
        QVERIFY(made);  // chosen: it passed the self-check
        QCOMPARE(&window.renderService()->renderer(), static_cast<render::Renderer*>(made));
        checkRenders = made->hostRenders;  // the self-check's frames
        QVERIFY(checkRenders > 0);
        window.resize(900, 640);
        QVERIFY(window.openPath(QString::fromStdString(dataset_.string())));
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        View3D* view = window.view3D();
        QTRY_VERIFY_WITH_TIMEOUT(
            view->framesShown() > 0 && view->frameQuality() == render::Quality::Final, 60000);
        QVERIFY2(view->pathDescription().startsWith(QStringLiteral("device frames")),
                 qPrintable(view->pathDescription()));
        QVERIFY(made->deviceRenders > 0);
        QCOMPARE(made->hostRenders.load(), checkRenders);  // no host frame for the view
        QVERIFY(!made->registered.empty() && !made->copiedInto.empty());
        for (unsigned int buffer : made->copiedInto)
            QVERIFY(std::find(made->registered.begin(), made->registered.end(), buffer) !=
                    made->registered.end());
        QVERIFY(view->frame().isNull());  // nothing came through host memory
        // The status bar says which renderer and which path.
        const auto* status = window.findChild<QLabel*>(QStringLiteral("frameTime"));
        QVERIFY2(status->text().contains(QStringLiteral("test-device, device frames")),
                 qPrintable(status->text()));
        // On screen: the device frame's full red channel, and the volume's many colours.
        auto* canvas = view->findChild<QOpenGLWidget*>();
        QVERIFY(canvas);
        const QImage shown = canvas->grabFramebuffer();
        QSet<QRgb> colours;
        int red = 0, samples = 0;
        for (int y = 40; y < shown.height() - 40; y += 6)
            for (int x = 60; x < shown.width() - 60; x += 6) {
                const QRgb p = shown.pixel(x, y);
                colours.insert(p);
                red += qRed(p) == 255;
                ++samples;
            }
        QVERIFY2(red > samples * 9 / 10,
                 qPrintable(QStringLiteral("%1 of %2").arg(red).arg(samples)));
        QVERIFY2(colours.size() > 100, qPrintable(QString::number(colours.size())));
    }

    // --backend cpu asks the device backend nothing: no query, no renderer, no device context.
    void cpuBackendNeverAsksTheDeviceBackend() {
        int asked = 0;
        const render::DeviceBackend device{[&](std::string*) { return ++asked, true; },
                                           [&]() -> std::unique_ptr<render::Renderer> {
                                               ++asked;
                                               return std::make_unique<DeviceFrameTestRenderer>();
                                           }};
        MainWindow window(render::Backend::Cpu, device);
        QCOMPARE(asked, 0);
        QCOMPARE(QString::fromStdString(window.renderService()->renderer().name()),
                 QStringLiteral("cpu"));
    }

  private:
    std::filesystem::path dataset_;
};

QTEST_MAIN(View3DGlTest)
#include "test_view3d_gl.moc"
