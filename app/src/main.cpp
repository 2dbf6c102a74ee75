// penumbra: the desktop application and its command-line interface.
//   penumbra                      opens the workspace on the built-in demo survey
//   penumbra DATASET|PROJECT      opens a dataset folder, a .pvol volume or a .penumbra project
//   penumbra <command> ...        headless commands (synth, ...), no display needed
#include <QApplication>
#include <QCommandLineParser>
#include <QCoreApplication>

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <exception>

#include "cli/Cli.h"
#include "penumbra/core/Error.h"
#include "workspace/Application.h"

namespace {

void addGuiOptions(QCommandLineParser& parser) {
    parser.setApplicationDescription(
        QStringLiteral("Penumbra %1: seismic interpretation with directional-occlusion volume "
                       "rendering.\n\n%2")
            .arg(QStringLiteral(PENUMBRA_VERSION), penumbra::cli::subcommandSummary()));
    parser.addHelpOption();
    parser.addVersionOption();
    parser.addPositionalArgument(
        QStringLiteral("path"),
        QStringLiteral("Dataset folder, .pvol volume or .penumbra project to open "
                       "(default: the built-in demo survey)."),
        QStringLiteral("[path]"));
    penumbra::ui::addApplicationOptions(parser);
}

bool wantsOnlyHelpOrVersion(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
        const char* a = argv[i];
        if (!std::strcmp(a, "--help") || !std::strcmp(a, "-h") || !std::strcmp(a, "--help-all") ||
            !std::strcmp(a, "--version") || !std::strcmp(a, "-v"))
            return true;
    }
    return false;
}

}  // namespace

int main(int argc, char** argv) {
    // A write past a file-size limit (ulimit -f) then fails with EFBIG and is reported like a
    // full disk, instead of killing the process half-way through a file.
    std::signal(SIGXFSZ, SIG_IGN);
    try {
        if (argc > 1) {
            if (const auto* command =
                    penumbra::cli::findSubcommand(QString::fromLocal8Bit(argv[1]))) {
                QCoreApplication app(argc, argv);
                penumbra::cli::describeApplication(app);
                return penumbra::cli::runSubcommand(*command, app.arguments());
            }
        }
        if (wantsOnlyHelpOrVersion(argc, argv)) {
            // Answered without a display: --help and --version must work on a headless machine.
            QCoreApplication app(argc, argv);
            penumbra::cli::describeApplication(app);
            QCommandLineParser parser;
            addGuiOptions(parser);
            parser.process(app);  // prints and exits
            return 0;
        }
        if (!penumbra::ui::displayAvailable()) {
            penumbra::cli::printError(
                QStringLiteral("no display: set DISPLAY (or run under xvfb-run), or use a headless "
                               "command such as "
                               "'penumbra synth' (see penumbra --help)"));
            return 1;
        }
        QApplication app(argc, argv);
        penumbra::cli::describeApplication(app);
        QCommandLineParser parser;
        addGuiOptions(parser);
        parser.process(app);
        return penumbra::ui::runApplication(app, parser);
    } catch (const std::exception& e) {
        penumbra::cli::printError(QString::fromLocal8Bit(e.what()));
        return 1;
    }
}
