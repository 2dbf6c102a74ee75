#include "workspace/Application.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QIcon>
#include <QMessageBox>
#include <QPixmap>
#include <QProgressDialog>
#include <QScreen>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTimer>

#include <cstdio>
#include <memory>

#include <cstdlib>

#include "penumbra/core/Error.h"
#include "penumbra/scene/DemoSurvey.h"
#include "penumbra/seismic/Dataset.h"
#include "penumbra/synthetic/Synthetic.h"
#include "views/View3D.h"
#include "workspace/MainWindow.h"
#include "workspace/RenderService.h"

namespace penumbra::ui {

void addApplicationOptions(QCommandLineParser& parser) {
    parser.addOption({QStringLiteral("demo-size"),
                      QStringLiteral("Edge of the demo survey cube (default 256)."),
                      QStringLiteral("N")});
    parser.addOption(
        {QStringLiteral("backend"),
         QStringLiteral("3D renderer: cpu, cuda or auto (CUDA when a device is present)."),
         QStringLiteral("name"), QStringLiteral("auto")});
    parser.addOption({QStringLiteral("stream"),
                      QStringLiteral("Stream an HDF5 store's survey brick by brick even where it "
                                     "would fit in memory (larger ones always are).")});
    parser.addOption({QStringLiteral("gpu-brick-budget"),
                      QStringLiteral("GPU memory for a streamed survey's bricks on the CUDA "
                                     "renderer, in MiB (default: half of the free memory)."),
                      QStringLiteral("MiB")});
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
    try {
        openDataset(demoSurveyFolder(edge));
        return demoSurveyFolder(edge);  // generated on an earlier start
    } catch (const Error&) {
        // missing or damaged: generate it below, with a progress dialog
    }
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

bool openAtStart(MainWindow& window, const QString& given, bool offerRecovery,
                 const std::function<std::filesystem::path()>& demo) {
    if (!given.isEmpty()) {
        // A project (from the command line or a double-click in the file manager) or a dataset.
        const bool opened = given.endsWith(QLatin1String(".penumbra")) ? window.openProject(given)
                                                                       : window.openPath(given);
        if (opened) return true;
    } else if (offerRecovery && window.offerUntitledRecovery()) {
        return true;
    }
    if (!window.openPath(QString::fromStdString(demo().string()))) return false;
    if (!given.isEmpty())
        window.statusBar()->showMessage(
            QObject::tr("%1 was not opened (see its message): showing the demo survey instead")
                .arg(given));
    return true;
}

int runApplication(QApplication& app, const QCommandLineParser& parser) {
    app.setWindowIcon(QIcon(QStringLiteral(":/penumbra/penumbra.svg")));
    // A screenshot run is unattended: every question and error goes to stderr, never to a modal
    // dialog that nobody will close.
    const bool unattended = parser.isSet(QStringLiteral("screenshot"));
    auto fail = [&](const QString& message) {
        if (unattended)
            std::fprintf(stderr, "penumbra: %s\n", message.toLocal8Bit().constData());
        else
            QMessageBox::critical(nullptr, QObject::tr("Penumbra"), message);
        return 1;
    };
    render::Backend backend = render::Backend::Auto;
    try {
        backend = render::parseBackend(parser.value(QStringLiteral("backend")).toStdString());
    } catch (const std::exception& e) {
        return fail(QString::fromLocal8Bit(e.what()));
    }
    int demoSize = 0;
    if (parser.isSet(QStringLiteral("demo-size"))) {
        bool ok = false;
        demoSize = parser.value(QStringLiteral("demo-size")).toInt(&ok);
        if (!ok || demoSize < 32 || demoSize > 2048)
            return fail(QObject::tr("--demo-size must be a whole number in [32, 2048], not '%1'")
                            .arg(parser.value(QStringLiteral("demo-size"))));
    }
    std::size_t gpuBrickBudget = 0;
    if (parser.isSet(QStringLiteral("gpu-brick-budget"))) {
        bool ok = false;
        const qlonglong mib = parser.value(QStringLiteral("gpu-brick-budget")).toLongLong(&ok);
        if (!ok || mib < 1 || mib > (qlonglong(1) << 30))
            return fail(QObject::tr("--gpu-brick-budget must be a whole number of MiB in [1, "
                                    "1073741824], not '%1'")
                            .arg(parser.value(QStringLiteral("gpu-brick-budget"))));
        gpuBrickBudget = static_cast<std::size_t>(mib) << 20;
    }
    MainWindow window(backend);
    window.renderService()->setBrickBudget(gpuBrickBudget);
    if (parser.isSet(QStringLiteral("stream")))
        window.projectController()->setStoreAccess(StoreAccess::Streamed);
    if (unattended)
        window.setPromptHandler([](MainWindow::Prompt prompt, const QString& text) {
            std::fprintf(stderr, "penumbra: %s\n", text.toLocal8Bit().constData());
            switch (prompt) {
                case MainWindow::Prompt::LockedElsewhere:
                    return QMessageBox::Open;  // read-only: a screenshot changes nothing
                case MainWindow::Prompt::Recover:
                    return QMessageBox::Ignore;  // keep the recovery file for the user
                case MainWindow::Prompt::Warnings:
                    return QMessageBox::Ok;
                default:
                    return QMessageBox::Cancel;
            }
        });
    const QString given =
        parser.positionalArguments().isEmpty() ? QString() : parser.positionalArguments().first();
    try {
        if (unattended) {
            // A screenshot of something else than what was asked for would mislead a script:
            // the file given opens, or the run fails (its error is on stderr).
            if (!given.isEmpty()) {
                const bool opened = given.endsWith(QLatin1String(".penumbra"))
                                        ? window.openProject(given)
                                        : window.openPath(given);
                if (!opened) return 1;
            } else if (!window.openPath(QString::fromStdString(
                           ensureDemoSurveyWithDialog(&window, demoSize).string()))) {
                return 1;
            }
        } else if (!openAtStart(window, given, true,
                                [&] { return ensureDemoSurveyWithDialog(&window, demoSize); })) {
            return 1;
        }
    } catch (const Error& e) {
        return fail(QString::fromStdString(e.what()));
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
                         [take, &window](render::Quality quality, double, const QString&) {
                             // A streamed survey's final frame once its bricks are all in.
                             if (quality == render::Quality::Final && !window.view3D()->refining())
                                 QTimer::singleShot(300, take);
                         });
        QTimer::singleShot(60000, &window, take);
    }
    return app.exec();
}

}  // namespace penumbra::ui
