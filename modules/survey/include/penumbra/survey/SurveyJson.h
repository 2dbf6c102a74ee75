#pragma once

#include "penumbra/data/Export.h"

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "penumbra/survey/Survey.h"

namespace penumbra {

PENUMBRA_DATA_EXPORT nlohmann::json toJson(const Survey& survey);
// Throws penumbra::Error (with `source` as the file name) on missing or ill-typed fields.
PENUMBRA_DATA_EXPORT Survey surveyFromJson(const nlohmann::json& json,
                                           const std::string& source = "survey");

PENUMBRA_DATA_EXPORT void saveSurvey(const std::filesystem::path& path, const Survey& survey);
PENUMBRA_DATA_EXPORT Survey loadSurvey(const std::filesystem::path& path);

}  // namespace penumbra
