// penumbra-cli: the headless commands alone (synth, survey-info, import, render, track,
// new-project), for machines without a display or the GUI libraries. It links no Qt Widgets or
// Qt Gui (a ctest checks its dynamic libraries); `penumbra <command>` runs the same code.
#include <QCoreApplication>

#include <csignal>
#include <cstdio>
#include <exception>

#include "cli/Cli.h"

int main(int argc, char** argv) {
    std::signal(SIGXFSZ, SIG_IGN);  // a file-size limit is reported like a full disk
    QCoreApplication app(argc, argv);
    penumbra::cli::describeApplication(app);
    const QStringList all = app.arguments();
    if (all.size() < 2 || all[1] == QLatin1String("--help") || all[1] == QLatin1String("-h")) {
        std::printf("Usage: penumbra-cli <command> [options]\n\n%s",
                    penumbra::cli::subcommandSummary().toLocal8Bit().constData());
        return all.size() < 2 ? 1 : 0;
    }
    if (all[1] == QLatin1String("--version") || all[1] == QLatin1String("-v")) {
        std::printf("penumbra-cli %s\n", PENUMBRA_VERSION);
        return 0;
    }
    const auto* command = penumbra::cli::findSubcommand(all[1]);
    if (!command) {
        penumbra::cli::printError(
            QStringLiteral("unknown command '%1' (penumbra-cli --help)").arg(all[1]));
        return 1;
    }
    try {
        return penumbra::cli::runSubcommand(*command, all);
    } catch (const std::exception& e) {
        penumbra::cli::printError(QString::fromLocal8Bit(e.what()));
        return 1;
    }
}
