// Save, quit and reopen (issue "Daily-use defects", part 1): a project saved from a maximised
// window with a moved dock layout reopens in a new window, in the order the app uses (window made,
// project opened, window shown), with its layout, at several sizes; a layout that cannot be
// restored is dropped with a message. The screen is 1920×1080 (the offscreen platform's JSON
// configuration, written by main below), so that a maximised window is larger than its normal
// size, as on a desktop.
#include <QDockWidget>
#include <QFile>
#include <QSettings>
#include <QStatusBar>
#include <QtTest>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "QtTestSupport.h"
#include "WorkspaceTestSupport.h"
#include "penumbra/project/Project.h"
#include "views/View3D.h"
#include "workspace/MainWindow.h"

using namespace penumbra;
using namespace penumbra::ui;
namespace fs = std::filesystem;

namespace {

std::unique_ptr<MainWindow> newWindow() {
    auto window = std::make_unique<MainWindow>(render::Backend::Cpu);
    window->setPromptHandler(
        [](MainWindow::Prompt, const QString&) { return QMessageBox::Discard; });
    return window;
}

QDockWidget* dockNamed(MainWindow& window, const char* name) {
    return window.findChild<QDockWidget*>(QString::fromLatin1(name));
}

// Where each dock is: its area, whether it floats or is hidden, and the docks tabbed with it.
QStringList layoutOf(MainWindow& window) {
    QStringList out;
    for (QDockWidget* dock : window.findChildren<QDockWidget*>()) {
        QStringList tabbed;
        for (QDockWidget* other : window.tabifiedDockWidgets(dock)) tabbed << other->objectName();
        tabbed.sort();
        out << QStringLiteral("%1 area %2%3%4 tabbed [%5]")
                   .arg(dock->objectName())
                   .arg(static_cast<int>(window.dockWidgetArea(dock)))
                   .arg(dock->isFloating() ? QStringLiteral(" floating") : QString())
                   .arg(dock->isHidden() ? QStringLiteral(" hidden") : QString())
                   .arg(tabbed.join(QLatin1Char(',')));
    }
    out.sort();
    return out;
}

// The two non-default layouts an interpreter might leave: 1, the base map moved to the right
// and the survey readout hidden; 2, the three slice views tabbed in one bottom dock and the
// transfer function moved to the left.
void arrange(MainWindow& window, int layout) {
    if (layout == 1) {
        window.addDockWidget(Qt::RightDockWidgetArea, dockNamed(window, "baseMapDock"));
        dockNamed(window, "surveyInfoDock")->hide();
    } else {
        window.tabifyDockWidget(dockNamed(window, "inlineDock"),
                                dockNamed(window, "crosslineDock"));
        window.tabifyDockWidget(dockNamed(window, "crosslineDock"), dockNamed(window, "timeDock"));
        window.addDockWidget(Qt::LeftDockWidgetArea, dockNamed(window, "transferFunctionDock"));
    }
}

bool waitForMaximised(MainWindow& window) {
    const QSize screen = window.screen()->availableGeometry().size();
    return QTest::qWaitFor(
        [&] { return window.isMaximized() && window.frameGeometry().size() == screen; });
}

}  // namespace

class ReopenTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        test::startWorkspaceTests(QStringLiteral("reopen"));
        scratch_ = fs::absolute(test::qtScratchDir("reopen"));
        dataset_ = test::makeSyntheticDataset(scratch_ / "synth", 40, 36, 48, 3);
        QCOMPARE(QGuiApplication::primaryScreen()->availableGeometry().size(), QSize(1920, 1080));
    }

    void cleanup() { QSettings().clear(); }

    void maximisedLayoutSavedQuitAndReopened_data() {
        QTest::addColumn<QSize>("normalSize");
        QTest::addColumn<int>("layout");
        for (const QSize size : {QSize(1024, 700), QSize(1440, 900), QSize(1920, 1080)})
            for (int layout : {1, 2})
                QTest::addRow("%dx%d, layout %d", size.width(), size.height(), layout)
                    << size << layout;
    }

    void maximisedLayoutSavedQuitAndReopened() {
        QFETCH(QSize, normalSize);
        QFETCH(int, layout);
        const fs::path manifest = scratch_ /
                                  QStringLiteral("p%1x%2-%3")
                                      .arg(normalSize.width())
                                      .arg(normalSize.height())
                                      .arg(layout)
                                      .toStdString() /
                                  "synth.penumbra";
        QStringList saved;
        {
            // The first run: open, size, maximise, move docks, Ctrl+S, Ctrl+Q.
            auto window = newWindow();
            QVERIFY(window->openPath(QString::fromStdString(dataset_.string())));
            window->resize(normalSize);
            window->show();
            QVERIFY(QTest::qWaitForWindowExposed(window.get()));
            window->showMaximized();
            QVERIFY(waitForMaximised(*window));
            arrange(*window, layout);
            QCoreApplication::processEvents();
            saved = layoutOf(*window);
            QVERIFY(window->saveProjectAs(QString::fromStdString(manifest.string())));
            QVERIFY(window->close());
        }
        QVERIFY(!QSettings().value(QStringLiteral("mainWindow/state")).toByteArray().isEmpty());
        QVERIFY(!loadProject(manifest).state.view.dockState.empty());
        // The second run, in runApplication's order: window, project, show.
        auto window = newWindow();
        QVERIFY(window->openProject(QString::fromStdString(manifest.string())));
        window->show();
        QVERIFY(QTest::qWaitForWindowExposed(window.get()));
        QVERIFY(waitForMaximised(*window));
        QTRY_COMPARE(layoutOf(*window), saved);
        const QSize central = window->centralWidget()->size();
        QVERIFY2(
            central.width() >= 400 && central.height() >= 300,
            qPrintable(QStringLiteral("3D view %1×%2").arg(central.width()).arg(central.height())));
        // The project is not modified by reopening it, and it closes (the lock goes with it).
        QVERIFY(!window->isProjectModified());
        QVERIFY(window->close());
        window.reset();
        QVERIFY(!fs::exists(lockPath(manifest)));
    }

    void unreadableLayoutIsDroppedWithAMessage() {
        const fs::path manifest = scratch_ / "garbled" / "synth.penumbra";
        QStringList defaults;
        {
            auto window = newWindow();
            QVERIFY(window->openPath(QString::fromStdString(dataset_.string())));
            window->show();
            QVERIFY(QTest::qWaitForWindowExposed(window.get()));
            QCoreApplication::processEvents();
            defaults = layoutOf(*window);
            window->showMaximized();
            QVERIFY(waitForMaximised(*window));
            QVERIFY(window->saveProjectAs(QString::fromStdString(manifest.string())));
            QVERIFY(window->close());
        }
        QSettings().clear();
        ProjectState state = loadProject(manifest).state;
        state.view.dockState = QByteArray("not a dock layout").toBase64().toStdString();
        saveProject(manifest, state);
        auto window = newWindow();
        QVERIFY(window->openProject(QString::fromStdString(manifest.string())));
        window->show();
        QVERIFY(QTest::qWaitForWindowExposed(window.get()));
        QTRY_VERIFY(window->statusBar()->currentMessage().contains(QStringLiteral("dock layout")));
        QCOMPARE(layoutOf(*window), defaults);
        QVERIFY(window->close());
    }

  private:
    fs::path scratch_, dataset_;
};

// The offscreen platform with a 1920×1080 screen (its JSON configuration), set before the
// application exists.
int main(int argc, char** argv) {
    const fs::path config = fs::temp_directory_path() / "penumbra-gui-reopen-screen.json";
    {
        QFile file(QString::fromStdString(config.string()));
        if (!file.open(QIODevice::WriteOnly)) return 1;
        file.write(R"({"screens": [{"name": "reopen", "x": 0, "y": 0, "width": 1920,
                       "height": 1080, "logicalDpi": 96, "logicalBaseDpi": 96, "dpr": 1}]})");
    }
    qputenv("QT_QPA_PLATFORM", QByteArray("offscreen:configfile=") + config.string().c_str());
    QApplication app(argc, argv);
    ReopenTest test;
    return QTest::qExec(&test, argc, argv);
}

#include "test_reopen.moc"
