#include "penumbra/seismic/Import.h"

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

}  // namespace

ImportResult importSegy(const std::filesystem::path& segyPath,
                        const std::filesystem::path& outputFolder, const ImportOptions& options,
                        const ProgressCallback& progress) {
    if (options.epsg) GeoReference check(*options.epsg);  // fail early on an unknown CRS
    ImportResult result;
    result.info = scanSegy(segyPath, options.read, false, subRange(progress, 0.0, 0.1));
    result.info.survey.epsg = options.epsg;

    std::error_code ec;
    const bool createdFolder = !std::filesystem::exists(outputFolder, ec);
    std::filesystem::create_directories(outputFolder, ec);
    if (ec) throw Error(outputFolder.string(), "cannot create folder: " + ec.message());
    auto removeFolderIfWeMadeIt = [&] {
        std::error_code ignored;
        if (createdFolder && std::filesystem::is_empty(outputFolder, ignored))
            std::filesystem::remove(outputFolder, ignored);
    };

    result.volumePath = outputFolder / kVolumeFileName;
    result.surveyPath = outputFolder / kSurveyFileName;
    const Survey& s = result.info.survey;
    const VolumeShape shape{s.inlines.count(), s.crosslines.count(), s.z.count};
    try {
        if (options.output == VoxelType::Float32) {
            VolumeFileWriter writer(result.volumePath, shape, VoxelType::Float32);
            detail::readSegyInto(result.info, options.read, writer.volume(),
                                 subRange(progress, 0.1, 0.9));
            writer.commit(subRange(progress, 0.9, 0.99));
            result.statistics = readVolumeInfo(result.volumePath).statistics;
        } else {
            // Quantisation needs the amplitude distribution first: read into a hidden float32
            // file (never committed), then quantise into the real one.
            VolumeFileWriter staging(outputFolder / ".staging-float32.pvol", shape,
                                     VoxelType::Float32);
            detail::readSegyInto(result.info, options.read, staging.volume(),
                                 subRange(progress, 0.1, 0.7));
            const VolumeStatistics floatStats = computeStatistics(staging.volume());
            if (!reportProgress(progress, 0.75)) throw Cancelled();
            const auto [lo, hi] = quantizeRange(floatStats, options.quantize);
            VolumeFileWriter writer(result.volumePath, shape, VoxelType::UInt8,
                                    ValueMapping{lo, (hi - lo) / 255.0});
            const Volume quantised =
                quantizeToUInt8(staging.volume(), floatStats, options.quantize);
            std::memcpy(writer.volume().mutableData(), quantised.data(), quantised.byteSize());
            writer.commit(subRange(progress, 0.9, 0.99));
            result.statistics = readVolumeInfo(result.volumePath).statistics;
        }
        saveSurvey(result.surveyPath, s);
    } catch (...) {
        std::filesystem::remove(result.volumePath, ec);
        removeFolderIfWeMadeIt();
        throw;
    }
    reportProgress(progress, 1.0);
    return result;
}

}  // namespace penumbra
