#include "penumbra/tf/TransferFunction.h"

#include <algorithm>
#include <cmath>

#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"

namespace penumbra {
namespace {

template <typename Point, typename Value>
Value piecewise(const std::vector<Point>& points, double t, Value (*get)(const Point&),
                Value (*mix)(const Value&, const Value&, double)) {
    if (t <= points.front().position) return get(points.front());
    if (t >= points.back().position) return get(points.back());
    const auto upper = std::upper_bound(points.begin(), points.end(), t,
                                        [](double v, const Point& p) { return v < p.position; });
    const Point& b = *upper;
    const Point& a = *(upper - 1);
    const double span = b.position - a.position;
    return span > 0.0 ? mix(get(a), get(b), (t - a.position) / span) : get(b);
}

std::array<float, 3> rgbOf(const ColorPoint& p) {
    return {p.r, p.g, p.b};
}
std::array<float, 3> mixRgb(const std::array<float, 3>& a, const std::array<float, 3>& b,
                            double t) {
    return {static_cast<float>(a[0] + (b[0] - a[0]) * t),
            static_cast<float>(a[1] + (b[1] - a[1]) * t),
            static_cast<float>(a[2] + (b[2] - a[2]) * t)};
}
float opacityOf(const OpacityPoint& p) {
    return p.opacity;
}
float mixOpacity(const float& a, const float& b, double t) {
    return static_cast<float>(a + (b - a) * t);
}

std::vector<ColorPoint> redWhiteBlue() {
    // Negative amplitudes blue, zero white, positive red (the usual seismic convention).
    return {{0.0, 0.05f, 0.10f, 0.55f},
            {0.25, 0.25f, 0.45f, 0.90f},
            {0.5, 1.0f, 1.0f, 1.0f},
            {0.75, 0.90f, 0.30f, 0.20f},
            {1.0, 0.55f, 0.0f, 0.0f}};
}

}  // namespace

Rgba TransferFunction::evaluate(double value) const {
    if (colors.empty() || opacity.empty()) return {0, 0, 0, 0};
    const double span = valueMax - valueMin;
    const double t = span > 0.0 ? (value - valueMin) / span : 0.5;
    const auto rgb = piecewise<ColorPoint, std::array<float, 3>>(colors, t, rgbOf, mixRgb);
    const float a = piecewise<OpacityPoint, float>(opacity, t, opacityOf, mixOpacity);
    return {rgb[0], rgb[1], rgb[2], a};
}

std::array<uint8_t, 3> TransferFunction::color8(double value) const {
    const Rgba c = evaluate(value);
    auto to8 = [](float v) {
        return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
    };
    return {to8(c[0]), to8(c[1]), to8(c[2])};
}

std::vector<Rgba> TransferFunction::table(int entries) const {
    entries = std::max(entries, 2);
    std::vector<Rgba> out(static_cast<std::size_t>(entries));
    for (int i = 0; i < entries; ++i)
        out[static_cast<std::size_t>(i)] =
            evaluate(valueMin + (valueMax - valueMin) * i / (entries - 1));
    return out;
}

std::vector<Rgba> TransferFunction::tableForCodes(double offset, double scale) const {
    std::vector<Rgba> out(256);
    for (int c = 0; c < 256; ++c) out[static_cast<std::size_t>(c)] = evaluate(offset + scale * c);
    return out;
}

void TransferFunction::sortPoints() {
    std::stable_sort(colors.begin(), colors.end(),
                     [](auto& a, auto& b) { return a.position < b.position; });
    std::stable_sort(opacity.begin(), opacity.end(),
                     [](auto& a, auto& b) { return a.position < b.position; });
}

TransferFunction TransferFunction::gray(double clip) {
    TransferFunction tf;
    tf.name = "gray";
    tf.valueMin = -clip;
    tf.valueMax = clip;
    tf.colors = {{0.0, 0, 0, 0}, {1.0, 1, 1, 1}};
    tf.opacity = {{0.0, 0.0f}, {1.0, 0.5f}};
    return tf;
}

TransferFunction TransferFunction::seismic(double clip) {
    TransferFunction tf;
    tf.name = "seismic";
    tf.valueMin = -clip;
    tf.valueMax = clip;
    tf.colors = redWhiteBlue();
    tf.opacity = {{0.0, 0.35f}, {1.0, 0.35f}};
    return tf;
}

TransferFunction TransferFunction::seismicHideZero(double clip) {
    TransferFunction tf;
    tf.name = "seismic-hide-zero";
    tf.valueMin = -clip;
    tf.valueMax = clip;
    tf.colors = redWhiteBlue();
    // Transparent within ±16 % of the clip, ramping to strong opacity at the extremes: the noise
    // and the weakest layering vanish, the reflections remain and the structure shows through.
    tf.opacity = {{0.0, 0.9f}, {0.25, 0.3f}, {0.42, 0.0f}, {0.58, 0.0f}, {0.75, 0.3f}, {1.0, 0.9f}};
    return tf;
}

std::vector<std::string> TransferFunction::presetNames() {
    return {"gray", "seismic", "seismic-hide-zero"};
}

TransferFunction TransferFunction::preset(const std::string& name, double clip) {
    if (name == "gray") return gray(clip);
    if (name == "seismic") return seismic(clip);
    if (name == "seismic-hide-zero" || name == "opacity-ramp") return seismicHideZero(clip);
    throw Error("unknown transfer-function preset '" + name +
                "' (presets: gray, seismic, seismic-hide-zero)");
}

nlohmann::json toJson(const TransferFunction& tf) {
    nlohmann::json j;
    j["format"] = "penumbra-transfer-function";
    j["version"] = 1;
    j["name"] = tf.name;
    j["value_range"] = {tf.valueMin, tf.valueMax};
    for (const auto& c : tf.colors) j["colors"].push_back({c.position, c.r, c.g, c.b});
    for (const auto& o : tf.opacity) j["opacity"].push_back({o.position, o.opacity});
    return j;
}

TransferFunction transferFunctionFromJson(const nlohmann::json& j, const std::string& source) {
    auto fail = [&](const std::string& problem) -> TransferFunction {
        throw Error(source, problem);
    };
    if (!j.is_object()) return fail("transfer function must be a JSON object");
    if (j.value("format", "") != "penumbra-transfer-function")
        return fail("not a Penumbra transfer function");
    if (!j.contains("version") || !j["version"].is_number_integer()) return fail("missing version");
    if (j["version"].get<int>() > 1)
        return fail("transfer function version " + std::to_string(j["version"].get<int>()) +
                    " is newer than this Penumbra reads (1)");
    TransferFunction tf;
    tf.name = j.value("name", "custom");
    const auto& range = j.value("value_range", nlohmann::json());
    if (!range.is_array() || range.size() != 2 || !range[0].is_number() || !range[1].is_number())
        return fail("value_range must be [min, max]");
    tf.valueMin = range[0].get<double>();
    tf.valueMax = range[1].get<double>();
    if (!(tf.valueMax > tf.valueMin)) return fail("value_range must have max > min");
    // The renderers map amplitudes in float32: a range beyond it (±1e39) or narrower than its
    // precision there would give them no table at all.
    constexpr double kFloatMax = 3.4028234663852886e38;
    if (!(std::abs(tf.valueMin) <= kFloatMax && std::abs(tf.valueMax) <= kFloatMax &&
          float(tf.valueMax) > float(tf.valueMin) &&
          std::isfinite(1.0f / (float(tf.valueMax) - float(tf.valueMin)))))
        return fail(
            "value_range must lie within ±3.4e38 and be wider than float32's precision "
            "there");
    auto number = [&](const nlohmann::json& v) {
        if (!v.is_number()) fail("control point values must be numbers");
        return v.get<double>();
    };
    if (!j.contains("colors") || !j["colors"].is_array() || j["colors"].empty())
        return fail("needs at least one colour point");
    for (const auto& c : j["colors"]) {
        if (!c.is_array() || c.size() != 4) return fail("colour points are [position, r, g, b]");
        tf.colors.push_back(
            {number(c[0]), float(number(c[1])), float(number(c[2])), float(number(c[3]))});
    }
    if (!j.contains("opacity") || !j["opacity"].is_array() || j["opacity"].empty())
        return fail("needs at least one opacity point");
    for (const auto& o : j["opacity"]) {
        if (!o.is_array() || o.size() != 2) return fail("opacity points are [position, opacity]");
        tf.opacity.push_back({number(o[0]), float(number(o[1]))});
    }
    for (const auto& c : tf.colors)
        if (c.position < 0 || c.position > 1 || c.r < 0 || c.r > 1 || c.g < 0 || c.g > 1 ||
            c.b < 0 || c.b > 1)
            return fail("colour points must lie in [0, 1]");
    for (const auto& o : tf.opacity)
        if (o.position < 0 || o.position > 1 || o.opacity < 0 || o.opacity > 1)
            return fail("opacity points must lie in [0, 1]");
    tf.sortPoints();
    return tf;
}

void saveTransferFunction(const std::filesystem::path& path, const TransferFunction& tf) {
    writeFileAtomically(path, toJson(tf).dump(2) + "\n");
}

TransferFunction loadTransferFunction(const std::filesystem::path& path) {
    const auto j =
        nlohmann::json::parse(readTextDocument(path, std::size_t(16) << 20), nullptr, false);
    if (j.is_discarded()) throw Error(path.string(), "not valid JSON");
    return transferFunctionFromJson(j, path.string());
}

}  // namespace penumbra
