#include <cstdio>

#include "Cli.h"

namespace penumbra::cli {

namespace {
const Subcommand kSubcommands[] = {
    {"synth", "generate the synthetic survey (volume, SEG-Y, true horizons)", runSynth},
    {"survey-info", "print the geometry of a SEG-Y file (JSON with --json)", runSurveyInfo},
    {"import", "import a SEG-Y file into a dataset folder", runImport},
    {"render", "render a volume headlessly (directional occlusion or emission-absorption)",
     runRender},
    {"track", "auto-track a horizon from seeds and write it as ASCII (IL XL Z)", runTrack},
    {"new-project", "create a project for a dataset, with horizons from ASCII files",
     runNewProject},
};
}  // namespace

const Subcommand* findSubcommand(const QString& name) {
    for (const auto& s : kSubcommands)
        if (name == QLatin1String(s.name)) return &s;
    return nullptr;
}

QString subcommandSummary() {
    QString text = QStringLiteral("Commands (penumbra <command> --help for their options):\n");
    for (const auto& s : kSubcommands)
        text += QStringLiteral("  %1  %2\n")
                    .arg(QLatin1String(s.name), -13)
                    .arg(QLatin1String(s.summary));
    return text;
}

void printError(const QString& message) {
    std::fprintf(stderr, "penumbra: %s\n", message.toLocal8Bit().constData());
    std::fflush(stderr);
}

void printLine(const QString& line) {
    std::fprintf(stdout, "%s\n", line.toLocal8Bit().constData());
    std::fflush(stdout);
}

}  // namespace penumbra::cli
