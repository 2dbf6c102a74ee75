// A host of the widget library (Penumbra::Widgets, installed; issue "A suite module a host
// application can embed", part 3, item 1): its own QWidget with its own layout holds a DoView
// alone on the demo survey, and then the section view, the transfer-function editor and the
// horizon tools beside it on the one session the host made. The DoView's final frame equals the
// CPU oracle's image of the same scene byte for byte, before and after an edit in the editor; a
// key on the section moves the session, and so the 3D frame; the horizon tools add a horizon.
#include <QAction>
#include <QHBoxLayout>
#include <QStandardPaths>
#include <QUndoStack>
#include <QtTest>

#include <memory>

#include "penumbra/render/Backends.h"
#include "penumbra/scene/DemoSurvey.h"
#include "penumbra/ui/DoView.h"
#include "penumbra/ui/HorizonTools.h"
#include "penumbra/ui/ProjectBridge.h"
#include "penumbra/ui/SectionView.h"
#include "penumbra/ui/SurveySession.h"
#include "penumbra/ui/TransferFunctionEditor.h"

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

}  // namespace

class WidgetsHost : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void doViewAloneRendersAsTheCpuOracle() {
        std::unique_ptr<SurveySession> session = openDatasetSession(ensureDemoSurvey(48));
        QWidget host;
        auto* layout = new QHBoxLayout(&host);
        auto* view = new DoView(render::Backend::Cpu, &host);
        layout->addWidget(view);
        host.resize(400, 300);
        uint64_t shown = 0;
        connect(view, &DoView::frameShown, this, [&](bool, double) { ++shown; });
        view->setSession(session.get());
        host.show();
        QVERIFY(QTest::qWaitForWindowExposed(&host));
        QVERIFY(waitForFinal(*view, shown));
        const QImage frame = view->lastFrame().convertToFormat(QImage::Format_RGBA8888);
        QVERIFY(!frame.isNull());
        QCOMPARE(frame, oracle(*session, frame.size()));
        view->setSession(nullptr);
    }

    void theWidgetsShareTheHostsSession() {
        std::unique_ptr<SurveySession> session = openDatasetSession(ensureDemoSurvey(48));
        QUndoStack undo;  // the host's
        QWidget host;
        auto* layout = new QHBoxLayout(&host);
        auto* view = new DoView(render::Backend::Cpu, &host);
        auto* section = new SectionView(SliceAxis::Inline, &undo, &host);
        auto* editor = new TransferFunctionEditor(&undo, &host);
        auto* horizons = new HorizonTools(&undo, &host);
        for (QWidget* w : {static_cast<QWidget*>(view), static_cast<QWidget*>(section),
                           static_cast<QWidget*>(editor), static_cast<QWidget*>(horizons)})
            layout->addWidget(w);
        host.resize(1400, 500);
        uint64_t shown = 0;
        connect(view, &DoView::frameShown, this, [&](bool, double) { ++shown; });
        view->setSession(session.get());
        section->setSession(session.get());
        editor->setSession(session.get());
        horizons->setSession(session.get());
        host.show();
        QVERIFY(QTest::qWaitForWindowExposed(&host));
        QVERIFY(waitForFinal(*view, shown));
        const QImage before = view->lastFrame().convertToFormat(QImage::Format_RGBA8888);

        // A key on the section steps the session's inline, which the 3D view's plane follows.
        auto* slice = section->findChild<QWidget*>(QStringLiteral("inlineSliceView"));
        QVERIFY(slice);
        const int inlineBefore = session->index(SliceAxis::Inline);
        const QImage sectionBefore = section->grabSection();
        QTest::keyClick(slice, Qt::Key_PageUp);
        QCOMPARE(session->index(SliceAxis::Inline), inlineBefore + 10);
        QVERIFY(section->grabSection() != sectionBefore);
        QVERIFY(waitForFinal(*view, shown));
        const QImage stepped = view->lastFrame().convertToFormat(QImage::Format_RGBA8888);
        QVERIFY(stepped != before);
        QCOMPARE(stepped, oracle(*session, stepped.size()));
        QCOMPARE(undo.count(), 0);  // navigation, not an edit

        // A preset from the editor is one undoable edit on the host's stack, and the frame
        // follows it.
        const QStringList presets = editor->presetNames();
        QVERIFY(presets.size() >= 2);
        const TransferFunction tfBefore = session->transferFunction();
        for (const QString& name : presets) {  // the first that is not the one shown
            QVERIFY(editor->applyPreset(name));
            if (!(session->transferFunction() == tfBefore)) break;
        }
        QVERIFY(!(session->transferFunction() == tfBefore));
        QCOMPARE(undo.count(), 1);  // a preset equal to the shown one is no edit
        QVERIFY(waitForFinal(*view, shown));
        const QImage edited = view->lastFrame().convertToFormat(QImage::Format_RGBA8888);
        QCOMPARE(edited, oracle(*session, edited.size()));
        QVERIFY(edited != stepped);
        QVERIFY(!editor->applyPreset(QStringLiteral("no such preset")));
        QVERIFY(!editor->loadFrom(QStringLiteral("/nonexistent/tf.json")));
        QVERIFY(editor->lastError().contains(QStringLiteral("/nonexistent/tf.json")));
        undo.undo();
        QVERIFY(session->transferFunction() == tfBefore);

        // The horizon tools: a new horizon, and picking on through their action.
        const int horizonsBefore = session->horizonCount();
        horizons->newHorizon();
        QCOMPARE(session->horizonCount(), horizonsBefore + 1);
        QVERIFY(!session->pickingEnabled());
        horizons->pickAction()->trigger();
        QVERIFY(session->pickingEnabled());
        session->setPickingEnabled(false);
        QVERIFY(!horizons->pickAction()->isChecked());

        view->setSession(nullptr);
        section->setSession(nullptr);
        editor->setSession(nullptr);
        horizons->setSession(nullptr);
    }

  private:
    static bool waitForFinal(DoView& view, uint64_t& shown) {
        const uint64_t before = shown;
        return QTest::qWaitFor([&] { return shown > before && view.lastFrameFinal(); }, 60000);
    }
};

QTEST_MAIN(WidgetsHost)
#include "widgets_host.moc"
