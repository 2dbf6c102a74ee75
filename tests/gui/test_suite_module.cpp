// A host that is not Penumbra loads the suite module as a Qt plugin (issue "A suite module a
// host application can embed", part 3, item 2): a QMainWindow with a menu and a centre of its
// own. Installed, Penumbra's docks, menus and actions appear beside the host's (the 3D view in a
// dock, the centre being the host's); a project opens through the interface; a key on the inline
// slider moves the 3D inline plane; uninstall() removes every dock, menu and action it added and
// leaves the host's; and it installs again.
#include <QDockWidget>
#include <QLabel>
#include <QMenuBar>
#include <QPluginLoader>
#include <QProcess>
#include <QSlider>
#include <QtTest>

#include <filesystem>

#include "QtTestSupport.h"
#include "penumbra/ui/SuiteModule.h"
#include "penumbra/ui/SurveySession.h"

using namespace penumbra;
using namespace penumbra::ui;
namespace fs = std::filesystem;

namespace {

QStringList menuTitles(QMainWindow& host) {
    QStringList titles;
    for (QAction* a : host.menuBar()->actions()) titles << a->text();
    return titles;
}

}  // namespace

class SuiteModuleTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        QCoreApplication::setOrganizationName(QStringLiteral("PenumbraTests"));
        QCoreApplication::setApplicationName(QStringLiteral("gui_suite_module"));
    }

    void pluginInstallsIntoAForeignHostAndUninstallsCompletely() {
        const fs::path dir = test::qtScratchDir("suite_module");
        const fs::path dataset = test::makeSyntheticDataset(dir / "dataset", 30, 26, 48);
        const QString manifest = QString::fromStdString((dir / "project/p.penumbra").string());
        QProcess cli;
        cli.start(QStringLiteral(PENUMBRA_CLI_PATH),
                  {QStringLiteral("new-project"), QStringLiteral("--volume"),
                   QString::fromStdString(dataset.string()), QStringLiteral("--out"), manifest});
        QVERIFY(cli.waitForFinished(60000) && cli.exitCode() == 0);

        QPluginLoader loader(QStringLiteral(PENUMBRA_SUITE_PLUGIN_PATH));
        QObject* instance = loader.instance();
        QVERIFY2(instance, qPrintable(loader.errorString()));
        QCOMPARE(loader.metaData().value(QStringLiteral("IID")).toString(),
                 QStringLiteral(PenumbraSuiteModule_iid));
        auto* module = qobject_cast<SuiteModule*>(instance);
        QVERIFY(module);
        QCOMPARE(module->name(), QStringLiteral("Penumbra"));

        QMainWindow host;
        QMenu* own = host.menuBar()->addMenu(QStringLiteral("&Host"));
        QAction* ownAction = own->addAction(QStringLiteral("Host action"));
        ownAction->setObjectName(QStringLiteral("hostAction"));
        auto* centre = new QLabel(QStringLiteral("the host's own view"));
        host.setCentralWidget(centre);
        host.resize(1400, 900);
        QString title;
        HostServices services;
        services.backend = render::Backend::Cpu;
        services.setTitle = [&](const QString& t, bool) { title = t; };

        for (int round = 1; round <= 2; ++round) {
            module->install(host, services);
            QVERIFY(module->installed());
            host.show();
            QVERIFY(QTest::qWaitForWindowExposed(&host));
            // Penumbra's docks (the 3D view among them), menus and actions, beside the host's.
            const QList<QDockWidget*> docks = host.findChildren<QDockWidget*>();
            QCOMPARE(docks.size(), 11);
            QVERIFY(host.findChild<QDockWidget*>(QStringLiteral("view3dDock")));
            QCOMPARE(host.centralWidget(), centre);
            QCOMPARE(menuTitles(host),
                     QStringList({QStringLiteral("&Host"), QStringLiteral("&File"),
                                  QStringLiteral("&Edit"), QStringLiteral("&View"),
                                  QStringLiteral("&Horizons"), QStringLiteral("&Analysis"),
                                  QStringLiteral("&Help")}));
            auto* save = host.findChild<QAction*>(QStringLiteral("save"));
            QVERIFY(save);
            QCOMPARE(save->shortcut(), QKeySequence(QKeySequence::Save));

            // A project through the interface; an inline step moves the 3D plane.
            QVERIFY(module->openPath(manifest));
            SurveySession* session = module->session();
            QVERIFY(session);
            QVERIFY2(title.startsWith(QStringLiteral("p")), qPrintable(title));
            auto* slider =
                host.findChild<QDockWidget*>(QStringLiteral("inlineDock"))->findChild<QSlider*>();
            QVERIFY(slider);
            const int before = session->index(SliceAxis::Inline);
            const float planeBefore = session->scene().planes.at(0).position;
            slider->setFocus();
            QTest::keyClick(slider, Qt::Key_Right);
            QCOMPARE(session->index(SliceAxis::Inline), before + 1);
            QCOMPARE(session->scene().planes.at(0).position, planeBefore + 1.0f);

            QVERIFY(module->maybeClose());
            module->uninstall();
            QVERIFY(!module->installed());
            QVERIFY(!module->session());
            QCOMPARE(host.findChildren<QDockWidget*>().size(), 0);
            QVERIFY(!host.findChild<QAction*>(QStringLiteral("save")));
            QVERIFY(!host.findChild<QSlider*>());
            QCOMPARE(menuTitles(host), QStringList({QStringLiteral("&Host")}));
            QCOMPARE(host.findChild<QAction*>(QStringLiteral("hostAction")), ownAction);
            QCOMPARE(host.centralWidget(), centre);
        }
    }
};

QTEST_MAIN(SuiteModuleTest)
#include "test_suite_module.moc"
