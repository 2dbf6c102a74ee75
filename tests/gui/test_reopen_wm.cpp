// Save, quit and reopen under a real window manager (issue "Daily-use defects", part 1): a
// window manager maximises a window a moment after it is mapped, at its normal size. A dock layout
// restored before that was stretched to the maximised size, so that every dock came back at
// another size than it was saved with. Here the test has its own X server (Xvfb) and window
// manager (openbox), and the docks must come back at their saved sizes.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <QDockWidget>
#include <QScreen>
#include <QSettings>
#include <QtTest>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "QtTestSupport.h"
#include "WorkspaceTestSupport.h"
#include "penumbra/project/Project.h"
#include "workspace/MainWindow.h"

using namespace penumbra;
using namespace penumbra::ui;
namespace fs = std::filesystem;

namespace {

std::vector<pid_t> g_children;

// Starts a program found on PATH; its output goes to /dev/null except `fdToKeep`.
pid_t start(const std::vector<std::string>& args, int fdToKeep = -1) {
    const pid_t pid = fork();
    if (pid != 0) return pid;
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    for (int fd = 3; fd < 256; ++fd)
        if (fd != fdToKeep) close(fd);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
}

bool onPath(const char* program) {
    const std::string command = std::string("command -v ") + program + " > /dev/null 2>&1";
    return std::system(command.c_str()) == 0;
}

// An X server of its own: Xvfb writes its display number to the pipe once it accepts clients.
bool startDisplay() {
    int fds[2];
    if (pipe(fds) != 0) return false;
    g_children.push_back(start({"Xvfb", "-displayfd", std::to_string(fds[1]), "-screen", "0",
                                "1920x1080x24", "-nolisten", "tcp"},
                               fds[1]));
    close(fds[1]);
    std::string number;
    char c = 0;
    while (read(fds[0], &c, 1) == 1 && c != '\n') number += c;
    close(fds[0]);
    if (number.empty()) return false;
    setenv("DISPLAY", (":" + number).c_str(), 1);
    g_children.push_back(start({"openbox"}));
    return true;
}

std::unique_ptr<MainWindow> newWindow() {
    auto window = std::make_unique<MainWindow>(render::Backend::Cpu);
    window->setPromptHandler(
        [](MainWindow::Prompt, const QString&) { return QMessageBox::Discard; });
    return window;
}

bool maximised(MainWindow& window) {
    return window.isMaximized() &&
           window.frameGeometry().size() == window.screen()->availableGeometry().size();
}

// The first run: the dataset opened, the window shown at its normal size, then maximised.
bool openMaximised(MainWindow& window, const fs::path& dataset) {
    if (!window.openPath(QString::fromStdString(dataset.string()))) return false;
    window.resize(1280, 800);
    window.show();
    if (!QTest::qWaitForWindowExposed(&window)) return false;
    window.showMaximized();
    return QTest::qWaitFor([&] { return maximised(window); }, 10000);
}

// The second run, in runApplication's order: window, project, show; the window manager
// maximises it after it is mapped.
bool reopenMaximised(MainWindow& window, const fs::path& manifest) {
    if (!window.openProject(QString::fromStdString(manifest.string()))) return false;
    window.show();
    if (!QTest::qWaitForWindowExposed(&window)) return false;
    return QTest::qWaitFor([&] { return maximised(window); }, 10000);
}

// Each shown dock's size.
std::map<QString, QSize> dockSizes(MainWindow& window) {
    std::map<QString, QSize> sizes;
    for (QDockWidget* dock : window.findChildren<QDockWidget*>())
        if (dock->isVisible()) sizes[dock->objectName()] = dock->size();
    return sizes;
}

QString describe(const std::map<QString, QSize>& sizes) {
    QStringList out;
    for (const auto& [name, size] : sizes)
        out << QStringLiteral("%1 %2×%3").arg(name).arg(size.width()).arg(size.height());
    return out.join(QStringLiteral(", "));
}

bool sameSizes(const std::map<QString, QSize>& a, const std::map<QString, QSize>& b) {
    if (a.size() != b.size()) return false;
    for (const auto& [name, size] : a) {
        const auto other = b.find(name);
        // A pixel of rounding between the splitters' proportions and pixels.
        if (other == b.end() || std::abs(other->second.width() - size.width()) > 1 ||
            std::abs(other->second.height() - size.height()) > 1)
            return false;
    }
    return true;
}

}  // namespace

class ReopenUnderWindowManagerTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        test::startWorkspaceTests(QStringLiteral("reopen-wm"));
        scratch_ = fs::absolute(test::qtScratchDir("reopen-wm"));
        dataset_ = test::makeSyntheticDataset(scratch_ / "synth", 40, 36, 48, 3);
        // The window manager runs once a new window gets its frame. A window mapped before it
        // started may keep none: a new probe each time.
        bool framed = false;
        for (int attempt = 0; attempt < 20 && !framed; ++attempt) {
            QWidget probe;
            probe.resize(200, 100);
            probe.show();
            framed = QTest::qWaitFor(
                [&] { return probe.frameGeometry().size() != probe.geometry().size(); }, 1000);
        }
        QVERIFY2(framed, "openbox did not manage a window within 20 s");
    }

    void cleanup() { QSettings().clear(); }

    void maximisedLayoutComesBackAtItsSizes() {
        const fs::path manifest = scratch_ / "p" / "synth.penumbra";
        std::map<QString, QSize> saved;
        {
            auto window = newWindow();
            QVERIFY(openMaximised(*window, dataset_));
            // Sizes of the interpreter's own, not the defaults.
            auto* tf = window->findChild<QDockWidget*>(QStringLiteral("transferFunctionDock"));
            auto* inlines = window->findChild<QDockWidget*>(QStringLiteral("inlineDock"));
            QVERIFY(tf && inlines);
            const int tfHeight = tf->height(), inlineWidth = inlines->width();
            window->resizeDocks({tf}, {tfHeight + 120}, Qt::Vertical);
            window->resizeDocks({inlines}, {inlineWidth + 150}, Qt::Horizontal);
            QTRY_VERIFY(tf->height() > tfHeight + 40 && inlines->width() > inlineWidth + 40);
            saved = dockSizes(*window);
            QVERIFY(window->saveProjectAs(QString::fromStdString(manifest.string())));
            QVERIFY(window->close());
        }
        auto window = newWindow();
        QVERIFY(reopenMaximised(*window, manifest));
        QTRY_VERIFY2_WITH_TIMEOUT(sameSizes(dockSizes(*window), saved),
                                  qPrintable(QStringLiteral("saved: %1\nreopened: %2")
                                                 .arg(describe(saved))
                                                 .arg(describe(dockSizes(*window)))),
                                  5000);
        QVERIFY(window->close());
    }

  private:
    fs::path scratch_, dataset_;
};

int main(int argc, char** argv) {
    for (const char* program : {"Xvfb", "openbox"})
        if (!onPath(program)) {
            std::printf("SKIP: %s is not installed (scripts/install-deps installs it)\n", program);
            return 77;
        }
    if (!startDisplay()) {
        std::printf("FAIL: Xvfb did not start\n");
        return 1;
    }
    qputenv("QT_QPA_PLATFORM", "xcb");
    int status = 0;
    {
        QApplication app(argc, argv);
        ReopenUnderWindowManagerTest test;
        status = QTest::qExec(&test, argc, argv);
    }
    for (auto it = g_children.rbegin(); it != g_children.rend(); ++it) {
        kill(*it, SIGTERM);
        waitpid(*it, nullptr, 0);
    }
    return status;
}

#include "test_reopen_wm.moc"
