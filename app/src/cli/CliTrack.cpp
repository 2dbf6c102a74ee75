#include <QCommandLineParser>

#include <chrono>
#include <cmath>

#include <nlohmann/json.hpp>

#include "Cli.h"
#include "penumbra/core/Error.h"
#include "penumbra/horizons/Gridding.h"
#include "penumbra/horizons/HorizonIO.h"
#include "penumbra/horizons/Tracker.h"
#include "penumbra/seismic/Dataset.h"

namespace penumbra::cli {
namespace {

// "IL,XL,Z": line numbers and Z in samples of the volume (the unit of the output file, so a line
// of a horizon file can be fed back as a seed).
HorizonPick parseSeed(const QString& text, const Survey& survey) {
    const std::vector<double> v = finiteNumbers(text, 3);
    if (!v.empty()) return {v[0], v[1], survey.z.valueAt(v[2])};
    throw Error("--seed takes IL,XL,Z (Z in samples), not '" + text.toStdString() + "'");
}

}  // namespace

int runTrack(const QStringList& arguments) {
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("Tracks a horizon through a dataset from one or more seeds (breadth-first "
                       "growth with sub-sample "
                       "refinement, amplitude and waveform-correlation checks) and writes it as "
                       "ASCII: "
                       "IL XL Z per line, Z in samples of the volume, undefined traces omitted."));
    parser.addHelpOption();
    parser.addOptions({
        {"volume", "Dataset folder (from import or synth) or .pvol file.", "DIR"},
        {"seed", "Seed IL,XL,Z with Z in samples; repeat for more seeds.", "IL,XL,Z"},
        {"event", "Event to follow: peak, trough, zc+ or zc-.", "event", "peak"},
        {"window", "Search window: ±N samples around the neighbour's time.", "N", "3"},
        {"threshold", "Minimum waveform correlation (final stage).", "X", "0.85"},
        {"amplitude", "Maximum relative amplitude change from the seed (final stage).", "X", "0.5"},
        {"correlation-window", "Correlation window: ±W samples.", "W", "7"},
        {"stages", "Growth stages from strict to the final thresholds.", "N", "2"},
        {"fill", "Fill holes by interpolation within this distance (CRS units, e.g. m); 0: none.",
         "D", "0"},
        {"out", "Output horizon file.", "FILE"},
        {"json", "Print a JSON summary on stdout."},
    });
    processArguments(parser, arguments);
    if (!parser.isSet("volume") || !parser.isSet("seed") || !parser.isSet("out")) {
        printError(QStringLiteral(
            "track: --volume DIR, at least one --seed IL,XL,Z and --out FILE are required"));
        return 1;
    }
    try {
        const auto start = std::chrono::steady_clock::now();
        TrackerParams params;
        params.event = parseHorizonEvent(parser.value("event").toStdString());
        params.searchWindow = integerOption(parser, "window", 1, 64);
        params.minCorrelation = numberOption(parser, "threshold", -1, 1);
        params.maxAmplitudeChange = numberOption(parser, "amplitude", 0, 100);
        params.correlationWindow = integerOption(parser, "correlation-window", 1, 64);
        params.stages = integerOption(parser, "stages", 1, 10);
        const double fill = numberOption(parser, "fill", 0, 1e6);
        const Dataset dataset = openDataset(parser.value("volume").toStdString());

        const std::filesystem::path out = parser.value("out").toStdString();
        Horizon horizon = makeHorizon(dataset.survey, out.stem().string(), params.event);
        for (const QString& s : parser.values("seed"))
            horizon.seeds.push_back(parseSeed(s, dataset.survey));
        const TrackResult result = trackHorizon(horizon, dataset.volume, dataset.survey, params);
        for (std::size_t i : result.rejectedSeeds) {
            const HorizonPick& p = horizon.seeds[i];
            printError(QStringLiteral("track: seed %1,%2,%3 has no %4 within ±%5 samples (or lies "
                                      "outside the survey); "
                                      "skipped")
                           .arg(p.il)
                           .arg(p.xl)
                           .arg(dataset.survey.z.indexOf(p.z))
                           .arg(toString(params.event))
                           .arg(params.searchWindow));
        }
        if (result.seedsUsed == 0) throw Error("no usable seed: nothing was tracked");
        int64_t filled = 0;
        if (fill > 0) {
            GriddingParams g;
            g.maxDistance = fill;
            g.binSize = dataset.survey.binSize();
            filled = fillHoles(horizon.grid, g);
        }
        // Plain "IL XL Z" lines, Z in samples, as `penumbra synth` writes its true horizons.
        HorizonTextOptions text;
        text.zAs = HorizonZ::Samples;
        text.header = false;
        writeHorizonText(out, horizon, dataset.survey, text);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const int64_t traces = horizon.grid.size(), defined = horizon.grid.definedCount();
        if (parser.isSet("json")) {
            nlohmann::json j{{"out", out.string()},
                             {"traces", traces},
                             {"defined", defined},
                             {"interpolated", filled},
                             {"seeds_used", result.seedsUsed},
                             {"seeds_rejected", result.rejectedSeeds.size()},
                             {"accepted_per_stage", result.acceptedPerStage},
                             {"seconds", seconds}};
            printLine(QString::fromStdString(j.dump(2)));
        } else {
            printLine(
                QStringLiteral("wrote %1: %2 of %3 traces (%4 %) from %5 seed(s)%6, in %7 s")
                    .arg(parser.value("out"))
                    .arg(defined)
                    .arg(traces)
                    .arg(100.0 * double(defined) / double(std::max<int64_t>(1, traces)), 0, 'f', 1)
                    .arg(result.seedsUsed)
                    .arg(filled ? QStringLiteral(", %1 interpolated").arg(filled) : QString())
                    .arg(seconds, 0, 'f', 2));
        }
        return 0;
    } catch (const Error& e) {
        printError(QStringLiteral("track: %1").arg(QString::fromStdString(e.what())));
        return 1;
    }
}

}  // namespace penumbra::cli
