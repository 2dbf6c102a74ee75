#include "penumbra/seismic/Dataset.h"

#include "penumbra/core/Error.h"
#include "penumbra/survey/SurveyJson.h"

namespace penumbra {

Survey defaultSurveyFor(const VolumeShape& shape) {
    Survey s;
    s.name = "volume";
    s.inlines = {1, static_cast<int>(shape.inlines), 1};
    s.crosslines = {1, static_cast<int>(shape.crosslines), 1};
    s.z = {ZDomain::Time, ZUnit::Milliseconds, 0.0, 4.0, static_cast<int>(shape.samples)};
    s.transform = {0.0, 0.0, 1.0, 0.0, 1.0, 0.0};
    return s;
}

Dataset openDataset(const std::filesystem::path& folderOrVolume) {
    Dataset d;
    std::error_code ec;
    if (!std::filesystem::exists(folderOrVolume, ec))
        throw Error(folderOrVolume.string(), "file not found");
    if (std::filesystem::is_directory(folderOrVolume, ec)) {
        d.folder = folderOrVolume;
        d.volumePath = folderOrVolume / kVolumeFileName;
        if (!std::filesystem::exists(d.volumePath, ec))
            throw Error(folderOrVolume.string(),
                        std::string("not a Penumbra dataset folder: no ") + kVolumeFileName);
    } else {
        d.volumePath = folderOrVolume;
        d.folder = folderOrVolume.parent_path();
    }
    d.volume = openVolume(d.volumePath, &d.info);
    const auto surveyPath = d.folder / kSurveyFileName;
    if (std::filesystem::exists(surveyPath, ec)) {
        d.survey = loadSurvey(surveyPath);
        const VolumeShape shape = d.volume.shape();
        if (d.survey.inlines.count() != shape.inlines ||
            d.survey.crosslines.count() != shape.crosslines || d.survey.z.count != shape.samples)
            throw Error(surveyPath.string(),
                        "survey geometry (" + std::to_string(d.survey.inlines.count()) + " × " +
                            std::to_string(d.survey.crosslines.count()) + " × " +
                            std::to_string(d.survey.z.count) + ") does not match the volume (" +
                            std::to_string(shape.inlines) + " × " +
                            std::to_string(shape.crosslines) + " × " +
                            std::to_string(shape.samples) + ")");
    } else {
        d.survey = defaultSurveyFor(d.volume.shape());
        d.survey.name = d.volumePath.stem().string();
    }
    return d;
}

}  // namespace penumbra
