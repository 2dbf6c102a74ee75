#pragma once

#include <QStringList>

namespace penumbra::cli {

// Each subcommand parses its own arguments (argv[0] is "penumbra <name>") and returns the exit
// code: 0 on success, 1 on bad input with one readable line on stderr, 2 on bad usage.
int runSynth(const QStringList& arguments);
int runRender(const QStringList& arguments);
int runSurveyInfo(const QStringList& arguments);
int runImport(const QStringList& arguments);
int runTrack(const QStringList& arguments);
int runNewProject(const QStringList& arguments);

struct Subcommand {
    const char* name;
    const char* summary;
    int (*run)(const QStringList& arguments);
};

const Subcommand* findSubcommand(const QString& name);
QString subcommandSummary();

// Prints "penumbra: <message>" on stderr.
void printError(const QString& message);
void printLine(const QString& line);  // stdout

}  // namespace penumbra::cli
