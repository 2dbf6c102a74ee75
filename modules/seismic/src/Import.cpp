#include "penumbra/seismic/Import.h"

#include <cstring>

#include "penumbra/core/Error.h"
#include "penumbra/survey/Geodesy.h"
#include "penumbra/survey/SurveyJson.h"

namespace penumbra {
namespace detail {
void readSegyInto(const SegyInfo& info, const SegyReadOptions& options, Volume& volume,
                  const ProgressCallback& progress);
}

namespace {

// Maps a sub-range of an overall progress bar onto a callback.
ProgressCallback subRange(const ProgressCallback& progress, double from, double to) {
    if (!progress) return {};
    return [=](double f) { return progress(from + (to - from) * f); };
}

// Writes the volume, the survey and the manifest into the staging folder and swaps it in.
void writeDataset(ImportResult& result, DatasetWriter& dataset, const ImportOptions& options,
                  const std::filesystem::path& segyPath, const ProgressCallback& progress) {
    const Survey& s = result.info.survey;
    const VolumeShape shape{s.inlines.count(), s.crosslines.count(), s.z.count};
    if (options.output == VoxelType::Float32) {
        VolumeFileWriter writer(dataset.volumePath(), shape, VoxelType::Float32);
        detail::readSegyInto(result.info, options.read, writer.volume(),
                             subRange(progress, 0.1, 0.9));
        writer.commit(subRange(progress, 0.9, 0.99));
    } else {
        // Quantisation needs the amplitude distribution first: read into a hidden float32 file
        // (never committed), then quantise into the real one.
        VolumeFileWriter staging(dataset.folder() / ".staging-float32.pvol", shape,
                                 VoxelType::Float32);
        detail::readSegyInto(result.info, options.read, staging.volume(),
                             subRange(progress, 0.1, 0.7));
        const VolumeStatistics floatStats = computeStatistics(staging.volume());
        if (!reportProgress(progress, 0.75)) throw Cancelled();
        const auto [lo, hi] = quantizeRange(floatStats, options.quantize);
        VolumeFileWriter writer(dataset.volumePath(), shape, VoxelType::UInt8,
                                ValueMapping{lo, (hi - lo) / 255.0});
        const Volume quantised = quantizeToUInt8(staging.volume(), floatStats, options.quantize);
        std::memcpy(writer.volume().mutableData(), quantised.data(), quantised.byteSize());
        writer.commit(subRange(progress, 0.9, 0.99));
    }
    result.statistics = readVolumeInfo(dataset.volumePath()).statistics;
    saveSurvey(dataset.surveyPath(), s);
    if (!reportProgress(progress, 0.995)) throw Cancelled();
    dataset.commit("penumbra import " + segyPath.filename().string(), options.commitObserver);
}

}  // namespace

ImportResult importSegy(const std::filesystem::path& segyPath,
                        const std::filesystem::path& outputFolder, const ImportOptions& options,
                        const ProgressCallback& progress) {
    if (options.epsg) GeoReference check(*options.epsg);  // fail early on an unknown CRS
    checkDatasetTarget(outputFolder, options.existing);   // and on a folder it may not replace
    ImportResult result;
    result.info = scanSegy(segyPath, options.read, false, subRange(progress, 0.0, 0.1));
    if (result.info.hasCoordinates)
        result.info.survey.epsg = options.epsg;
    else
        result.crsDropped = options.epsg.has_value();  // line numbers are no CRS's coordinates

    DatasetWriter dataset(outputFolder, options.existing);
    dataset.write([&] { writeDataset(result, dataset, options, segyPath, progress); });
    result.volumePath = dataset.target() / kVolumeFileName;
    result.surveyPath = dataset.target() / kSurveyFileName;
    reportProgress(progress, 1.0);
    return result;
}

}  // namespace penumbra
