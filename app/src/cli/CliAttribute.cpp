#include <QCommandLineParser>

#include <chrono>
#include <cstdio>

#include "Cli.h"
#include "penumbra/attributes/Attributes.h"
#include "penumbra/core/Error.h"

namespace penumbra::cli {

int runAttribute(const QStringList& arguments) {
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Computes a seismic attribute of a dataset as a new dataset (its survey, the attribute as "
        "a float32 HDF5 store, and attribute.json), streaming: the input is read a few inlines at "
        "a time and never whole. Definitions: docs/attributes.md."));
    parser.addHelpOption();
    parser.addOptions({
        {"volume", "The input dataset folder, .pvol or .h5.", "D"},
        {"kind", "envelope, phase, frequency, cosphase, rms or semblance.", "K"},
        {"window", "RMS and semblance: the window, ± samples (1–1000).", "N", "5"},
        {"threads", "Threads (0: one per core).", "N", "0"},
        {"out", "Output dataset folder.", "D2"},
        {"force", "Replace the dataset that D2 already holds."},
        {"quiet", "No progress output."},
    });
    processArguments(parser, arguments);
    bool progressShown = false;
    try {
        if (!parser.isSet("volume")) throw Error("--volume D is required");
        if (!parser.isSet("kind")) throw Error("--kind K is required");
        if (!parser.isSet("out")) throw Error("--out D2 is required");
        AttributeDatasetOptions options;
        const auto kind = attributeKindFromString(parser.value("kind").toStdString());
        if (!kind)
            throw Error(
                "--kind must be envelope, phase, frequency, cosphase, rms or semblance, "
                "not '" +
                parser.value("kind").toStdString() + "'");
        options.params.kind = *kind;
        if (parser.isSet("window") && !usesWindow(*kind))
            throw Error(std::string("--window applies to rms and semblance, not ") +
                        toString(*kind));
        options.params.window = integerOption(parser, "window", 1, kMaxAttributeWindow);
        options.params.threads = integerOption(parser, "threads", 0, 1024);
        options.params.sampleInterval = 0;  // from the survey
        options.existing =
            parser.isSet("force") ? ExistingDataset::Replace : ExistingDataset::Refuse;
        const bool quiet = parser.isSet("quiet");
        const auto start = std::chrono::steady_clock::now();
        int lastPercent = -1;
        const auto written = computeAttributeDataset(
            parser.value("volume").toStdString(), parser.value("out").toStdString(), options,
            [&](double f) {
                const int percent = static_cast<int>(f * 100);
                if (!quiet && percent != lastPercent) {
                    std::fprintf(stderr, "\rattribute: %3d %%", percent), std::fflush(stderr);
                    progressShown = true;
                }
                lastPercent = percent;
                return true;
            });
        if (progressShown) std::fprintf(stderr, "\n");
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        printLine(QStringLiteral("wrote %1 of %2 → %3 in %4 s")
                      .arg(QString::fromUtf8(attributeTitle(*kind)), parser.value("volume"),
                           QString::fromStdString(written.string()))
                      .arg(seconds, 0, 'f', 2));
        return 0;
    } catch (const DatasetExistsError& e) {
        if (progressShown) std::fprintf(stderr, "\n");
        printError(QStringLiteral("attribute: %1 (use --force to replace it)")
                       .arg(QString::fromStdString(e.what())));
        return 1;
    } catch (const std::exception& e) {
        if (progressShown) std::fprintf(stderr, "\n");
        printError(QStringLiteral("attribute: %1").arg(QString::fromStdString(e.what())));
        return 1;
    }
}

}  // namespace penumbra::cli
