#include "penumbra/horizons/HorizonIO.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"

namespace penumbra {
namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return {};
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

HorizonColumn parseColumn(const std::string& name, const std::string& file) {
    const std::string n = lower(name);
    if (n == "il" || n == "inline") return HorizonColumn::Inline;
    if (n == "xl" || n == "crossline") return HorizonColumn::Crossline;
    if (n == "x" || n == "cdp_x") return HorizonColumn::X;
    if (n == "y" || n == "cdp_y") return HorizonColumn::Y;
    if (n == "z" || n == "time" || n == "depth" || n == "twt") return HorizonColumn::Z;
    throw Error(file, "unknown column '" + name + "' (expected IL, XL, X, Y or Z)");
}

std::string zUnitLabel(const Survey& survey, HorizonZ zAs) {
    if (zAs == HorizonZ::Samples) return "samples";
    return std::string(toString(survey.z.unit));
}

}  // namespace

const char* toString(HorizonColumn column) {
    switch (column) {
        case HorizonColumn::Inline:
            return "IL";
        case HorizonColumn::Crossline:
            return "XL";
        case HorizonColumn::X:
            return "X";
        case HorizonColumn::Y:
            return "Y";
        case HorizonColumn::Z:
            return "Z";
    }
    return "?";
}

void writeHorizonText(const std::filesystem::path& path, const Horizon& horizon,
                      const Survey& survey, const HorizonTextOptions& options) {
    checkGridMatchesSurvey(horizon.grid, survey, path.string());
    if (options.columns.empty())
        throw Error(path.string(), "no columns chosen for the horizon export");
    std::string text;
    if (options.header) {
        text += "# Penumbra horizon\n# name: " + horizon.name + "\n# survey: " + survey.name + "\n";
        text += std::string("# event: ") + toString(horizon.event) + "\n";
        text += "# z: " + zUnitLabel(survey, options.zAs) + "\n";
        if (survey.epsg) text += "# crs: EPSG:" + std::to_string(*survey.epsg) + "\n";
        if (options.undefinedValue) {
            char value[64];
            std::snprintf(value, sizeof value, "%.6g", *options.undefinedValue);
            text += std::string("# undefined: ") + value + "\n";
        }
        text += "# columns:";
        for (HorizonColumn c : options.columns) text += std::string(" ") + toString(c);
        text += "\n";
    }
    const HorizonGrid& g = horizon.grid;
    char field[64];
    for (int64_t il = 0; il < g.inlines; ++il)
        for (int64_t xl = 0; xl < g.crosslines; ++xl) {
            const bool defined = g.defined(il, xl);
            if (!defined && !options.undefinedValue) continue;
            const InlineCrossline lines = survey.linesAt(double(il), double(xl));
            const XY xy = survey.transform.toXY(lines);
            double z = defined ? g.at(il, xl) : *options.undefinedValue;
            if (defined && options.zAs == HorizonZ::Samples) z = survey.z.indexOf(z);
            for (std::size_t c = 0; c < options.columns.size(); ++c) {
                int n = 0;
                switch (options.columns[c]) {
                    case HorizonColumn::Inline:
                        n = std::snprintf(field, sizeof field, "%d", int(std::lround(lines.il)));
                        break;
                    case HorizonColumn::Crossline:
                        n = std::snprintf(field, sizeof field, "%d", int(std::lround(lines.xl)));
                        break;
                    case HorizonColumn::X:
                        n = std::snprintf(field, sizeof field, "%.2f", xy.x);
                        break;
                    case HorizonColumn::Y:
                        n = std::snprintf(field, sizeof field, "%.2f", xy.y);
                        break;
                    case HorizonColumn::Z:
                        n = std::snprintf(field, sizeof field, defined ? "%.4f" : "%.6g", z);
                        break;
                }
                if (c) text += ' ';
                text.append(field, static_cast<std::size_t>(n));
            }
            text += '\n';
        }
    writeFileAtomically(path, text);
}

namespace {
// A "# key: value" header line (t trimmed, starting with '#'): its lower-case key and its value.
bool headerEntry(const std::string& t, std::string& key, std::string& value) {
    const auto colon = t.find(':');
    if (colon == std::string::npos) return false;
    key = lower(trim(t.substr(1, colon - 1)));
    value = trim(t.substr(colon + 1));
    return true;
}

HorizonZ parseZUnit(const std::string& value) {
    return lower(value) == "samples" ? HorizonZ::Samples : HorizonZ::SurveyUnit;
}
}  // namespace

std::optional<HorizonZ> horizonTextZUnit(const std::filesystem::path& path) {
    std::istringstream lines(readTextFile(path));
    std::string line, key, value;
    while (std::getline(lines, line)) {
        const std::string t = trim(line);
        if (t.empty()) continue;
        if (t[0] != '#') break;  // the header ends at the first data line
        if (headerEntry(t, key, value) && key == "z") return parseZUnit(value);
    }
    return std::nullopt;
}

