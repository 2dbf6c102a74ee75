// The main window on a synthetic survey: the slice docks show data, moving the inline slider with
// real key events changes the inline view's image and the session's position, and a second survey
// goes to the same docks.
#include <QDockWidget>
#include <QMenu>
#include <QMenuBar>
#include <QSignalSpy>
#include <QSlider>
#include <QtTest>

#include <map>

#include "QtTestSupport.h"
#include "docks/SessionDock.h"
#include "docks/SliceDock.h"
#include "workspace/MainWindow.h"

using namespace penumbra;
using namespace penumbra::ui;

class MainWindowTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        dataset_ = test::makeSyntheticDataset(test::qtScratchDir("main_window") / "synth");
    }

    void slicesShowSeismicData() {
        MainWindow window;
        window.openSession(std::make_unique<SurveySession>(openDataset(dataset_)));
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        for (SliceAxis axis : {SliceAxis::Inline, SliceAxis::Crossline, SliceAxis::Time}) {
            SliceDock* dock = window.sliceDock(axis);
            QVERIFY(dock);
            QVERIFY(dock->isVisible());
            const QImage& image = dock->view()->image();
            QVERIFY(!image.isNull());
            // Red (positive), blue (negative) and near-white (zero) all occur in real seismic.
            int red = 0, blue = 0;
            for (int y = 0; y < image.height(); ++y)
                for (int x = 0; x < image.width(); ++x) {
                    const QRgb c = image.pixel(x, y);
                    red += qRed(c) > qBlue(c) + 60;
                    blue += qBlue(c) > qRed(c) + 60;
                }
            QVERIFY2(red > image.width() * image.height() / 50, axisName(axis));
            QVERIFY2(blue > image.width() * image.height() / 50, axisName(axis));
        }
        const QImage& inlineImage = window.sliceDock(SliceAxis::Inline)->view()->image();
        QCOMPARE(inlineImage.width(), 40);   // crosslines across
        QCOMPARE(inlineImage.height(), 64);  // samples down
    }

    void movingTheInlineSliderChangesTheInlineView() {
        MainWindow window;
        window.openSession(std::make_unique<SurveySession>(openDataset(dataset_)));
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        SliceDock* dock = window.sliceDock(SliceAxis::Inline);
        QSlider* slider = window.findChild<QSlider*>(QStringLiteral("inlineSlider"));
        QVERIFY(slider);
        const int before = slider->value();
        const QImage imageBefore = dock->view()->image();
        QSignalSpy moved(window.session(), &SurveySession::positionChanged);
        slider->setFocus();
        QTest::keyClick(slider, Qt::Key_PageUp);  // page step: 10 inlines
        QCOMPARE(slider->value(), before + 10);
        QCOMPARE(window.session()->index(SliceAxis::Inline), before + 10);
        QVERIFY(moved.count() >= 1);
        QVERIFY(dock->view()->image() != imageBefore);
        // The other docks keep their slices.
        QCOMPARE(window.session()->index(SliceAxis::Crossline), 20);
        QTest::keyClick(slider, Qt::Key_Home);
        QCOMPARE(window.session()->index(SliceAxis::Inline), 0);
    }

    // The docks are made once and handed each new survey: the same objects, each toggle once in
    // the View menu, showing the new survey; nothing of the old one stays reachable.
    void docksAreMadeOnceAndHandedTheNewSession() {
        const auto other = test::makeSyntheticDataset(
            test::qtScratchDir("main_window_other") / "synth", 30, 26, 48, 3);
        MainWindow window;
        const QList<QDockWidget*> before = window.findChildren<QDockWidget*>();
        QCOMPARE(before.size(), 10);
        // Every dock keeps the one contract (SessionDock) and builds a body for each session.
        for (QDockWidget* dock : before)
            QVERIFY2(qobject_cast<SessionDock*>(dock), qPrintable(dock->objectName()));
        QVERIFY(window.openPath(QString::fromStdString(dataset_.string())));
        std::map<QDockWidget*, QWidget*> firstBodies;
        for (QDockWidget* dock : before) {
            QVERIFY2(dock->widget(), qPrintable(dock->objectName()));
            firstBodies[dock] = dock->widget();
        }
        QVERIFY(window.openPath(QString::fromStdString(other.string())));
        QCOMPARE(window.findChildren<QDockWidget*>(), before);
        for (QDockWidget* dock : before) {
            QVERIFY2(dock->widget() && dock->widget() != firstBodies[dock],
                     qPrintable(dock->objectName()));
        }
        QCOMPARE(window.sliceDock(SliceAxis::Inline)->slider()->maximum(), 29);
        QCOMPARE(window.sliceDock(SliceAxis::Inline)->view()->image().width(), 26);
        for (QDockWidget* dock : before) {
            int inMenus = 0;
            for (QMenu* menu : window.menuBar()->findChildren<QMenu*>())
                inMenus += static_cast<int>(menu->actions().count(dock->toggleViewAction()));
            QVERIFY2(inMenus == 1, qPrintable(dock->objectName()));
        }
    }

  private:
    std::filesystem::path dataset_;
};

QTEST_MAIN(MainWindowTest)
#include "test_main_window.moc"
