// A host embeds the DO view alone (issue "A suite module a host application can embed", part 3,
// item 1): a DoView in a plain QWidget of the host's, on the demo survey (64³ here), with the
// session the host made from the dataset. Its final frame equals the CPU oracle's image of the
// same scene, byte for byte; a second session replaces the first without a stale frame.
#include <QStandardPaths>
#include <QVBoxLayout>
#include <QtTest>

#include <memory>

#include "QtTestSupport.h"
#include "penumbra/render/Backends.h"
#include "penumbra/scene/DemoSurvey.h"
#include "penumbra/seismic/Dataset.h"
#include "penumbra/ui/DoView.h"
#include "penumbra/ui/SurveySession.h"

using namespace penumbra;
using namespace penumbra::ui;

namespace {

// The oracle: the CPU renderer on the session's final-quality scene, as 8-bit RGBA over black.
QImage oracle(const SurveySession& session, QSize size) {
    auto cpu = render::createRenderer(render::Backend::Cpu);
    render::Image image;
    image.resize(size.width(), size.height());
    const render::Scene scene = session.scene(render::Quality::Final);
    cpu->render(scene, image);
    const std::vector<uint8_t> rgba = image.toRgba8(scene.params.background);
    return QImage(rgba.data(), size.width(), size.height(), QImage::Format_RGBA8888).copy();
}

bool waitForFinal(DoView& view, uint64_t& shown) {
    const uint64_t before = shown;
    return QTest::qWaitFor([&] { return shown > before && view.lastFrameFinal(); }, 60000);
}

}  // namespace

class DoViewTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void embeddedViewRendersAsTheCpuOracle() {
        SurveySession first(openDataset(ensureDemoSurvey(64)));
        SurveySession second(openDataset(
            test::makeSyntheticDataset(test::qtScratchDir("do_view") / "other", 40, 30, 48, 9)));

        QWidget host;  // the host's own window, with its own layout
        auto* layout = new QVBoxLayout(&host);
        auto* view = new DoView(render::Backend::Cpu, &host);
        layout->addWidget(view);
        host.resize(640, 480);
        uint64_t shown = 0;
        connect(view, &DoView::frameShown, this, [&](bool, double) { ++shown; });
        view->setSession(&first);
        host.show();
        QVERIFY(QTest::qWaitForWindowExposed(&host));
        QVERIFY(view->backendDescription().startsWith(QStringLiteral("cpu")));

        view->refresh();
        QVERIFY(waitForFinal(*view, shown));
        QImage frame = view->lastFrame().convertToFormat(QImage::Format_RGBA8888);
        QVERIFY(!frame.isNull());
        QCOMPARE(frame, oracle(first, frame.size()));

        // Another session: the next final frame is of it, and again the oracle's.
        view->setSession(&second);
        view->refresh();
        QVERIFY(waitForFinal(*view, shown));
        const QImage other = view->lastFrame().convertToFormat(QImage::Format_RGBA8888);
        QCOMPARE(other, oracle(second, other.size()));
        QVERIFY(other != frame);
        view->setSession(nullptr);
    }
};

QTEST_MAIN(DoViewTest)
#include "test_do_view.moc"