Horizon readHorizonText(const std::filesystem::path& path, const Survey& survey,
                        const HorizonTextOptions& options, HorizonImportReport* report) {
    const std::string file = path.string();
    const std::string text = readTextFile(path);
    Horizon horizon = makeHorizon(survey, path.stem().string());
    std::vector<HorizonColumn> columns = options.columns;
    HorizonZ zAs = options.zAs;
    std::optional<double> undefined = options.undefinedValue;
    HorizonImportReport counts;

    std::istringstream lines(text);
    std::string line;
    int lineNumber = 0;
    bool sawData = false;
    std::vector<double> values;
    while (std::getline(lines, line)) {
        ++lineNumber;
        const std::string t = trim(line);
        if (t.empty()) continue;
        if (t[0] == '#') {
            std::string key, value;
            if (sawData || !headerEntry(t, key, value)) continue;
            if (key == "name" && !value.empty())
                horizon.name = value;
            else if (key == "event")
                horizon.event = parseHorizonEvent(value);
            else if (key == "z")
                zAs = parseZUnit(value);
            else if (key == "undefined")
                undefined = std::strtod(value.c_str(), nullptr);
            else if (key == "columns") {
                columns.clear();
                std::istringstream names(value);
                std::string name;
                while (names >> name) columns.push_back(parseColumn(name, file));
            }
            continue;
        }
        sawData = true;
        const auto has = [&](HorizonColumn c) {
            return std::find(columns.begin(), columns.end(), c) != columns.end();
        };
        if (!has(HorizonColumn::Z) ||
            !((has(HorizonColumn::Inline) && has(HorizonColumn::Crossline)) ||
              (has(HorizonColumn::X) && has(HorizonColumn::Y))))
            throw Error(file, "the columns must include Z and either IL and XL or X and Y");
        values.clear();
        const char* p = t.c_str();
        const char* end = p + t.size();
        while (p < end) {
            while (p < end && (*p == ' ' || *p == '\t' || *p == ',' || *p == ';')) ++p;
            if (p >= end) break;
            char* next = nullptr;
            const double v = std::strtod(p, &next);
            if (next == p)
                throw Error(file, "line " + std::to_string(lineNumber) + ": '" + t.substr(0, 40) +
                                      "' is not a number");
            values.push_back(v);
            p = next;
        }
        if (values.size() != columns.size())
            throw Error(file, "line " + std::to_string(lineNumber) + ": " +
                                  std::to_string(values.size()) + " values, expected " +
                                  std::to_string(columns.size()));
        double il = NAN, xl = NAN, x = NAN, y = NAN, z = NAN;
        for (std::size_t c = 0; c < columns.size(); ++c) switch (columns[c]) {
                case HorizonColumn::Inline:
                    il = values[c];
                    break;
                case HorizonColumn::Crossline:
                    xl = values[c];
                    break;
                case HorizonColumn::X:
                    x = values[c];
                    break;
                case HorizonColumn::Y:
                    y = values[c];
                    break;
                case HorizonColumn::Z:
                    z = values[c];
                    break;
            }
        ++counts.points;
        if (!std::isfinite(z) ||
            (undefined && std::abs(z - *undefined) <= 1e-6 * std::max(1.0, std::abs(*undefined)))) {
            ++counts.undefined;
            continue;
        }
        if (!(std::isfinite(il) && std::isfinite(xl))) {
            const InlineCrossline lines2 = survey.transform.toInlineCrossline(x, y);
            il = lines2.il;
            xl = lines2.xl;
        }
        const double ii = survey.inlines.indexOf(il), xi = survey.crosslines.indexOf(xl);
        const double ri = std::round(ii), rx = std::round(xi);
        if (std::abs(ii - ri) > 0.25 || std::abs(xi - rx) > 0.25 || ri < 0 || rx < 0 ||
            ri >= horizon.grid.inlines || rx >= horizon.grid.crosslines) {
            ++counts.outsideSurvey;
            continue;
        }
        const double zUnit = zAs == HorizonZ::Samples ? survey.z.valueAt(z) : z;
        const auto a = static_cast<int64_t>(ri), b = static_cast<int64_t>(rx);
        if (horizon.grid.defined(a, b)) ++counts.duplicates;
        horizon.grid.set(a, b, static_cast<float>(zUnit), HorizonCell::Tracked);
    }
    if (report) *report = counts;
    if (horizon.grid.definedCount() == 0)
        throw Error(file, counts.points == 0
                              ? "no horizon points in the file"
                              : "none of the " + std::to_string(counts.points) +
                                    " points lies on the survey grid with a defined Z");
    return horizon;
}

}  // namespace penumbra
