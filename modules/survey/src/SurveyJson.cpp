#include "penumbra/survey/SurveyJson.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"

namespace penumbra {
namespace {

using nlohmann::json;

const json& field(const json& object, const char* key, const std::string& source) {
    if (!object.is_object() || !object.contains(key))
        throw Error(source, std::string("missing field '") + key + "'");
    return object.at(key);
}

template <typename T>
T number(const json& object, const char* key, const std::string& source) {
    const json& value = field(object, key, source);
    if (!value.is_number())
        throw Error(source, std::string("field '") + key + "' must be a number");
    if constexpr (std::is_integral_v<T>) {
        // Checked before converting: a float out of T's range converts with undefined behaviour.
        const double d = value.get<double>();
        if (!(d == std::floor(d) && d >= static_cast<double>(std::numeric_limits<T>::min()) &&
              d <= static_cast<double>(std::numeric_limits<T>::max())))
            throw Error(source, std::string("field '") + key + "' must be an integer in range");
        return static_cast<T>(d);
    } else {
        return value.get<T>();
    }
}

LineRange lineRange(const json& j, const char* key, const std::string& source) {
    const json& r = field(j, key, source);
    LineRange range{number<int>(r, "first", source), number<int>(r, "last", source),
                    number<int>(r, "step", source)};
    if (range.step <= 0 || range.last < range.first ||
        (int64_t(range.last) - range.first) % range.step != 0)
        throw Error(source, std::string("invalid line range '") + key + "'");
    if ((int64_t(range.last) - range.first) / range.step + 1 > 10'000'000)
        throw Error(source, std::string("line range '") + key + "' has more than 10 million lines");
    return range;
}

json lineRangeJson(const LineRange& r) {
    return {{"first", r.first}, {"last", r.last}, {"step", r.step}};
}

ZUnit unitFromString(const std::string& s, const std::string& source) {
    if (s == "ms") return ZUnit::Milliseconds;
    if (s == "m") return ZUnit::Metres;
    if (s == "ft") return ZUnit::Feet;
    throw Error(source, "unknown z unit '" + s + "'");
}

}  // namespace

nlohmann::json toJson(const Survey& s) {
    const auto& t = s.transform;
    json j = {
        {"name", s.name},
        {"inlines", lineRangeJson(s.inlines)},
        {"crosslines", lineRangeJson(s.crosslines)},
        {"z",
         {{"domain", toString(s.z.domain)},
          {"unit", toString(s.z.unit)},
          {"start", s.z.start},
          {"step", s.z.step},
          {"count", s.z.count}}},
        {"transform",
         {{"x0", t.x0},
          {"x_per_inline", t.xPerInline},
          {"x_per_crossline", t.xPerCrossline},
          {"y0", t.y0},
          {"y_per_inline", t.yPerInline},
          {"y_per_crossline", t.yPerCrossline}}},
        {"fit_rms", s.fitRms},
        {"crs", s.epsg ? json("EPSG:" + std::to_string(*s.epsg)) : json(nullptr)},
        {"header_bytes",
         {{"inline", s.headerBytes.inlineNumber},
          {"crossline", s.headerBytes.crosslineNumber},
          {"cdp_x", s.headerBytes.cdpX},
          {"cdp_y", s.headerBytes.cdpY},
          {"coordinate_scalar", s.headerBytes.coordinateScalar}}},
    };
    return j;
}

Survey surveyFromJson(const nlohmann::json& j, const std::string& source) {
    if (!j.is_object()) throw Error(source, "survey definition must be a JSON object");
    Survey s;
    if (j.contains("name") && j["name"].is_string()) s.name = j["name"].get<std::string>();
    s.inlines = lineRange(j, "inlines", source);
    s.crosslines = lineRange(j, "crosslines", source);
    const json& z = field(j, "z", source);
    const std::string domain =
        field(z, "domain", source).is_string() ? z["domain"].get<std::string>() : "";
    if (domain != "time" && domain != "depth")
        throw Error(source, "z domain must be 'time' or 'depth'");
    s.z.domain = domain == "time" ? ZDomain::Time : ZDomain::Depth;
    if (!field(z, "unit", source).is_string()) throw Error(source, "z unit must be a string");
    s.z.unit = unitFromString(z["unit"].get<std::string>(), source);
    s.z.start = number<double>(z, "start", source);
    s.z.step = number<double>(z, "step", source);
    s.z.count = number<int>(z, "count", source);
    if (!(s.z.step > 0.0) || s.z.count <= 0)
        throw Error(source, "z axis needs a positive step and sample count");
    const json& t = field(j, "transform", source);
    s.transform = {number<double>(t, "x0", source),
                   number<double>(t, "x_per_inline", source),
                   number<double>(t, "x_per_crossline", source),
                   number<double>(t, "y0", source),
                   number<double>(t, "y_per_inline", source),
                   number<double>(t, "y_per_crossline", source)};
    if (s.transform.determinant() == 0.0) throw Error(source, "survey transform is degenerate");
    if (j.contains("fit_rms") && j["fit_rms"].is_number()) s.fitRms = j["fit_rms"].get<double>();
    if (j.contains("crs") && !j["crs"].is_null()) {
        if (!j["crs"].is_string())
            throw Error(source, "crs must be a string like \"EPSG:23031\" or null");
        const std::string crs = j["crs"].get<std::string>();
        if (crs.rfind("EPSG:", 0) != 0) throw Error(source, "crs must look like \"EPSG:23031\"");
        try {
            s.epsg = std::stoi(crs.substr(5));
        } catch (const std::exception&) {
            throw Error(source, "crs '" + crs + "' is not an EPSG code");
        }
    }
    if (j.contains("header_bytes")) {
        const json& h = j["header_bytes"];
        s.headerBytes = {number<int>(h, "inline", source), number<int>(h, "crossline", source),
                         number<int>(h, "cdp_x", source), number<int>(h, "cdp_y", source),
                         number<int>(h, "coordinate_scalar", source)};
    }
    return s;
}

void saveSurvey(const std::filesystem::path& path, const Survey& survey) {
    writeFileAtomically(path, toJson(survey).dump(2) + "\n");
}

Survey loadSurvey(const std::filesystem::path& path) {
    const std::string text = readTextDocument(path, std::size_t(16) << 20);
    json j = json::parse(text, nullptr, false);
    if (j.is_discarded()) throw Error(path.string(), "not valid JSON");
    return surveyFromJson(j, path.string());
}

}  // namespace penumbra
