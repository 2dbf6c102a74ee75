#include "penumbra/project/Project.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <set>

#include <signal.h>

#include <cerrno>

#include <nlohmann/json.hpp>

#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"
#include "penumbra/core/FileChecks.h"
#include "penumbra/survey/SurveyJson.h"

namespace penumbra {
namespace fs = std::filesystem;
using nlohmann::json;

const char* toString(ClipMode mode) {
    return mode == ClipMode::Percentile ? "percentile" : "amplitude";
}

const char* toString(SectionMode mode) {
    switch (mode) {
        case SectionMode::Density:
            return "density";
        case SectionMode::Wiggle:
            return "wiggle";
        case SectionMode::WiggleDensity:
            return "wiggle-density";
    }
    return "density";
}

const char* toString(TimeSliceOrientation orientation) {
    return orientation == TimeSliceOrientation::Map ? "map" : "lines";
}

const char* toString(HorizonColouring colouring) {
    return colouring == HorizonColouring::Amplitude ? "amplitude" : "z";
}

const char* toString(LightFrame frame) {
    return frame == LightFrame::Survey ? "survey" : "view";
}

const char* toString(LineStyle style) {
    switch (style) {
        case LineStyle::Solid:
            return "solid";
        case LineStyle::Dashed:
            return "dashed";
        case LineStyle::Dotted:
            return "dotted";
    }
    return "solid";
}

namespace {

constexpr char kHorizonMagic[8] = {'P', 'E', 'N', 'H', 'R', 'Z', 'N', '1'};
constexpr const char* kHorizonFolder = "horizons";

uint64_t fnv1a(const void* data, std::size_t bytes, uint64_t hash = 0xcbf29ce484222325ull) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) {
        hash ^= p[i];
        hash *= 0x100000001b3ull;
    }
    return hash;
}

std::string hex64(uint64_t v) {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
    return text;
}

// A horizon grid file: magic, version, inlines, crosslines (int64), z (float32 × n),
// cells (uint8 × n), FNV-1a of everything before it. Little-endian, as on every platform
// Penumbra builds for.
std::string encodeGrid(const HorizonGrid& g) {
    std::string bytes;
    const uint32_t version = 1, reserved = 0;
    const int64_t n = g.size();
    bytes.append(kHorizonMagic, 8);
    bytes.append(reinterpret_cast<const char*>(&version), 4);
    bytes.append(reinterpret_cast<const char*>(&reserved), 4);
    bytes.append(reinterpret_cast<const char*>(&g.inlines), 8);
    bytes.append(reinterpret_cast<const char*>(&g.crosslines), 8);
    bytes.append(reinterpret_cast<const char*>(g.z.data()),
                 static_cast<std::size_t>(n) * sizeof(float));
    bytes.append(reinterpret_cast<const char*>(g.cells.data()), static_cast<std::size_t>(n));
    const uint64_t sum = fnv1a(bytes.data(), bytes.size());
    bytes.append(reinterpret_cast<const char*>(&sum), 8);
    return bytes;
}

HorizonGrid decodeGrid(const std::string& bytes, const std::string& file) {
    constexpr std::size_t header = 32;
    if (bytes.size() < header + 8 || std::memcmp(bytes.data(), kHorizonMagic, 8) != 0)
        throw Error(file, "not a Penumbra horizon grid");
    uint64_t stored;
    std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
    if (fnv1a(bytes.data(), bytes.size() - 8) != stored)
        throw Error(file, "horizon grid is damaged (checksum mismatch)");
    HorizonGrid g;
    std::memcpy(&g.inlines, bytes.data() + 16, 8);
    std::memcpy(&g.crosslines, bytes.data() + 24, 8);
    if (g.inlines < 0 || g.crosslines < 0 || g.inlines > (1 << 24) || g.crosslines > (1 << 24))
        throw Error(file, "horizon grid has an impossible size");
    const auto n = static_cast<std::size_t>(g.inlines * g.crosslines);
    if (bytes.size() != header + 5 * n + 8) throw Error(file, "horizon grid is truncated");
    g.z.resize(n);
    g.cells.resize(n);
    std::memcpy(g.z.data(), bytes.data() + header, 4 * n);
    std::memcpy(g.cells.data(), bytes.data() + header + 4 * n, n);
    for (std::size_t i = 0; i < n; ++i) {
        if (static_cast<uint8_t>(g.cells[i]) > static_cast<uint8_t>(HorizonCell::Interpolated))
            throw Error(file, "horizon grid holds an unknown cell state");
        if ((g.cells[i] == HorizonCell::Undefined) != std::isnan(g.z[i]))
            throw Error(file, "horizon grid is inconsistent (defined cells without Z)");
    }
    return g;
}

