// penumbra survey-info and penumbra import: SEG-Y geometry as JSON, and import into a dataset.
#include <QCommandLineParser>

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "Cli.h"
#include "CliVolumeOutput.h"
#include "penumbra/core/Error.h"
#include "penumbra/seismic/Import.h"
#include "penumbra/survey/Geodesy.h"

namespace penumbra::cli {
namespace {

void addSegyOptions(QCommandLineParser& parser) {
    parser.addOptions({
        {"crs", "CRS of the CDP coordinates, e.g. EPSG:23031.", "EPSG:N"},
        {"iline-byte", "Trace-header byte of the inline number.", "N", "189"},
        {"xline-byte", "Trace-header byte of the crossline number.", "N", "193"},
        {"cdpx-byte", "Trace-header byte of CDP X.", "N", "181"},
        {"cdpy-byte", "Trace-header byte of CDP Y.", "N", "185"},
        {"scalar-byte", "Trace-header byte of the coordinate scalar.", "N", "71"},
        {"endian", "Byte order: auto, big or little.", "order", "auto"},
        {"fill-missing",
         "Fill bins without a trace with zeros instead of refusing an irregular geometry."},
    });
}

int byteOption(const QCommandLineParser& parser, const char* name) {
    bool ok = false;
    const int value = parser.value(name).toInt(&ok);
    if (!ok || value < 1 || value > 237)
        throw Error(std::string("--") + name + " must be a trace-header byte position in 1–237");
    return value;
}

SegyReadOptions readOptions(const QCommandLineParser& parser) {
    SegyReadOptions options;
    options.headerBytes = {byteOption(parser, "iline-byte"), byteOption(parser, "xline-byte"),
                           byteOption(parser, "cdpx-byte"), byteOption(parser, "cdpy-byte"),
                           byteOption(parser, "scalar-byte")};
    const QString endian = parser.value("endian");
    if (endian == "big")
        options.endianness = SegyEndianness::Big;
    else if (endian == "little")
        options.endianness = SegyEndianness::Little;
    else if (endian != "auto")
        throw Error("--endian must be auto, big or little");
    options.fillMissingTraces = parser.isSet("fill-missing");
    return options;
}

// The CRS is checked before any file is read, so that a typo in it is reported as such.
std::optional<int> crsOption(const QCommandLineParser& parser) {
    if (!parser.isSet("crs")) return std::nullopt;
    const int epsg = parseEpsg(parser.value("crs").toStdString());
    GeoReference check(epsg);
    return epsg;
}

std::string singleArgument(const QCommandLineParser& parser) {
    // The caller's error line names the command ("penumbra import: …").
    if (parser.positionalArguments().size() != 1) throw Error("give exactly one SEG-Y file");
    return parser.positionalArguments().first().toStdString();
}

nlohmann::json geometryJson(const SegyInfo& info, const std::optional<int>& epsg) {
    const Survey& s = info.survey;
    nlohmann::json j;
    j["file"] = info.path;
    j["inlines"] = {s.inlines.first, s.inlines.last, s.inlines.count()};
    j["crosslines"] = {s.crosslines.first, s.crosslines.last, s.crosslines.count()};
    j["inline_step"] = s.inlines.step;
    j["crossline_step"] = s.crosslines.step;
    j["samples"] = info.samples;
    j["sample_interval_us"] = info.sampleIntervalUs;
    j["first_sample_ms"] = info.firstSampleMs;
    j["format"] = static_cast<int>(info.format);
    j["format_name"] = describe(info.format);
    j["sorting"] = toString(info.sorting);
    j["endianness"] = toString(info.endianness);
    j["traces"] = info.traceCount;
    j["missing_traces"] = info.missingTraces;
    j["inlines_decreasing"] = info.inlinesDecreasing;
    j["crosslines_decreasing"] = info.crosslinesDecreasing;
    j["has_coordinates"] = info.hasCoordinates;
    if (!info.coordinateProblem.empty()) j["coordinate_problem"] = info.coordinateProblem;
    std::unique_ptr<GeoReference> geo;
    if (epsg) {
        geo = std::make_unique<GeoReference>(*epsg);
        j["crs"] = {{"epsg", *epsg}, {"name", geo->crsName()}, {"operation", geo->operationName()}};
    } else {
        j["crs"] = nullptr;
    }
    for (const SurveyCorner& c : s.corners()) {
        nlohmann::json corner = {{"il", c.il}, {"xl", c.xl}, {"x", c.xy.x}, {"y", c.xy.y}};
        if (geo) {
            const LatLon ll = geo->toWgs84(c.xy);
            corner["lat"] = ll.lat;
            corner["lon"] = ll.lon;
            corner["mgrs"] = toMgrs(ll);
        }
        j["corners"].push_back(corner);
    }
    j["rotation_deg"] = s.rotationDegrees();
    const auto bins = s.binSize();
    j["bin_size_m"] = {bins[0], bins[1]};
    j["fit_rms_m"] = info.fit.rmsResidual;
    j["fit_max_m"] = info.fit.maxResidual;
    if (info.amplitudeRange)
        j["amplitude"] = {{"min", info.amplitudeRange->first},
                          {"max", info.amplitudeRange->second}};
    j["header_bytes"] = {{"inline", s.headerBytes.inlineNumber},
                         {"crossline", s.headerBytes.crosslineNumber},
                         {"cdp_x", s.headerBytes.cdpX},
                         {"cdp_y", s.headerBytes.cdpY},
                         {"coordinate_scalar", s.headerBytes.coordinateScalar}};
    return j;
}

}  // namespace

int runSurveyInfo(const QStringList& arguments) {
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("Prints the geometry of a post-stack 3D SEG-Y file: line ranges, samples, "
                       "format, sorting, byte order, "
                       "corners (with latitude/longitude and MGRS when a CRS is given), rotation, "
                       "bin size, fit residual and "
                       "amplitude range; with --headers also the textual and binary headers."));
    parser.addHelpOption();
    parser.addPositionalArgument("file", "The SEG-Y file.");
    addSegyOptions(parser);
    parser.addOptions(
        {{"json", "Print JSON."}, {"headers", "Include the textual and binary headers."}});
    processArguments(parser, arguments);
    try {
        const std::string file = singleArgument(parser);
        const auto epsg = crsOption(parser);
        const SegyInfo info = scanSegy(file, readOptions(parser), true);
        nlohmann::json j = geometryJson(info, epsg);
        if (parser.isSet("headers")) {
            j["text_header"] = info.textHeader;
            j["text_header_encoding"] = info.textHeaderEbcdic ? "EBCDIC" : "ASCII";
            for (const auto& [name, value] : info.binaryHeader) j["binary_header"][name] = value;
        }
        if (parser.isSet("json")) {
            printLine(QString::fromStdString(j.dump(2)));
            return 0;
        }
        const Survey& s = info.survey;
        printLine(QStringLiteral("%1").arg(QString::fromStdString(file)));
        printLine(QStringLiteral("  inlines     %1–%2 step %3 (%4)")
                      .arg(s.inlines.first)
                      .arg(s.inlines.last)
                      .arg(s.inlines.step)
                      .arg(s.inlines.count()));
        printLine(QStringLiteral("  crosslines  %1–%2 step %3 (%4)")
                      .arg(s.crosslines.first)
                      .arg(s.crosslines.last)
                      .arg(s.crosslines.step)
                      .arg(s.crosslines.count()));
        printLine(QStringLiteral("  samples     %1 at %2 µs from %3 ms")
                      .arg(info.samples)
                      .arg(info.sampleIntervalUs)
                      .arg(info.firstSampleMs));
        printLine(QStringLiteral("  format      %1, %2-endian, %3-sorted, %4 traces")
                      .arg(QString::fromStdString(describe(info.format)), toString(info.endianness),
                           toString(info.sorting))
                      .arg(info.traceCount));
        for (const auto& c : j["corners"]) {
            QString line = QStringLiteral("  corner      IL %1 XL %2: X %3 Y %4")
                               .arg(c["il"].get<int>())
                               .arg(c["xl"].get<int>())
                               .arg(c["x"].get<double>(), 0, 'f', 2)
                               .arg(c["y"].get<double>(), 0, 'f', 2);
            if (c.contains("lat"))
                line += QStringLiteral("  lat %1 lon %2  %3")
                            .arg(c["lat"].get<double>(), 0, 'f', 6)
                            .arg(c["lon"].get<double>(), 0, 'f', 6)
                            .arg(QString::fromStdString(c["mgrs"].get<std::string>()));
            printLine(line);
        }
        printLine(QStringLiteral("  rotation    %1° (inline direction, clockwise from grid north)")
                      .arg(s.rotationDegrees(), 0, 'f', 3));
        printLine(QStringLiteral("  bin size    %1 × %2 (inline × crossline spacing), fit RMS %3")
                      .arg(s.binSize()[0], 0, 'f', 3)
                      .arg(s.binSize()[1], 0, 'f', 3)
                      .arg(info.fit.rmsResidual, 0, 'f', 3));
        if (info.amplitudeRange)
            printLine(QStringLiteral("  amplitude   %1 … %2")
                          .arg(info.amplitudeRange->first)
                          .arg(info.amplitudeRange->second));
        if (!info.hasCoordinates)
            printLine(QStringLiteral("  coordinates unusable (%1): X/Y above are crossline/inline "
                                     "numbers")
                          .arg(QString::fromStdString(info.coordinateProblem)));
        if (!epsg)
            printLine(QStringLiteral(
                "  CRS         none given: X/Y only (use --crs EPSG:N for latitude/longitude)"));
        return 0;
    } catch (const std::exception& e) {
        // A scan that fails is when the headers are needed most (to choose the header bytes):
        // they are printed whenever they can be read, then the error.
        if (parser.isSet("headers") && parser.positionalArguments().size() == 1) {
            try {
                const SegyHeaders h =
                    readSegyHeaders(parser.positionalArguments().first().toStdString());
                nlohmann::json j;
                j["text_header"] = h.textHeader;
                j["text_header_encoding"] = h.textHeaderEbcdic ? "EBCDIC" : "ASCII";
                for (const auto& [name, value] : h.binaryHeader) j["binary_header"][name] = value;
                j["error"] = e.what();
                if (parser.isSet("json")) {
                    printLine(QString::fromStdString(j.dump(2)));
                } else {
                    printLine(QString::fromStdString(h.textHeader));
                    for (const auto& [name, value] : h.binaryHeader)
                        printLine(QStringLiteral("  %1 %2")
                                      .arg(QString::fromStdString(name), -28)
                                      .arg(value));
                }
            } catch (const std::exception&) {
                // not even the headers: the scan's error below says why
            }
        }
        printError(QStringLiteral("survey-info: %1").arg(QString::fromStdString(e.what())));
        return 1;
    }
}

