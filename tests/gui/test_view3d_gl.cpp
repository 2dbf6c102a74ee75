// The 3D view on a real OpenGL context (Mesa llvmpipe under Xvfb): it takes the copy-from-host
// path (interop needs a CUDA device on the GL's GPU), logs it, and shows the rendered frame.
#include <QtTest>

#include "QtTestSupport.h"
#include "View3D.h"
#include "penumbra/ui/MainWindow.h"

using namespace penumbra;
using namespace penumbra::ui;

class View3DGlTest : public QObject {
    Q_OBJECT
  private slots:
    void showsTheFrameThroughOpenGl() {
        if (QGuiApplication::platformName() == QLatin1String("offscreen"))
            QSKIP("needs a display with OpenGL (run under xvfb-run)");
        QStandardPaths::setTestModeEnabled(true);
        const auto dataset =
            test::makeSyntheticDataset(test::qtScratchDir("view3d-gl") / "synth", 32, 32, 40);
        MainWindow window(render::Backend::Cpu);
        window.resize(900, 640);
        QVERIFY(window.openPath(QString::fromStdString(dataset.string())));
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        View3D* view = window.view3D();
        QVERIFY(view->usesOpenGl());
        QTRY_VERIFY_WITH_TIMEOUT(
            view->framesShown() > 0 && view->frameQuality() == render::Quality::Final, 60000);
        QVERIFY2(view->pathDescription().startsWith(QStringLiteral("copy from host memory")),
                 qPrintable(view->pathDescription()));
        // The frame holds the volume: many distinct colours, not a blank background.
        const QImage& frame = view->frame();
        QCOMPARE(frame.size(), view->size() * view->devicePixelRatioF());
        QSet<QRgb> colours;
        for (int y = 0; y < frame.height(); y += 4)
            for (int x = 0; x < frame.width(); x += 4) colours.insert(frame.pixel(x, y));
        QVERIFY2(colours.size() > 200, qPrintable(QString::number(colours.size())));
    }
};

QTEST_MAIN(View3DGlTest)
#include "test_view3d_gl.moc"