// The bytes of a grid file of this survey's size (encodeGrid), the most a grid file is read for.
std::size_t gridFileBytes(const Survey& survey) {
    const auto n = static_cast<std::size_t>(std::max(0, survey.inlines.count())) *
                   static_cast<std::size_t>(std::max(0, survey.crosslines.count()));
    return 32 + 5 * n + 8;
}

// A grid file the manifest names, as a path inside the project's horizons folder: a relative
// path below it, with no ".." and no link out (issue "Daily-use defects" 3.2). Refused before
// the file is touched, with the same words whether or not it exists.
fs::path confinedGridFile(const fs::path& manifest, const std::string& named) {
    const fs::path given(named);
    const auto outside = [&](const std::string& why) {
        return Error(manifest.string(), "horizon grid '" + named + "' " + why +
                                            ": a project reads grids only from its own " +
                                            kHorizonFolder + " folder");
    };
    if (named.empty() || given.is_absolute()) throw outside("is an absolute path");
    for (const fs::path& part : given)
        if (part == "..") throw outside("leaves its folder");
    const fs::path normal = given.lexically_normal();
    if (normal.empty() || *normal.begin() != kHorizonFolder ||
        std::distance(normal.begin(), normal.end()) != 2)
        throw outside("is not a file in the horizons folder");
    const fs::path folder = projectFolder(manifest) / kHorizonFolder;
    const fs::path file = projectFolder(manifest) / normal;
    std::error_code ec;
    if (fs::is_symlink(folder, ec) || fs::is_symlink(file, ec))
        throw outside("is reached through a symbolic link");
    return file;
}

// A manifest's text: at most 64 MiB (a project of 20 000 horizons writes about 10 MiB).
std::string readManifestText(const fs::path& file) {
    return readTextDocument(file, std::size_t(64) << 20);
}

// --- Typed access with messages that name the manifest ------------------------------------------

struct Reader {
    std::string file;

    [[noreturn]] void fail(const std::string& what) const {
        throw Error(file, "corrupt project manifest: " + what);
    }
    const json& field(const json& j, const char* key) const {
        if (!j.is_object()) fail(std::string("expected an object holding '") + key + "'");
        const auto it = j.find(key);
        if (it == j.end()) fail(std::string("'") + key + "' is missing");
        return *it;
    }
    double number(const json& j, const char* key) const {
        const json& v = field(j, key);
        if (!v.is_number()) fail(std::string("'") + key + "' is not a number");
        const double d = v.get<double>();
        if (!std::isfinite(d)) fail(std::string("'") + key + "' is not finite");
        return d;
    }
    double number(const json& j, const char* key, double fallback) const {
        return j.contains(key) ? number(j, key) : fallback;
    }
    int integer(const json& j, const char* key) const {
        const double d = number(j, key);
        if (d != std::floor(d) || std::abs(d) > 2e9)
            fail(std::string("'") + key + "' is not an integer");
        return static_cast<int>(d);
    }
    int integer(const json& j, const char* key, int fallback) const {
        return j.contains(key) ? integer(j, key) : fallback;
    }
    bool boolean(const json& j, const char* key, bool fallback) const {
        if (!j.is_object() || !j.contains(key)) return fallback;
        if (!j[key].is_boolean()) fail(std::string("'") + key + "' is not true or false");
        return j[key].get<bool>();
    }
    std::string text(const json& j, const char* key) const {
        const json& v = field(j, key);
        if (!v.is_string()) fail(std::string("'") + key + "' is not a string");
        return v.get<std::string>();
    }
    std::string text(const json& j, const char* key, const std::string& fallback) const {
        return j.is_object() && j.contains(key) ? text(j, key) : fallback;
    }
    const json& array(const json& j, const char* key) const {
        const json& v = field(j, key);
        if (!v.is_array()) fail(std::string("'") + key + "' is not a list");
        return v;
    }
};

std::string colourText(Rgb8 c) {
    char text[8];
    std::snprintf(text, sizeof text, "#%02x%02x%02x", c.r, c.g, c.b);
    return text;
}

Rgb8 parseColour(const std::string& text, const Reader& r) {
    unsigned v = 0;
    if (text.size() != 7 || text[0] != '#' || std::sscanf(text.c_str() + 1, "%6x", &v) != 1)
        r.fail("bad colour '" + text + "'");
    return {static_cast<uint8_t>(v >> 16), static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v)};
}

