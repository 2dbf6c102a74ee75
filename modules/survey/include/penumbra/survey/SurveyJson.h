#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "penumbra/survey/Survey.h"

namespace penumbra {

nlohmann::json toJson(const Survey& survey);
// Throws penumbra::Error (with `source` as the file name) on missing or ill-typed fields.
Survey surveyFromJson(const nlohmann::json& json, const std::string& source = "survey");

void saveSurvey(const std::filesystem::path& path, const Survey& survey);
Survey loadSurvey(const std::filesystem::path& path);

}  // namespace penumbra
