#pragma once

#include <QCommandLineOption>
#include <QStringList>

#include <string>
#include <vector>

class QCommandLineParser;
class QCoreApplication;

namespace penumbra {
enum class HorizonZ;  // penumbra/horizons/HorizonIO.h
}

namespace penumbra::cli {

// Each subcommand parses its own arguments (argv[0] is "penumbra <name>") and returns the exit
// code: 0 on success, 1 on any error (bad usage, bad input, a failed write) with one readable line
// on stderr. QCommandLineParser answers unknown options with 1 too.
int runSynth(const QStringList& arguments);
int runRender(const QStringList& arguments);
int runSurveyInfo(const QStringList& arguments);
int runImport(const QStringList& arguments);
int runConvert(const QStringList& arguments);
int runTrack(const QStringList& arguments);
int runNewProject(const QStringList& arguments);
int runAttribute(const QStringList& arguments);
int runGrid(const QStringList& arguments);

struct Subcommand {
    const char* name;
    const char* summary;
    int (*run)(const QStringList& arguments);
};

const Subcommand* findSubcommand(const QString& name);
// Runs `command` on the program's arguments (the program, the command's name, its arguments),
// and fails (status 1) when standard output could not be written: a full disk, /dev/full.
int runSubcommand(const Subcommand& command, const QStringList& programArguments);
// Name, organisation (for the data folders) and version of the application.
void describeApplication(QCoreApplication& app);
QString subcommandSummary();

// Numeric option values. Each accepts only a finite number (NaN and infinity are refused) in
// [lo, hi]; integerOption only a whole number. Throws penumbra::Error("--name must be ...").
double numberOption(const QCommandLineParser& parser, const char* name, double lo, double hi);
int integerOption(const QCommandLineParser& parser, const char* name, int lo, int hi);
// "a,b,c": exactly `count` finite numbers, or none when the text is not that.
std::vector<double> finiteNumbers(const QString& text, int count);

// --horizon-z (new-project, grid): the Z of horizon files without a header, samples or survey.
QCommandLineOption horizonZOption();
HorizonZ horizonZ(const QCommandLineParser& parser);

// Prints "penumbra: <message>" on stderr.
void printError(const QString& message);
// QCommandLineParser::process, but a bad option is reported with the command named
// ("penumbra import: Unknown option 'x'.") and exit status 1; --help as process.
void processArguments(QCommandLineParser& parser, const QStringList& arguments);
void printLine(const QString& line);  // stdout

}  // namespace penumbra::cli