json trackerJson(const TrackerParams& t) {
    return {{"search_window", t.searchWindow},
            {"correlation_window", t.correlationWindow},
            {"min_correlation", t.minCorrelation},
            {"max_amplitude_change", t.maxAmplitudeChange},
            {"stages", t.stages},
            {"diagonal_neighbours", t.diagonalNeighbours}};
}

TrackerParams trackerFromJson(const json& j, const Reader& r) {
    TrackerParams t;
    if (!j.is_object()) return t;
    t.searchWindow = r.integer(j, "search_window", t.searchWindow);
    t.correlationWindow = r.integer(j, "correlation_window", t.correlationWindow);
    t.minCorrelation = r.number(j, "min_correlation", t.minCorrelation);
    t.maxAmplitudeChange = r.number(j, "max_amplitude_change", t.maxAmplitudeChange);
    t.stages = r.integer(j, "stages", t.stages);
    t.diagonalNeighbours = r.boolean(j, "diagonal_neighbours", t.diagonalNeighbours);
    return t;
}

json sectionsJson(const SectionDisplay& d) {
    return {{"colormap", colormapKey(d.colormap)},
            {"clip_mode", toString(d.clipMode)},
            {"clip_percentile", d.clipPercentile},
            {"clip_amplitude", d.clipAmplitude},
            {"polarity_reversed", d.polarityReversed},
            {"mode", toString(d.mode)},
            {"time_slice_orientation", toString(d.timeSliceOrientation)},
            {"grid", d.grid},
            {"fixed_scale", d.fixedScale},
            {"traces_per_cm", d.tracesPerCm},
            {"z_per_cm", d.zPerCm}};
}

template <typename Enum, std::size_t N>
Enum enumFromText(const json& j, const char* key, const std::array<Enum, N>& values, Enum fallback,
                  const Reader& r) {
    if (!j.contains(key)) return fallback;
    const std::string text = r.text(j, key);
    for (Enum e : values)
        if (text == toString(e)) return e;
    std::string known;
    for (Enum e : values) known += std::string(known.empty() ? "" : ", ") + toString(e);
    r.fail(std::string("'") + key + "' is \"" + text + "\", not one of " + known);
}

SectionDisplay sectionsFromJson(const json& j, const Reader& r) {
    SectionDisplay d;
    if (!j.is_object()) r.fail("'sections' is not an object");
    if (j.contains("colormap")) {
        const std::string key = r.text(j, "colormap");
        const auto map = colormapFromKey(key);
        if (!map) r.fail("unknown colour map \"" + key + "\"");
        d.colormap = *map;
    }
    d.clipMode = enumFromText(j, "clip_mode", std::array{ClipMode::Percentile, ClipMode::Amplitude},
                              d.clipMode, r);
    d.clipPercentile = r.number(j, "clip_percentile", d.clipPercentile);
    d.clipAmplitude = r.number(j, "clip_amplitude", d.clipAmplitude);
    if (!(d.clipPercentile >= 0.0 && d.clipPercentile <= 49.0) || !(d.clipAmplitude >= 0.0))
        r.fail("section clip out of range (percentile in [0, 49], amplitude ≥ 0)");
    d.polarityReversed = r.boolean(j, "polarity_reversed", false);
    d.mode = enumFromText(
        j, "mode",
        std::array{SectionMode::Density, SectionMode::Wiggle, SectionMode::WiggleDensity}, d.mode,
        r);
    d.timeSliceOrientation =
        enumFromText(j, "time_slice_orientation",
                     std::array{TimeSliceOrientation::Map, TimeSliceOrientation::Lines},
                     d.timeSliceOrientation, r);
    d.grid = r.boolean(j, "grid", false);
    d.fixedScale = r.boolean(j, "fixed_scale", false);
    d.tracesPerCm = r.number(j, "traces_per_cm", d.tracesPerCm);
    d.zPerCm = r.number(j, "z_per_cm", d.zPerCm);
    if (!(d.tracesPerCm > 0.0) || !(d.zPerCm > 0.0))
        r.fail("section scale must be positive (traces_per_cm, z_per_cm)");
    return d;
}

