// A Qt host of its own loads the installed suite module plugin (issue "A suite module a host
// application can embed", part 3, item 2, against the install tree): the plugin from
// <prefix>/lib/penumbra/plugins, the interface from <prefix>/include/penumbra/ui/SuiteModule.h,
// nothing else of Penumbra. Penumbra's docks and actions appear beside the host's menu, a
// project opens through the interface, a step of the inline slider changes the 3D view's image,
// and uninstall() leaves only the host's own menu, action and centre.
//   plugin_host <plugin .so> <project .penumbra>
#include <QApplication>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QImage>
#include <QLabel>
#include <QMainWindow>
#include <QMenuBar>
#include <QPluginLoader>
#include <QSlider>
#include <QTest>

#include <cstdio>

#include "penumbra/ui/SuiteModule.h"

namespace {

int failures = 0;
void check(bool ok, const QString& what) {
    std::printf("%s: %s\n", ok ? "ok" : "FAILED", qPrintable(what));
    failures += ok ? 0 : 1;
}

// Waits (events running) until the widget's picture differs from `before`, or 30 s.
QImage changedPicture(QWidget* widget, const QImage& before) {
    QElapsedTimer timer;
    timer.start();
    QImage now;
    do {
        QTest::qWait(50);
        now = widget->grab().toImage();
    } while (now == before && timer.elapsed() < 30000);
    return now;
}

}  // namespace

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    if (argc != 3) {
        std::fprintf(stderr, "usage: plugin_host PLUGIN PROJECT\n");
        return 2;
    }
    QPluginLoader loader(QString::fromLocal8Bit(argv[1]));
    auto* module = qobject_cast<penumbra::ui::SuiteModule*>(loader.instance());
    check(module != nullptr, "the plugin loads and implements SuiteModule " +
                                 (module ? QString() : loader.errorString()));
    if (!module) return 1;

    QMainWindow host;
    QAction* own = host.menuBar()->addMenu(QStringLiteral("&Host"))->addAction("Host action");
    auto* centre = new QLabel(QStringLiteral("the host's own view"));
    host.setCentralWidget(centre);
    host.resize(1280, 860);
    penumbra::ui::HostServices services;
    services.backend = penumbra::render::Backend::Cpu;
    module->install(host, services);
    host.show();
    check(QTest::qWaitForWindowExposed(&host), "the host window is shown");
    check(host.findChildren<QDockWidget*>().size() == 11,
          QStringLiteral("Penumbra's 11 docks are in the host (%1)")
              .arg(host.findChildren<QDockWidget*>().size()));
    check(host.menuBar()->actions().size() == 7, "the host's menu and Penumbra's six");
    check(host.findChild<QAction*>(QStringLiteral("save")) != nullptr, "Penumbra's Save action");

    check(module->openPath(QString::fromLocal8Bit(argv[2])), "the project opens");
    QWidget* view = host.findChild<QWidget*>(QStringLiteral("view3D"));
    auto* inlineDock = host.findChild<QDockWidget*>(QStringLiteral("inlineDock"));
    QSlider* slider = inlineDock ? inlineDock->findChild<QSlider*>() : nullptr;
    check(view && slider, "the 3D view and the inline slider are there");
    if (view && slider) {
        // The final frame (the status bar says so), then one step of the inline: the 3D picture
        // changes with it.
        auto* frameTime = host.findChild<QLabel*>(QStringLiteral("frameTime"));
        check(frameTime &&
                  QTest::qWaitFor(
                      [&] { return frameTime->text().contains(QStringLiteral("final")); }, 60000),
              "a final 3D frame is shown");
        const QImage settled = view->grab().toImage();
        const int value = slider->value();
        slider->setFocus();
        QTest::keyClick(slider, Qt::Key_Right);
        check(slider->value() == value + 1, "the inline steps by one");
        check(changedPicture(view, settled) != settled, "the 3D view shows the moved plane");
    }

    check(module->maybeClose(), "nothing to ask on close");
    module->uninstall();
    check(host.findChildren<QDockWidget*>().isEmpty(), "uninstall removes every dock");
    check(host.findChild<QAction*>(QStringLiteral("save")) == nullptr,
          "uninstall removes Penumbra's actions");
    check(host.menuBar()->actions().size() == 1 && own->parent() != nullptr,
          "the host's own menu stays");
    check(host.centralWidget() == centre, "the host's own centre stays");
    return failures == 0 ? 0 : 1;
}
