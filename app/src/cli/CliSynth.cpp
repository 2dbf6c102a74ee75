#include <QCommandLineParser>
#include <QRegularExpression>

#include <chrono>

#include "Cli.h"
#include "CliVolumeOutput.h"
#include "penumbra/core/Error.h"
#include "penumbra/seismic/Segy.h"
#include "penumbra/synthetic/Synthetic.h"
#include "penumbra/volume/VolumeFile.h"

namespace penumbra::cli {
namespace {

VolumeShape parseSize(const QString& text) {
    const QStringList parts = text.split(QLatin1Char('x'));
    if (parts.size() != 1 && parts.size() != 3)
        throw Error("--size takes N or NILxNXLxNZ, e.g. 128 or 200x180x256");
    int64_t dims[3];
    for (int i = 0; i < 3; ++i) {
        bool ok = false;
        dims[i] = parts[parts.size() == 1 ? 0 : i].toLongLong(&ok);
        if (!ok || dims[i] <= 0)
            throw Error("--size: '" + text.toStdString() + "' is not a positive size");
    }
    return {dims[0], dims[1], dims[2]};
}

}  // namespace

int runSynth(const QStringList& arguments) {
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Generates the synthetic survey: layered reflectivity with gentle folds, two normal faults "
        "of known "
        "throw, a channel, a Ricker wavelet and noise, georeferenced at F3 (EPSG:23031). Writes "
        "survey.json, "
        "volume.pvol (or volume.h5 with --format hdf5, written streaming for surveys larger "
        "than memory), horizon_<k>.txt (IL XL Z, Z in samples) and synthetic.json into DIR."));
    parser.addHelpOption();
    parser.addOptions({
        {"size", "Cube edge N, or NILxNXLxNZ.", "N", "128"},
        {"seed", "Random seed (the survey is a deterministic function of it).", "N", "1"},
        {"snr", "Signal-to-noise ratio (RMS); 0 for no noise.", "X", "8"},
        {"frequency", "Ricker peak frequency in Hz (25–40).", "Hz", "30"},
        {"out", "Output folder.", "DIR"},
        {"force", "Replace the dataset that DIR already holds."},
        {"segy", "Also write SEG-Y to FILE.", "FILE"},
        {"segy-format", "SEG-Y sample format code: 1, 2, 3, 5 or 8.", "code", "5"},
        {"segy-endian", "SEG-Y byte order: big or little.", "order", "big"},
        {"segy-sorting", "SEG-Y trace order: inline or crossline.", "sorting", "inline"},
    });
    parser.addOptions(volumeOutputOptions(true, "pvol"));
    processArguments(parser, arguments);
    if (!parser.isSet("out")) {
        printError(QStringLiteral("synth: --out DIR is required"));
        return 1;
    }
    try {
        SyntheticSpec spec;
        spec.shape = parseSize(parser.value("size"));
        bool ok = false;
        spec.seed = parser.value("seed").toULongLong(&ok);
        if (!ok) throw Error("--seed must be a non-negative integer");
        spec.snr = numberOption(parser, "snr", 0, 1e6);
        spec.peakFrequencyHz = numberOption(parser, "frequency", 5, 120);
        SyntheticOutput output;
        const VolumeOutput volume = volumeOutput(parser, true);
        output.store = volume.store;
        output.format = volume.type;
        output.storeOptions = volume.storeOptions;
        const QString format = toString(volume.type);
        output.existing =
            parser.isSet("force") ? ExistingDataset::Replace : ExistingDataset::Refuse;
        // The SEG-Y options too are checked before any work.
        SegyWriteOptions segy;
        segy.format =
            sampleFormatFromCode(integerOption(parser, "segy-format", 1, 16), "--segy-format");
        const QString endian = parser.value("segy-endian");
        if (endian != "big" && endian != "little")
            throw Error("--segy-endian must be big or little");
        segy.endianness = endian == "big" ? SegyEndianness::Big : SegyEndianness::Little;
        const QString sorting = parser.value("segy-sorting");
        if (sorting != "inline" && sorting != "crossline")
            throw Error("--segy-sorting must be inline or crossline");
        segy.sorting = sorting == "inline" ? SegySorting::Inline : SegySorting::Crossline;

        const auto start = std::chrono::steady_clock::now();
        const std::filesystem::path out = parser.value("out").toStdString();
        SyntheticModel model(spec);
        int lastPercent = -1;
        writeSyntheticDataset(model, out, output, [&](double f) {
            const int percent = static_cast<int>(f * 100);
            if (percent / 10 != lastPercent / 10)
                std::fprintf(stderr, "synth: %3d %%\r", percent), std::fflush(stderr);
            lastPercent = percent;
            return true;
        });
        std::fprintf(stderr, "\n");
        if (parser.isSet("segy")) {
            // SEG-Y holds the float32 amplitudes (not the uint8 codes), made trace by trace
            // (fill()'s voxels, bit for bit) so that the cube is never in memory.
            const double sigma = model.noiseSigma();
            const double gain = writeSegy(
                parser.value("segy").toStdString(), spec.shape,
                [&](int64_t il, int64_t xl, float* out) { model.trace(il, xl, sigma, out); },
                model.survey(), segy);
            printLine(QStringLiteral("wrote SEG-Y %1 (%2, %3-endian, %4-sorted, integer gain %5)")
                          .arg(parser.value("segy"), QString::fromStdString(describe(segy.format)),
                               endian, sorting)
                          .arg(gain));
        }
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        printLine(QStringLiteral("wrote %1: %2 x %3 x %4 %5 voxels, %6 true horizons, in %7 s")
                      .arg(parser.value("out"))
                      .arg(spec.shape.inlines)
                      .arg(spec.shape.crosslines)
                      .arg(spec.shape.samples)
                      .arg(format)
                      .arg(model.horizonCount())
                      .arg(seconds, 0, 'f', 2));
        return 0;
    } catch (const DatasetExistsError& e) {
        printError(QStringLiteral("synth: %1 (use --force to replace it)")
                       .arg(QString::fromStdString(e.what())));
        return 1;
    } catch (const Error& e) {
        printError(QStringLiteral("synth: %1").arg(QString::fromStdString(e.what())));
        return 1;
    }
}

}  // namespace penumbra::cli