json viewJson(const ProjectView& v) {
    const ProjectCamera& c = v.camera;
    const ProjectRender& p = v.render;
    return {
        {"sections", sectionsJson(v.sections)},
        {"slices", {{"inline", v.slices[0]}, {"crossline", v.slices[1]}, {"sample", v.slices[2]}}},
        {"slice_planes", v.slicePlanesShown},
        {"vertical_scale", v.verticalScale},
        {"camera",
         {{"target", c.target},
          {"azimuth_deg", c.azimuthDegrees},
          {"elevation_deg", c.elevationDegrees},
          {"distance", c.distance},
          {"fov_deg", c.fieldOfViewDegrees},
          {"orthographic", c.orthographic},
          {"orthographic_height", c.orthographicHeight}}},
        {"render",
         {{"shading", p.shading},
          {"step", p.step},
          {"occlusion_interval", p.occlusionInterval},
          {"cone_angle_deg", p.coneAngleDegrees},
          {"absorption", p.absorption},
          {"ambient", p.ambient},
          {"early_termination", p.earlyTermination},
          {"horizon_reveal", p.horizonReveal}}},
        {"active_transfer_function", v.activeTransferFunction},
        {"active_horizon", v.activeHorizon},
        {"active_line", v.activeLine},
        {"horizon_colouring", toString(v.horizonColouring)},
        {"light",
         {{"frame", toString(v.light.frame)},
          {"azimuth_deg", v.light.azimuthDegrees},
          {"elevation_deg", v.light.elevationDegrees}}},
        {"window_geometry", v.windowGeometry},
        {"dock_state", v.dockState},
    };
}

ProjectView viewFromJson(const json& j, const Reader& r) {
    ProjectView v;
    if (!j.is_object()) r.fail("'view' is not an object");
    if (j.contains("slices")) {
        const json& s = j["slices"];
        v.slices = {r.integer(s, "inline"), r.integer(s, "crossline"), r.integer(s, "sample")};
    }
    v.slicePlanesShown = r.boolean(j, "slice_planes", true);
    v.verticalScale = r.number(j, "vertical_scale", 0.0);
    if (!(v.verticalScale == 0.0 || (v.verticalScale >= 0.01 && v.verticalScale <= 100.0)))
        r.fail("view vertical_scale must be 0 (the survey's default) or in [0.01, 100]");
    if (j.contains("sections")) v.sections = sectionsFromJson(j["sections"], r);
    if (j.contains("camera")) {
        const json& c = j["camera"];
        const json& t = r.field(c, "target");
        if (!t.is_array() || t.size() != 3 || !t[0].is_number() || !t[1].is_number() ||
            !t[2].is_number())
            r.fail("camera target is not three numbers");
        for (int i = 0; i < 3; ++i)
            v.camera.target[static_cast<std::size_t>(i)] =
                t[static_cast<std::size_t>(i)].get<double>();
        v.camera.azimuthDegrees = r.number(c, "azimuth_deg");
        v.camera.elevationDegrees = r.number(c, "elevation_deg");
        v.camera.distance = r.number(c, "distance");
        v.camera.fieldOfViewDegrees = r.number(c, "fov_deg");
        v.camera.orthographic = r.boolean(c, "orthographic", false);
        v.camera.orthographicHeight = r.number(c, "orthographic_height", 2.0);
        if (!(v.camera.distance > 0.0) ||
            !(v.camera.fieldOfViewDegrees > 0.0 && v.camera.fieldOfViewDegrees < 180.0))
            r.fail("camera distance or field of view out of range");
    }
    if (j.contains("render")) {
        const json& p = j["render"];
        v.render.shading = r.text(p, "shading", "do");
        if (v.render.shading != "do" && v.render.shading != "ea")
            r.fail("render shading must be \"do\" or \"ea\"");
        v.render.step = r.number(p, "step", 1.0);
        v.render.occlusionInterval = r.integer(p, "occlusion_interval", 1);
        v.render.coneAngleDegrees = r.number(p, "cone_angle_deg", 30.0);
        v.render.absorption = r.number(p, "absorption", 1.0);
        v.render.ambient = r.number(p, "ambient", 1.0);
        v.render.earlyTermination = r.boolean(p, "early_termination", true);
        v.render.horizonReveal = r.number(p, "horizon_reveal", 0.5);
        if (!(v.render.horizonReveal >= 0.0 && v.render.horizonReveal <= 1.0))
            r.fail("render horizon_reveal must be in [0, 1]");
        if (!(v.render.step > 0.0) || v.render.occlusionInterval < 1 ||
            !(v.render.coneAngleDegrees >= 0.0 && v.render.coneAngleDegrees < 90.0))
            r.fail("render parameters out of range");
    }
    v.activeTransferFunction = r.integer(j, "active_transfer_function", 0);
    v.activeHorizon = r.integer(j, "active_horizon", -1);
    v.activeLine = r.integer(j, "active_line", -1);
    const std::string colouring = r.text(j, "horizon_colouring", "z");
    if (colouring != "z" && colouring != "amplitude")
        r.fail("view horizon_colouring must be \"z\" or \"amplitude\"");
    v.horizonColouring =
        colouring == "amplitude" ? HorizonColouring::Amplitude : HorizonColouring::ZValue;
    if (j.contains("light")) {
        const json& l = j["light"];
        if (!l.is_object()) r.fail("view 'light' is not an object");
        const std::string frame = r.text(l, "frame", "view");
        if (frame != "view" && frame != "survey")
            r.fail("view light frame must be \"view\" or \"survey\"");
        v.light.frame = frame == "survey" ? LightFrame::Survey : LightFrame::View;
        v.light.azimuthDegrees = r.number(l, "azimuth_deg", 0.0);
        v.light.elevationDegrees = r.number(l, "elevation_deg", 0.0);
        const bool survey = v.light.frame == LightFrame::Survey;
        if (!(survey ? v.light.azimuthDegrees >= 0.0 && v.light.azimuthDegrees < 360.0
                     : v.light.azimuthDegrees >= -180.0 && v.light.azimuthDegrees <= 180.0))
            r.fail(survey ? "view light azimuth_deg must be in [0, 360) for the survey frame"
                          : "view light azimuth_deg must be in [-180, 180] for the view frame");
        if (!(v.light.elevationDegrees >= -90.0 && v.light.elevationDegrees <= 90.0))
            r.fail("view light elevation_deg must be in [-90, 90]");
    }
    v.windowGeometry = r.text(j, "window_geometry", "");
    v.dockState = r.text(j, "dock_state", "");
    return v;
}

