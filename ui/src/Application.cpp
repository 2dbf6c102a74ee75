#include "penumbra/ui/Application.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QIcon>
#include <QMessageBox>
#include <QPixmap>
#include <QProgressDialog>
#include <QScreen>
#include <QStandardPaths>
#include <QTimer>

#include <cstdio>
#include <memory>

#include <cstdlib>

#include "View3D.h"
#include "penumbra/core/Error.h"
#include "penumbra/seismic/Dataset.h"
#include "penumbra/synthetic/Synthetic.h"
#include "penumbra/ui/DemoSurvey.h"
#include "penumbra/ui/MainWindow.h"

namespace penumbra::ui {

void addApplicationOptions(QCommandLineParser& parser) {
    parser.addOption({QStringLiteral("demo-size"),
                      QStringLiteral("Edge of the demo survey cube (default 256)."),
                      QStringLiteral("N")});
    parser.addOption(
        {QStringLiteral("backend"),
         QStringLiteral("3D renderer: cpu, cuda or auto (CUDA when a device is present)."),
         QStringLiteral("name"), QStringLiteral("auto")});
    parser.addOption({QStringLiteral("screenshot"),
                      QStringLiteral("Save a PNG of the whole window once it is shown, then quit."),
                      QStringLiteral("FILE")});
}

bool displayAvailable() {
    const char* platform = std::getenv("QT_QPA_PLATFORM");
    if (platform && *platform) return true;
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    return (display && *display) || (wayland && *wayland);
}

std::filesystem::path ensureDemoSurveyWithDialog(QWidget* progressParent, int edge) {
    edge = demoEdge(edge);
    if (std::filesystem::exists(demoSurveyFolder(edge) / kVolumeFileName))
        return ensureDemoSurvey(edge);
    QProgressDialog progress(
        QObject::tr("Generating the demo survey (%1 × %1 × %1, once)…").arg(edge), QString(), 0,
        100, progressParent);
    progress.setWindowModality(Qt::ApplicationModal);
    progress.setMinimumDuration(300);
    return ensureDemoSurvey(edge, [&](double f) {
        progress.setValue(static_cast<int>(f * 100));
        return true;
    });
}

int runApplication(QApplication& app, const QCommandLineParser& parser) {
    app.setWindowIcon(QIcon(QStringLiteral(":/penumbra/penumbra.svg")));
    render::Backend backend = render::Backend::Auto;
    try {
        backend = render::parseBackend(parser.value(QStringLiteral("backend")).toStdString());
    } catch (const std::exception& e) {
        QMessageBox::critical(nullptr, QObject::tr("Penumbra"), QString::fromLocal8Bit(e.what()));
        return 1;
    }
    MainWindow window(backend);
    try {
        const QString given = parser.positionalArguments().isEmpty()
                                  ? QString()
                                  : parser.positionalArguments().first();
        if (given.endsWith(QLatin1String(".penumbra"))) {
            // A project (from the command line or a double-click in the file manager).
            if (!window.openProject(given)) return 1;
        } else if (!given.isEmpty()) {
            if (!window.openPath(given)) return 1;
        } else if (!window.offerUntitledRecovery()) {
            const std::filesystem::path demo = ensureDemoSurveyWithDialog(
                &window, parser.value(QStringLiteral("demo-size")).toInt());
            if (!window.openPath(QString::fromStdString(demo.string()))) return 1;
        }
    } catch (const Error& e) {
        QMessageBox::critical(nullptr, QObject::tr("Penumbra"), QString::fromStdString(e.what()));
        return 1;
    }
    window.show();
    if (parser.isSet(QStringLiteral("screenshot"))) {
        const QString file = parser.value(QStringLiteral("screenshot"));
        // Once the 3D view shows its first final-quality frame (or after a minute at most).
        auto shoot = std::make_shared<bool>(false);
        auto take = [&window, file, shoot] {
            if (*shoot) return;
            *shoot = true;
            // What is on screen (GL content included), not a re-render of the widgets.
            QPixmap shot = window.screen()->grabWindow(window.winId());
            if (shot.isNull()) shot = window.grab();
            const bool saved = shot.save(file);
            if (!saved)
                std::fprintf(stderr, "penumbra: %s: cannot save screenshot\n",
                             file.toLocal8Bit().constData());
            QApplication::exit(saved ? 0 : 1);
        };
        QObject::connect(window.view3D(), &View3D::frameShown, &window,
                         [take](render::Quality quality, double, const QString&) {
                             if (quality == render::Quality::Final) QTimer::singleShot(300, take);
                         });
        QTimer::singleShot(60000, &window, take);
    }
    return app.exec();
}

}  // namespace penumbra::ui