int runImport(const QStringList& arguments) {
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("Imports a post-stack 3D SEG-Y file into a dataset folder (survey.json and "
                       "volume.pvol, or volume.h5: the bricked multi-resolution HDF5 store, "
                       "written streaming), float32 as stored or quantised to uint8."));
    parser.addHelpOption();
    parser.addPositionalArgument("file", "The SEG-Y file.");
    addSegyOptions(parser);
    parser.addOptions({
        {"out", "Output dataset folder.", "DIR"},
        {"force", "Replace the dataset that DIR already holds."},
        {"clip-percentile", "uint8: symmetric clip at this percentile (and 100 − it).", "P", "0.5"},
        {"quiet", "No progress output."},
    });
    parser.addOptions(volumeOutputOptions(true, "auto"));
    processArguments(parser, arguments);
    bool progressShown = false;
    try {
        const std::string file = singleArgument(parser);
        if (!parser.isSet("out")) throw Error("--out DIR is required");
        ImportOptions options;
        options.read = readOptions(parser);
        options.epsg = crsOption(parser);
        const VolumeOutput volume = volumeOutput(parser, true, true);
        options.format = volume.automatic ? VolumeFormat::Automatic
                         : volume.store   ? VolumeFormat::Hdf5
                                          : VolumeFormat::Native;
        options.output = volume.type;
        options.store = volume.storeOptions;
        const QString format = toString(volume.type);
        options.quantize.percentile = numberOption(parser, "clip-percentile", 0, 49.99);
        options.existing =
            parser.isSet("force") ? ExistingDataset::Replace : ExistingDataset::Refuse;
        const bool quiet = parser.isSet("quiet");
        int lastPercent = -1;
        const ImportResult result =
            importSegy(file, parser.value("out").toStdString(), options, [&](double f) {
                const int percent = static_cast<int>(f * 100);
                if (!quiet && percent != lastPercent) {
                    std::fprintf(stderr, "\rimport: %3d %%", percent), std::fflush(stderr);
                    progressShown = true;
                }
                lastPercent = percent;
                return true;
            });
        if (!quiet) std::fprintf(stderr, "\n");
        const Survey& s = result.info.survey;
        printLine(QStringLiteral("imported %1: IL %2–%3, XL %4–%5, %6 samples, %7 → %8 (%9)")
                      .arg(QString::fromStdString(file))
                      .arg(s.inlines.first)
                      .arg(s.inlines.last)
                      .arg(s.crosslines.first)
                      .arg(s.crosslines.last)
                      .arg(s.z.count)
                      .arg(QString::fromStdString(describe(result.info.format)),
                           parser.value("out"),
                           format + (result.format == VolumeFormat::Hdf5 ? ", HDF5 store" : "")));
        if (result.info.missingTraces > 0)
            printLine(QStringLiteral("filled %1 missing traces with zeros")
                          .arg(result.info.missingTraces));
        if (const uint64_t noData = result.noDataSamples())
            printLine(QStringLiteral("note: %1 samples are NaN or infinite: kept as no data "
                                     "(transparent in 3D, grey in the sections, left out of the "
                                     "statistics)")
                          .arg(noData));
        if (!result.info.hasCoordinates)
            printLine(QStringLiteral("note: %1: %2; imported with line-number geometry (X = "
                                     "crossline, Y = inline), not georeferenced%3")
                          .arg(QString::fromStdString(file),
                               QString::fromStdString(result.info.coordinateProblem),
                               result.crsDropped ? QStringLiteral(", so --crs was not applied")
                                                 : QString()));
        return 0;
    } catch (const DatasetExistsError& e) {
        printError(QStringLiteral("import: %1 (use --force to replace it)")
                       .arg(QString::fromStdString(e.what())));
        return 1;
    } catch (const std::exception& e) {
        if (progressShown) std::fprintf(stderr, "\n");  // end the progress line first
        printError(QStringLiteral("import: %1").arg(QString::fromStdString(e.what())));
        return 1;
    }
}