// Schema 3 → 4: arbitrary lines appear (none).
json migrateFrom3(json v3) {
    v3["schema_version"] = 4;
    v3["lines"] = json::array();
    return v3;
}

// Schema 2 → 3: the view gains its light, the headlight of every earlier project.
json migrateFrom2(json v2) {
    v2["schema_version"] = 3;
    if (v2.contains("view") && v2["view"].is_object())
        v2["view"]["light"] = {{"frame", "view"}, {"azimuth_deg", 0.0}, {"elevation_deg", 0.0}};
    return v2;
}

// Schema 1 → 2: one volume and one transfer function become lists; view state moves under
// "view"; horizons appear (none).
json migrateFrom1(const json& v1, const Reader& r) {
    json v2 = json::object();
    v2["schema_version"] = 2;
    v2["name"] = r.text(v1, "name", "");
    v2["survey"] = r.field(v1, "survey");
    v2["volumes"] = json::array({{{"name", "seismic"},
                                  {"path", r.text(v1, "volume")},
                                  {"source_segy", r.text(v1, "source_segy", "")}}});
    v2["active_volume"] = 0;
    v2["transfer_functions"] = json::array();
    if (v1.contains("transfer_function"))
        v2["transfer_functions"].push_back(v1["transfer_function"]);
    v2["horizons"] = json::array();
    json view = json::object();
    if (v1.contains("slices")) {
        const json& s = v1["slices"];
        if (!s.is_array() || s.size() != 3) r.fail("schema 1 'slices' is not three indices");
        view["slices"] = {{"inline", s[0]}, {"crossline", s[1]}, {"sample", s[2]}};
    }
    if (v1.contains("camera")) view["camera"] = v1["camera"];
    if (v1.contains("render")) view["render"] = v1["render"];
    v2["view"] = view;
    return v2;
}

std::string isoNow() {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
    return text;
}

