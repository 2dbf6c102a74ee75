#pragma once

#include <filesystem>

#include "penumbra/survey/Survey.h"
#include "penumbra/volume/VolumeFile.h"

namespace penumbra {

// A dataset folder is what `penumbra import` and `penumbra synth` write: the survey definition
// (survey.json) beside the native volume (volume.pvol), plus any horizon files.
inline constexpr const char* kSurveyFileName = "survey.json";
inline constexpr const char* kVolumeFileName = "volume.pvol";

struct Dataset {
    std::filesystem::path folder;
    std::filesystem::path volumePath;
    Survey survey;
    Volume volume;
    VolumeFileInfo info;  // shape, type, mapping and statistics from the header
};

// Opens a dataset folder, or a .pvol file (its survey.json is looked for beside it; without one,
// a survey of unit bins numbered from 1 is assumed). Checks that survey and volume agree.
// Throws penumbra::Error naming the file and the problem.
Dataset openDataset(const std::filesystem::path& folderOrVolume);

// A survey for a volume that has no definition of its own: lines numbered from 1, unit bins,
// 4 ms samples, no CRS.
Survey defaultSurveyFor(const VolumeShape& shape);

}  // namespace penumbra
