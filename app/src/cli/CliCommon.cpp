#include <QCommandLineParser>
#include <QCoreApplication>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "Cli.h"
#include "CliVolumeOutput.h"
#include "penumbra/core/Error.h"
#include "penumbra/horizons/HorizonIO.h"

namespace penumbra::cli {

namespace {
const Subcommand kSubcommands[] = {
    {"synth", "generate the synthetic survey (volume, SEG-Y, true horizons)", runSynth},
    {"survey-info", "print the geometry of a SEG-Y file (JSON with --json)", runSurveyInfo},
    {"import", "import a SEG-Y file into a dataset folder", runImport},
    {"convert", "write a dataset again as the HDF5 store (or back to .pvol)", runConvert},
    {"render", "render a volume headlessly (directional occlusion or emission-absorption)",
     runRender},
    {"attribute", "compute a seismic attribute of a dataset (envelope, phase, ..., semblance)",
     runAttribute},
    {"grid", "exchange horizon maps and isochrons as ZMAP+ or CPS-3 grids", runGrid},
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

namespace {
int stdoutError = 0;  // the errno of the first failed write to standard output
}  // namespace

int runSubcommand(const Subcommand& command, const QStringList& programArguments) {
    // Its parser sees "<program> <command>" as the program, then the command's arguments.
    QStringList arguments = programArguments;
    arguments[0] = arguments[0] + QStringLiteral(" ") + arguments[1];
    arguments.removeAt(1);
    const int status = command.run(arguments);
    // Output that never arrived is a failure, not a success with nothing written.
    if ((std::fflush(stdout) != 0 && stdoutError == 0) || std::ferror(stdout)) {
        if (stdoutError == 0) stdoutError = errno ? errno : EIO;
        printError(QStringLiteral("%1: cannot write standard output: %2")
                       .arg(QLatin1String(command.name),
                            QString::fromLocal8Bit(std::strerror(stdoutError))));
        return status == 0 ? 1 : status;
    }
    return status;
}

void describeApplication(QCoreApplication& app) {
    app.setApplicationName(QStringLiteral("penumbra"));
    app.setOrganizationName(QStringLiteral("Penumbra"));
    app.setApplicationVersion(QStringLiteral(PENUMBRA_VERSION));
}

QString subcommandSummary() {
    QString text = QStringLiteral("Commands (penumbra <command> --help for their options):\n");
    for (const auto& s : kSubcommands)
        text += QStringLiteral("  %1  %2\n")
                    .arg(QLatin1String(s.name), -13)
                    .arg(QLatin1String(s.summary));
    return text;
}

namespace {
std::string rangeText(double lo, double hi) {
    return "[" + QString::number(lo, 'g', 10).toStdString() + ", " +
           QString::number(hi, 'g', 10).toStdString() + "]";
}
}  // namespace

double numberOption(const QCommandLineParser& parser, const char* name, double lo, double hi) {
    bool ok = false;
    const double value = parser.value(name).trimmed().toDouble(&ok);
    if (!ok || !std::isfinite(value) || value < lo || value > hi)
        throw Error(std::string("--") + name + " must be a number in " + rangeText(lo, hi) +
                    ", not '" + parser.value(name).toStdString() + "'");
    return value;
}

QList<QCommandLineOption> volumeOutputOptions(bool withType, const QString& defaultFormat) {
    QList<QCommandLineOption> options{
        {"format",
         defaultFormat == "auto"
             ? "auto (hdf5 for a cube larger than half of this machine's memory, else pvol), "
               "pvol (memory-mapped) or hdf5 (bricked store with levels of detail)."
             : "pvol (memory-mapped) or hdf5 (bricked store with levels of detail).",
         "format", defaultFormat},
        {"compression", "hdf5: none or deflate (lossless).", "method", "none"},
        {"brick-size", "hdf5: brick edge in voxels, 8 to 512.", "N", "64"},
    };
    if (withType)
        options.insert(1, {"type", "float32 (as stored) or uint8 (quantised).", "type", "float32"});
    return options;
}

VolumeOutput volumeOutput(const QCommandLineParser& parser, bool withType, bool automaticAllowed) {
    VolumeOutput out;
    const QString formatValue = parser.value("format");
    const bool formatIsType = withType && (formatValue == "float32" || formatValue == "uint8");
    if (formatValue == "hdf5")
        out.store = true;
    else if (formatValue == "auto" && automaticAllowed)
        out.automatic = true;
    else if (formatValue != "pvol" && !formatIsType)
        throw Error(automaticAllowed ? "--format must be auto, pvol or hdf5"
                                     : "--format must be pvol or hdf5");
    if (withType) {
        if (formatIsType && parser.isSet("type"))
            throw Error("--format " + formatValue.toStdString() + " and --type: give --type only");
        const QString type = formatIsType ? formatValue : parser.value("type");
        if (type == "uint8")
            out.type = VoxelType::UInt8;
        else if (type != "float32")
            throw Error("--type must be uint8 or float32");
    }
    const QString compression = parser.value("compression");
    if (compression == "deflate")
        out.storeOptions.compression = StoreCompression::Deflate;
    else if (compression != "none")
        throw Error("--compression must be none or deflate");
    out.storeOptions.brickSize = integerOption(parser, "brick-size", 8, 512);
    if (!out.store && !out.automatic && (parser.isSet("compression") || parser.isSet("brick-size")))
        throw Error("--compression and --brick-size apply to --format hdf5 only");
    return out;
}

int integerOption(const QCommandLineParser& parser, const char* name, int lo, int hi) {
    bool ok = false;
    const qlonglong value = parser.value(name).trimmed().toLongLong(&ok);
    if (!ok || value < lo || value > hi)
        throw Error(std::string("--") + name + " must be a whole number in " + rangeText(lo, hi) +
                    ", not '" + parser.value(name).toStdString() + "'");
    return static_cast<int>(value);
}

std::vector<double> finiteNumbers(const QString& text, int count) {
    const QStringList parts = text.split(QLatin1Char(','));
    if (parts.size() != count) return {};
    std::vector<double> values;
    for (const QString& part : parts) {
        bool ok = false;
        const double v = part.trimmed().toDouble(&ok);
        if (!ok || !std::isfinite(v)) return {};
        values.push_back(v);
    }
    return values;
}

QCommandLineOption horizonZOption() {
    return {"horizon-z",
            "Z of horizon files without a header: samples (as track and synth write) or survey "
            "(ms/m).",
            "unit", "samples"};
}

HorizonZ horizonZ(const QCommandLineParser& parser) {
    const QString unit = parser.value("horizon-z");
    if (unit != "samples" && unit != "survey") throw Error("--horizon-z must be samples or survey");
    return unit == "samples" ? HorizonZ::Samples : HorizonZ::SurveyUnit;
}

void printError(const QString& message) {
    std::fprintf(stderr, "penumbra: %s\n", message.toLocal8Bit().constData());
    std::fflush(stderr);
}

void processArguments(QCommandLineParser& parser, const QStringList& arguments) {
    if (!parser.parse(arguments)) {
        // arguments[0] is "<program> <command>" (main.cpp): the command's own name, as typed.
        const QString command = arguments.value(0).section(QLatin1Char('/'), -1);
        std::fprintf(stderr, "%s: %s\n", command.toLocal8Bit().constData(),
                     parser.errorText().toLocal8Bit().constData());
        std::exit(1);
    }
    if (parser.isSet(QStringLiteral("help"))) parser.showHelp(0);
}

void printLine(const QString& line) {
    std::fprintf(stdout, "%s\n", line.toLocal8Bit().constData());
    if (std::fflush(stdout) != 0 && stdoutError == 0) stdoutError = errno;
}

}  // namespace penumbra::cli