// Writes the grids (content-addressed, only those not on disk yet) and returns the manifest.
json serialise(const fs::path& manifest, const ProjectState& state, const SaveObserver& observer) {
    const fs::path folder = projectFolder(manifest);
    json j = json::object();
    j["format"] = "penumbra-project";
    j["schema_version"] = kProjectSchemaVersion;
    j["saved_at"] = isoNow();
    j["name"] = state.name;
    j["survey"] = toJson(state.survey);
    j["volumes"] = json::array();
    for (const ProjectVolume& v : state.volumes)
        j["volumes"].push_back(
            {{"name", v.name}, {"path", v.path.generic_string()}, {"source_segy", v.sourceSegy}});
    j["active_volume"] = state.activeVolume;
    j["transfer_functions"] = json::array();
    for (const TransferFunction& tf : state.transferFunctions)
        j["transfer_functions"].push_back(toJson(tf));
    j["horizons"] = json::array();
    bool announced = false;
    for (const ProjectHorizon& ph : state.horizons) {
        const Horizon& h = ph.horizon;
        checkGridMatchesSurvey(h.grid, state.survey, "horizon '" + h.name + "'");
        const std::string bytes = encodeGrid(h.grid);
        const std::string name = hex64(fnv1a(bytes.data(), bytes.size())) + ".phz";
        const fs::path relative = fs::path(kHorizonFolder) / name;
        const fs::path absolute = folder / relative;
        std::error_code ec;
        if (!fs::exists(absolute, ec) || fs::file_size(absolute, ec) != bytes.size()) {
            if (!announced && observer) observer(SavePhase::HorizonData);
            announced = true;
            fs::create_directories(folder / kHorizonFolder, ec);
            if (ec)
                throw Error((folder / kHorizonFolder).string(),
                            "cannot create folder: " + ec.message());
            writeFileAtomically(absolute, bytes);
        }
        json seeds = json::array();
        for (const HorizonPick& p : h.seeds) seeds.push_back({p.il, p.xl, p.z});
        j["horizons"].push_back({{"name", h.name},
                                 {"colour", colourText(h.colour)},
                                 {"event", toString(h.event)},
                                 {"visible", ph.visible},
                                 {"line_width", ph.line.width},
                                 {"line_style", toString(ph.line.style)},
                                 {"seeds", seeds},
                                 {"grid",
                                  {{"file", relative.generic_string()},
                                   {"inlines", h.grid.inlines},
                                   {"crosslines", h.grid.crosslines},
                                   {"defined", h.grid.definedCount()}}},
                                 {"tracker", trackerJson(ph.tracker)}});
    }
    for (const std::string& raw : state.unloadedHorizons) j["horizons"].push_back(json::parse(raw));
    j["lines"] = json::array();
    for (const ArbitraryLine& line : state.lines) {
        checkLine(line, "line '" + line.name + "'");
        json nodes = json::array();
        for (const LineNode& n : line.nodes) nodes.push_back({n.inlineNumber, n.crosslineNumber});
        j["lines"].push_back({{"name", line.name}, {"nodes", nodes}});
    }
    j["view"] = viewJson(state.view);
    return j;
}

std::set<std::string> referencedGrids(const fs::path& file) {
    std::set<std::string> names;
    try {
        const json j = json::parse(readTextFile(file));
        for (const json& h : j.at("horizons"))
            if (h.contains("grid") && h["grid"].contains("file"))
                names.insert(fs::path(h["grid"]["file"].get<std::string>()).filename().string());
    } catch (...) {
        // An unreadable manifest protects nothing: its own loader will report it.
    }
    return names;
}

// Temporary files of atomic writes ("." name ".tmp-" pid "-" hex) left by a process that was
// killed mid-write. Those of live processes are saves in progress and are left alone.
void removeDeadTemporaries(const fs::path& dir) {
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        const auto mark = name.rfind(".tmp-");
        if (name.empty() || name[0] != '.' || mark == std::string::npos) continue;
        const long long pid = std::atoll(name.c_str() + mark + 5);
        if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)) {
            std::error_code removeError;
            fs::remove(it->path(), removeError);
        }
    }
}

// Removes grid files referenced by neither the manifest nor the recovery file. Only names of
// the form <16 hex digits>.phz are candidates: nothing else in the folder is ever touched.
void collectGarbage(const fs::path& manifest) {
    std::set<std::string> keep = referencedGrids(manifest);
    if (fs::exists(recoveryPath(manifest))) keep.merge(referencedGrids(recoveryPath(manifest)));
    std::error_code ec;
    const fs::path dir = projectFolder(manifest) / kHorizonFolder;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.size() != 20 || name.substr(16) != ".phz" ||
            name.find_first_not_of("0123456789abcdef") < 16 || keep.count(name))
            continue;
        std::error_code removeError;
        fs::remove(it->path(), removeError);
    }
    removeDeadTemporaries(projectFolder(manifest));
    removeDeadTemporaries(dir);
}