int runConvert(const QStringList& arguments) {
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("Writes a dataset again with its volume in another format: a .pvol "
                       "dataset as the bricked HDF5 store (volume.h5), or back. The voxels, "
                       "survey and horizons are kept as they are."));
    parser.addHelpOption();
    parser.addPositionalArgument("dataset", "The dataset folder, .pvol or .h5.");
    parser.addOptions({
        {"out", "Output dataset folder.", "DIR"},
        {"force", "Replace the dataset that DIR already holds."},
        {"quiet", "No progress output."},
    });
    parser.addOptions(volumeOutputOptions(false, "hdf5"));
    processArguments(parser, arguments);
    bool progressShown = false;
    try {
        const QStringList positional = parser.positionalArguments();
        if (positional.size() != 1) throw Error("give exactly one dataset");
        if (!parser.isSet("out")) throw Error("--out DIR is required");
        ConvertOptions options;
        const VolumeOutput volume = volumeOutput(parser, false);
        options.format = volume.store ? VolumeFormat::Hdf5 : VolumeFormat::Native;
        options.store = volume.storeOptions;
        options.existing =
            parser.isSet("force") ? ExistingDataset::Replace : ExistingDataset::Refuse;
        const bool quiet = parser.isSet("quiet");
        int lastPercent = -1;
        const auto written = convertDataset(
            positional.front().toStdString(), parser.value("out").toStdString(), options,
            [&](double f) {
                const int percent = static_cast<int>(f * 100);
                if (!quiet && percent != lastPercent) {
                    std::fprintf(stderr, "\rconvert: %3d %%", percent), std::fflush(stderr);
                    progressShown = true;
                }
                lastPercent = percent;
                return true;
            });
        if (progressShown) std::fprintf(stderr, "\n");
        printLine(QStringLiteral("converted %1 → %2")
                      .arg(positional.front(), QString::fromStdString(written.string())));
        return 0;
    } catch (const DatasetExistsError& e) {
        if (progressShown) std::fprintf(stderr, "\n");
        printError(QStringLiteral("convert: %1 (use --force to replace it)")
                       .arg(QString::fromStdString(e.what())));
        return 1;
    } catch (const std::exception& e) {
        if (progressShown) std::fprintf(stderr, "\n");
        printError(QStringLiteral("convert: %1").arg(QString::fromStdString(e.what())));
        return 1;
    }
}

}  // namespace penumbra::cli