LoadedProject parseWithReader(const std::string& text, const fs::path& manifest, const Reader& r) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::exception& e) {
        r.fail(text.empty() ? std::string("the file is empty")
                            : std::string("not valid JSON (") + e.what() + ")");
    }
    LoadedProject loaded;
    try {
        if (!j.is_object()) r.fail("not a JSON object");
        const int version = r.integer(j, "schema_version");
        if (version > kProjectSchemaVersion)
            throw Error(r.file, "written by a newer Penumbra (project schema " +
                                    std::to_string(version) + "; this version reads up to " +
                                    std::to_string(kProjectSchemaVersion) + ")");
        if (version < 1) r.fail("schema_version " + std::to_string(version) + " does not exist");
        loaded.migratedFrom = version;
        if (version == 1) j = migrateFrom1(j, r);
        if (version <= 2) j = migrateFrom2(std::move(j));
        if (version <= 3) j = migrateFrom3(std::move(j));

        ProjectState& s = loaded.state;
        s.name = r.text(j, "name", manifest.stem().string());
        try {
            s.survey = surveyFromJson(r.field(j, "survey"), r.file);
        } catch (const Error& e) {
            r.fail(std::string("survey: ") + e.problem());
        }
        for (const json& v : r.array(j, "volumes")) {
            ProjectVolume pv{r.text(v, "name", "seismic"), fs::path(r.text(v, "path")),
                             r.text(v, "source_segy", "")};
            if (pv.path.empty()) r.fail("a volume has an empty path");
            s.volumes.push_back(pv);
            const fs::path volume = resolveVolumePath(manifest, pv);
            const auto problem = notARegularFile(volume);  // never opens it: a FIFO would block
            loaded.volumeMissing.push_back(problem.has_value());
            if (problem)
                loaded.warnings.push_back(
                    {ProjectWarning::Kind::MissingVolume,
                     volume.string() + ": " +
                         (*problem == "file not found" ? "volume file not found" : *problem),
                     static_cast<int>(s.volumes.size()) - 1});
        }
        s.activeVolume = r.integer(j, "active_volume", 0);
        if (!s.volumes.empty() &&
            (s.activeVolume < 0 || s.activeVolume >= static_cast<int>(s.volumes.size())))
            s.activeVolume = 0;
        if (j.contains("transfer_functions")) {
            int index = 0;
            for (const json& tf : r.array(j, "transfer_functions")) {
                try {
                    s.transferFunctions.push_back(transferFunctionFromJson(tf, r.file));
                } catch (const Error& e) {
                    loaded.warnings.push_back({ProjectWarning::Kind::BadTransferFunction,
                                               r.file + ": transfer function " +
                                                   std::to_string(index + 1) +
                                                   " skipped: " + e.problem(),
                                               index});
                }
                ++index;
            }
        }
        if (j.contains("horizons")) {
            int index = 0;
            for (const json& hj : r.array(j, "horizons")) {
                ProjectHorizon ph;
                Horizon& h = ph.horizon;
                h.name = r.text(hj, "name");
                h.colour = parseColour(r.text(hj, "colour", "#ffc800"), r);
                try {
                    h.event = parseHorizonEvent(r.text(hj, "event", "peak"));
                } catch (const Error& e) {
                    r.fail("horizon '" + h.name + "': " + e.problem());
                }
                ph.visible = r.boolean(hj, "visible", true);
                ph.line.width = r.number(hj, "line_width", ph.line.width);
                if (!(ph.line.width >= 0.5 && ph.line.width <= 8.0))
                    r.fail("horizon '" + h.name + "': line_width must be in [0.5, 8] pixels");
                ph.line.style =
                    enumFromText(hj, "line_style",
                                 std::array{LineStyle::Solid, LineStyle::Dashed, LineStyle::Dotted},
                                 ph.line.style, r);
                if (hj.contains("seeds"))
                    for (const json& p : r.array(hj, "seeds")) {
                        if (!p.is_array() || p.size() != 3 || !p[0].is_number() ||
                            !p[1].is_number() || !p[2].is_number())
                            r.fail("horizon '" + h.name + "': a seed is not [IL, XL, Z]");
                        h.seeds.push_back(
                            {p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
                    }
                ph.tracker = trackerFromJson(hj.contains("tracker") ? hj["tracker"] : json(), r);
                const std::string named = r.text(r.field(hj, "grid"), "file");
                try {
                    const fs::path gridFile = confinedGridFile(manifest, named);
                    h.grid = decodeGrid(readTextFile(gridFile, gridFileBytes(s.survey)),
                                        gridFile.string());
                    checkGridMatchesSurvey(h.grid, s.survey, gridFile.string());
                    s.horizons.push_back(std::move(ph));
                } catch (const Error& e) {
                    loaded.warnings.push_back({ProjectWarning::Kind::BadHorizon,
                                               "horizon '" + h.name + "' not loaded: " + e.what() +
                                                   " (its entry and file are kept)",
                                               index});
                    s.unloadedHorizons.push_back(hj.dump());
                }
                ++index;
            }
        }
        for (const json& lj : r.array(j, "lines")) {
            ArbitraryLine line;
            line.name = r.text(lj, "name");
            for (const json& n : r.array(lj, "nodes")) {
                if (!n.is_array() || n.size() != 2 || !n[0].is_number() || !n[1].is_number())
                    r.fail("line '" + line.name + "': a node is not [IL, XL]");
                line.nodes.push_back({n[0].get<double>(), n[1].get<double>()});
            }
            try {
                checkLine(line, "line '" + line.name + "'");
            } catch (const Error& e) {
                r.fail(e.what());
            }
            s.lines.push_back(std::move(line));
        }
        if (j.contains("view")) s.view = viewFromJson(j["view"], r);
        for (int axis = 0; axis < 3; ++axis) {
            const int count = axis == 0   ? s.survey.inlines.count()
                              : axis == 1 ? s.survey.crosslines.count()
                                          : s.survey.z.count;
            s.view.slices[static_cast<std::size_t>(axis)] = std::clamp(
                s.view.slices[static_cast<std::size_t>(axis)], 0, std::max(0, count - 1));
        }
        if (s.view.activeTransferFunction < 0 ||
            s.view.activeTransferFunction >= static_cast<int>(s.transferFunctions.size()))
            s.view.activeTransferFunction = 0;
        if (s.view.activeHorizon >= static_cast<int>(s.horizons.size())) s.view.activeHorizon = -1;
        if (s.view.activeLine < -1 || s.view.activeLine >= static_cast<int>(s.lines.size()))
            s.view.activeLine = s.lines.empty() ? -1 : 0;
    } catch (const json::exception& e) {
        r.fail(e.what());
    }
    return loaded;
}

}  // namespace

fs::path projectFolder(const fs::path& manifest) {
    const fs::path parent = manifest.parent_path();
    return parent.empty() ? fs::path(".") : parent;
}

fs::path recoveryPath(const fs::path& manifest) {
    return projectFolder(manifest) / ("." + manifest.filename().string() + ".recovery");
}

fs::path lockPath(const fs::path& manifest) {
    return projectFolder(manifest) / ("." + manifest.filename().string() + ".lock");
}

fs::path resolveVolumePath(const fs::path& manifest, const ProjectVolume& volume) {
    return volume.path.is_absolute() ? volume.path : projectFolder(manifest) / volume.path;
}

fs::path manifestVolumePath(const fs::path& manifest, const fs::path& file) {
    std::error_code ec;
    const fs::path folder = fs::weakly_canonical(fs::absolute(projectFolder(manifest), ec), ec);
    const fs::path target = fs::weakly_canonical(fs::absolute(file, ec), ec);
    const fs::path relative = target.lexically_relative(folder);
    if (!relative.empty() && *relative.begin() != "..") return relative;
    return target;
}

void saveProject(const fs::path& manifest, const ProjectState& state,
                 const SaveObserver& observer) {
    const json j = serialise(manifest, state, observer);
    if (observer) observer(SavePhase::Manifest);
    writeFileAtomically(manifest, j.dump(2) + "\n");
    if (observer) observer(SavePhase::Cleanup);
    collectGarbage(manifest);
    if (observer) observer(SavePhase::Done);
}

void saveRecovery(const fs::path& manifest, const ProjectState& state) {
    const json j = serialise(manifest, state, {});
    writeFileAtomically(recoveryPath(manifest), j.dump(2) + "\n");
}

void removeRecovery(const fs::path& manifest) {
    std::error_code ec;
    fs::remove(recoveryPath(manifest), ec);
    if (fs::exists(manifest, ec)) collectGarbage(manifest);
}

bool hasRecovery(const fs::path& manifest) {
    std::error_code ec;
    return fs::is_regular_file(recoveryPath(manifest), ec);
}

LoadedProject parseProject(const std::string& text, const fs::path& manifest) {
    return parseWithReader(text, manifest, Reader{manifest.string()});
}

LoadedProject loadProject(const fs::path& manifest) {
    std::error_code ec;
    if (!fs::exists(manifest, ec)) throw Error(manifest.string(), "project file not found");
    return parseWithReader(readManifestText(manifest), manifest, Reader{manifest.string()});
}

LoadedProject loadRecovery(const fs::path& manifest) {
    const fs::path file = recoveryPath(manifest);
    return parseWithReader(readManifestText(file), manifest, Reader{file.string()});
}

}  // namespace penumbra
