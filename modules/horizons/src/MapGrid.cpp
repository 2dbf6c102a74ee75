#include "penumbra/horizons/MapGrid.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string_view>

#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"

namespace penumbra {
namespace {

constexpr double kNull = 1.0e30;
constexpr int64_t kMaxNodes = int64_t(1) << 28;
constexpr int kValuesPerLine = 5;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
        s.remove_suffix(1);
    return s;
}

std::vector<std::string_view> lines(std::string_view text) {
    std::vector<std::string_view> out;
    while (!text.empty()) {
        const std::size_t end = text.find('\n');
        out.push_back(text.substr(0, end));
        if (end == std::string_view::npos) break;
        text.remove_prefix(end + 1);
    }
    return out;
}

std::optional<double> number(std::string_view s) {
    s = trim(s);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
    return v;
}

// Whitespace-separated numbers of `text`, as one list; the first token that is not a number
// (or a count beyond `limit`) is an error naming the file.
std::vector<double> values(const std::filesystem::path& path, std::string_view text,
                           int64_t limit) {
    std::vector<double> out;
    std::size_t i = 0;
    while (i < text.size()) {
        while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
        std::size_t j = i;
        while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
        if (j == i) break;
        const auto v = number(text.substr(i, j - i));
        if (!v)
            throw Error(path.string(),
                        "'" + std::string(text.substr(i, std::min<std::size_t>(j - i, 40))) +
                            "' among the grid values is not a number");
        if (static_cast<int64_t>(out.size()) >= limit)
            throw Error(path.string(), "holds more grid values than its header's rows × columns");
        out.push_back(*v);
        i = j;
    }
    return out;
}

bool isNull(double v, double null) {
    return !std::isfinite(v) || v == null || std::fabs(v - null) <= 1e-6 * std::fabs(null);
}

void checkShape(const std::filesystem::path& path, double rows, double columns, double xMin,
                double xMax, double yMin, double yMax) {
    if (!(rows >= 1 && columns >= 1 && rows == std::floor(rows) && columns == std::floor(columns)))
        throw Error(path.string(), "has no whole, positive number of grid rows and columns");
    if (rows * columns > double(kMaxNodes))
        throw Error(path.string(), "holds more than 2^28 grid nodes");
    for (double v : {xMin, xMax, yMin, yMax})
        if (!std::isfinite(v)) throw Error(path.string(), "has a grid extent that is not finite");
    if (!(xMax >= xMin && yMax >= yMin) || (columns > 1 && xMax == xMin) ||
        (rows > 1 && yMax == yMin))
        throw Error(path.string(), "has an empty or reversed grid extent");
}

// Column-major, each column north to south: both formats' order.
MapGrid fromColumns(const std::filesystem::path& path, MapGrid grid, const std::vector<double>& v,
                    double null) {
    const int64_t n = grid.rows * grid.columns;
    if (static_cast<int64_t>(v.size()) != n)
        throw Error(path.string(),
                    "holds " + std::to_string(v.size()) + " grid values; its header says " +
                        std::to_string(grid.rows) + " × " + std::to_string(grid.columns));
    grid.z.assign(static_cast<std::size_t>(n), kNaN);
    for (int64_t c = 0; c < grid.columns; ++c)
        for (int64_t r = 0; r < grid.rows; ++r) {
            const double value = v[static_cast<std::size_t>(c * grid.rows + r)];
            grid.z[static_cast<std::size_t>(r * grid.columns + c)] =
                isNull(value, null) ? kNaN : value;
        }
    return grid;
}

std::string format(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%15.7E", std::isfinite(v) ? v : kNull);
    return buffer;
}

void appendColumns(std::string& out, const MapGrid& grid) {
    for (int64_t c = 0; c < grid.columns; ++c) {
        for (int64_t r = 0; r < grid.rows; ++r) {
            out += format(grid.at(c, r));
            if ((r + 1) % kValuesPerLine == 0 || r + 1 == grid.rows) out += '\n';
        }
    }
}

std::string safeName(const std::string& name) {
    std::string out = name.empty() ? std::string("grid") : name;
    for (char& ch : out)
        if (ch == '@' || ch == ',' || ch == '\n' || ch == '\r' || ch == '!') ch = '_';
    return out;
}

std::string zmapText(const MapGrid& grid) {
    std::ostringstream s;
    s.precision(17);
    s << "! ZMAP+ grid written by Penumbra\n";
    s << "@" << safeName(grid.name) << " HEADER, GRID, " << kValuesPerLine << "\n";
    s << "     15, 1.0E+30, , 7, 1\n";
    s << "     " << grid.rows << ", " << grid.columns << ", " << grid.xMin << ", " << grid.xMax
      << ", " << grid.yMin << ", " << grid.yMax << "\n";
    s << "     0.0, 0.0, 0.0\n@\n";
    std::string out = s.str();
    appendColumns(out, grid);
    return out;
}

MapGrid readZmap(const std::filesystem::path& path, std::string_view text) {
    const auto all = lines(text);
    std::size_t i = 0;
    while (i < all.size() && (trim(all[i]).empty() || trim(all[i]).front() == '!')) ++i;
    if (i == all.size() || trim(all[i]).front() != '@')
        throw Error(path.string(), "is not a ZMAP+ grid (no '@' header line)");
    MapGrid grid;
    {
        const std::string_view header = trim(all[i]).substr(1);
        std::vector<std::string_view> fields;
        std::size_t from = 0;
        while (from <= header.size()) {
            const std::size_t comma = header.find(',', from);
            fields.push_back(trim(header.substr(from, comma - from)));
            if (comma == std::string_view::npos) break;
            from = comma + 1;
        }
        if (fields.size() < 2 || fields[1] != "GRID")
            throw Error(path.string(), "is a ZMAP+ file but not a GRID");
        std::string name(fields[0]);
        if (const auto h = name.rfind(" HEADER"); h != std::string::npos && h + 7 == name.size())
            name.erase(h);
        grid.name = std::string(trim(name));
    }
    // The header's 14 comma-separated fields, over however many lines, up to the closing '@'.
    std::string joined;
    for (++i; i < all.size(); ++i) {
        const std::string_view line = trim(all[i]);
        if (line.empty() || line.front() == '!') continue;
        if (line == "@") break;
        joined.append(line).append(",");
    }
    if (i == all.size()) throw Error(path.string(), "has no '@' line closing its ZMAP+ header");
    std::vector<std::string> fields;
    {
        std::stringstream in(joined);
        std::string field;
        while (std::getline(in, field, ',')) fields.emplace_back(trim(field));
    }
    if (fields.size() < 14)
        throw Error(path.string(),
                    "has a ZMAP+ header of " + std::to_string(fields.size()) + " fields, not 14");
    double null = kNull;
    if (const auto v = number(fields[1]))
        null = *v;
    else if (const auto s = number(fields[2]))
        null = *s;
    std::array<double, 6> shape{};
    for (int k = 0; k < 6; ++k) {
        const auto v = number(fields[static_cast<std::size_t>(5 + k)]);
        if (!v) throw Error(path.string(), "has a ZMAP+ grid shape that is not numbers");
        shape[static_cast<std::size_t>(k)] = *v;
    }
    checkShape(path, shape[0], shape[1], shape[2], shape[3], shape[4], shape[5]);
    grid.rows = static_cast<int64_t>(shape[0]);
    grid.columns = static_cast<int64_t>(shape[1]);
    grid.xMin = shape[2], grid.xMax = shape[3], grid.yMin = shape[4], grid.yMax = shape[5];
    std::size_t offset = 0;
    for (std::size_t k = 0; k <= i; ++k) offset += all[k].size() + 1;
    const std::string_view data = offset < text.size() ? text.substr(offset) : std::string_view{};
    return fromColumns(path, grid, values(path, data, grid.rows * grid.columns), null);
}

std::string cps3Text(const MapGrid& grid) {
    double zMin = kNull, zMax = -kNull;
    for (double v : grid.z)
        if (std::isfinite(v)) zMin = std::min(zMin, v), zMax = std::max(zMax, v);
    if (zMin > zMax) zMin = zMax = 0.0;
    std::ostringstream s;
    s.precision(17);
    s << "FSASCI 0 1 COMPUTED 0 1.0E+30\n";
    s << "FSATTR 0 0\n";
    s << "FSLIMI " << grid.xMin << " " << grid.xMax << " " << grid.yMin << " " << grid.yMax << " "
      << zMin << " " << zMax << "\n";
    s << "FSNROW " << grid.rows << " " << grid.columns << "\n";
    s << "FSXINC " << grid.dx() << " " << grid.dy() << "\n";
    s << "->" << safeName(grid.name) << "\n";
    std::string out = s.str();
    appendColumns(out, grid);
    return out;
}

MapGrid readCps3(const std::filesystem::path& path, std::string_view text) {
    const auto all = lines(text);
    MapGrid grid;
    double null = kNull;
    bool seenAscii = false, seenLimits = false, seenRows = false;
    std::size_t i = 0;
    std::array<double, 4> limits{};
    for (; i < all.size(); ++i) {
        const std::string_view line = trim(all[i]);
        if (line.empty()) continue;
        if (line.rfind("->", 0) == 0) {
            grid.name = std::string(trim(line.substr(2)));
            continue;
        }
        if (line.rfind("FS", 0) != 0) break;  // the values begin
        std::vector<std::string_view> tokens;
        std::size_t from = 0;
        while (from < line.size()) {
            while (from < line.size() && std::isspace(static_cast<unsigned char>(line[from])))
                ++from;
            std::size_t to = from;
            while (to < line.size() && !std::isspace(static_cast<unsigned char>(line[to]))) ++to;
            if (to > from) tokens.push_back(line.substr(from, to - from));
            from = to;
        }
        auto numbers = [&](std::size_t count) {
            std::vector<double> v;
            for (std::size_t k = 1; k <= count; ++k) {
                const auto x = k < tokens.size() ? number(tokens[k]) : std::nullopt;
                if (!x) throw Error(path.string(), "has a bad " + std::string(tokens[0]) + " line");
                v.push_back(*x);
            }
            return v;
        };
        if (tokens[0] == "FSASCI") {
            seenAscii = true;
            if (tokens.size() >= 6)
                if (const auto v = number(tokens.back())) null = *v;
        } else if (tokens[0] == "FSLIMI") {
            const auto v = numbers(4);
            limits = {v[0], v[1], v[2], v[3]};
            seenLimits = true;
        } else if (tokens[0] == "FSNROW") {
            const auto v = numbers(2);
            checkShape(path, v[0], v[1], 0, 1, 0, 1);
            grid.rows = static_cast<int64_t>(v[0]);
            grid.columns = static_cast<int64_t>(v[1]);
            seenRows = true;
        }
    }
    if (!seenAscii) throw Error(path.string(), "is not a CPS-3 ASCII grid (no FSASCI line)");
    if (!seenLimits || !seenRows)
        throw Error(path.string(), "has no FSLIMI or FSNROW line: not a CPS-3 grid");
    grid.xMin = limits[0], grid.xMax = limits[1], grid.yMin = limits[2], grid.yMax = limits[3];
    checkShape(path, double(grid.rows), double(grid.columns), grid.xMin, grid.xMax, grid.yMin,
               grid.yMax);
    std::size_t offset = 0;
    for (std::size_t k = 0; k < i && k < all.size(); ++k) offset += all[k].size() + 1;
    const std::string_view data = offset < text.size() ? text.substr(offset) : std::string_view{};
    return fromColumns(path, grid, values(path, data, grid.rows * grid.columns), null);
}

}  // namespace

double MapGrid::sample(double x, double y) const {
    if (columns <= 0 || rows <= 0) return kNaN;
    auto axis = [](double position, int64_t n, double spacing, int64_t& i0, double& t) {
        if (n == 1) {
            i0 = 0, t = 0.0;
            return std::fabs(position) <= 1e-9;
        }
        const double f = position / spacing;
        if (!(f >= -1e-9 && f <= double(n - 1) + 1e-9)) return false;
        i0 = std::clamp<int64_t>(static_cast<int64_t>(std::floor(f)), 0, n - 2);
        t = std::clamp(f - double(i0), 0.0, 1.0);
        return true;
    };
    int64_t c0 = 0, r0 = 0;
    double tc = 0.0, tr = 0.0;
    if (!axis(x - xMin, columns, dx(), c0, tc) || !axis(yMax - y, rows, dy(), r0, tr)) return kNaN;
    double sum = 0.0;
    for (int dr = 0; dr < 2; ++dr)
        for (int dc = 0; dc < 2; ++dc) {
            const double w = (dc ? tc : 1.0 - tc) * (dr ? tr : 1.0 - tr);
            if (w == 0.0) continue;  // a node at zero weight may be null or missing
            const double v = at(std::min(c0 + dc, columns - 1), std::min(r0 + dr, rows - 1));
            if (std::isnan(v)) return kNaN;
            sum += w * v;
        }
    return sum;
}

const char* toString(MapGridFormat format) {
    return format == MapGridFormat::ZmapPlus ? "zmap" : "cps3";
}

std::optional<MapGridFormat> mapGridFormatOf(const std::filesystem::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (ext == ".zmap" || ext == ".zmp" || ext == ".dat") return MapGridFormat::ZmapPlus;
    if (ext == ".cps" || ext == ".cps3" || ext == ".grd") return MapGridFormat::Cps3;
    return std::nullopt;
}

void writeMapGrid(const std::filesystem::path& path, const MapGrid& grid, MapGridFormat format) {
    if (grid.rows < 1 || grid.columns < 1 ||
        grid.z.size() != static_cast<std::size_t>(grid.rows * grid.columns))
        throw Error(path.string(), "the grid to write is empty or inconsistent");
    writeFileAtomically(path, format == MapGridFormat::ZmapPlus ? zmapText(grid) : cps3Text(grid));
}

MapGrid readMapGrid(const std::filesystem::path& path, MapGridFormat format) {
    // 2^28 nodes of at most ~20 characters.
    const std::string text = readTextDocument(path, std::size_t(6) << 30);
    return format == MapGridFormat::ZmapPlus ? readZmap(path, text) : readCps3(path, text);
}

HorizonGrid isochronGrid(const HorizonGrid& top, const HorizonGrid& base) {
    if (top.inlines != base.inlines || top.crosslines != base.crosslines)
        throw Error("an isochron needs two horizons of one survey (their grids differ in size)");
    HorizonGrid thickness(top.inlines, top.crosslines);
    for (int64_t il = 0; il < thickness.inlines; ++il)
        for (int64_t xl = 0; xl < thickness.crosslines; ++xl)
            if (top.defined(il, xl) && base.defined(il, xl))
                thickness.set(il, xl, base.at(il, xl) - top.at(il, xl), HorizonCell::Interpolated);
    return thickness;
}

MapGrid mapGridFromHorizon(const HorizonGrid& horizon, const Survey& survey,
                           const std::string& name, double spacing) {
    checkGridMatchesSurvey(horizon, survey, name);
    if (!(spacing > 0.0)) {
        const auto bins = survey.binSize();
        spacing = std::min(bins[0], bins[1]);
    }
    if (!(std::isfinite(spacing) && spacing > 0.0))
        throw Error("grid spacing must be a positive number");
    double xMin = 1e300, xMax = -1e300, yMin = 1e300, yMax = -1e300;
    for (const SurveyCorner& c : survey.corners()) {
        xMin = std::min(xMin, c.xy.x), xMax = std::max(xMax, c.xy.x);
        yMin = std::min(yMin, c.xy.y), yMax = std::max(yMax, c.xy.y);
    }
    MapGrid grid;
    grid.name = name;
    grid.columns = static_cast<int64_t>(std::floor((xMax - xMin) / spacing + 1e-9)) + 1;
    grid.rows = static_cast<int64_t>(std::floor((yMax - yMin) / spacing + 1e-9)) + 1;
    if (grid.columns * grid.rows > kMaxNodes)
        throw Error("the grid would have more than 2^28 nodes: choose a larger spacing");
    grid.xMin = xMin, grid.xMax = xMin + double(grid.columns - 1) * spacing;
    grid.yMax = yMax, grid.yMin = yMax - double(grid.rows - 1) * spacing;
    grid.z.assign(static_cast<std::size_t>(grid.rows * grid.columns), kNaN);
    const int64_t ni = horizon.inlines, nx = horizon.crosslines;
    auto axis = [](double f, int64_t n, int64_t& i0, double& t) {
        if (n == 1) {
            i0 = 0, t = 0.0;
            return std::fabs(f) <= 1e-6;
        }
        if (!(f >= -1e-6 && f <= double(n - 1) + 1e-6)) return false;
        i0 = std::clamp<int64_t>(static_cast<int64_t>(std::floor(f)), 0, n - 2);
        t = std::clamp(f - double(i0), 0.0, 1.0);
        if (t < 1e-9) t = 0.0;
        if (t > 1.0 - 1e-9) t = 1.0;
        return true;
    };
    for (int64_t r = 0; r < grid.rows; ++r)
        for (int64_t c = 0; c < grid.columns; ++c) {
            const double x = grid.xMin + double(c) * spacing, y = grid.yMax - double(r) * spacing;
            const InlineCrossline lines = survey.transform.toInlineCrossline(x, y);
            int64_t i0 = 0, x0 = 0;
            double ti = 0.0, tx = 0.0;
            if (!axis(survey.inlines.indexOf(lines.il), ni, i0, ti) ||
                !axis(survey.crosslines.indexOf(lines.xl), nx, x0, tx))
                continue;
            double sum = 0.0;
            bool defined = true;
            for (int di = 0; di < 2 && defined; ++di)
                for (int dx = 0; dx < 2; ++dx) {
                    const double w = (di ? ti : 1.0 - ti) * (dx ? tx : 1.0 - tx);
                    if (w == 0.0) continue;
                    const int64_t il = std::min(i0 + di, ni - 1), xl = std::min(x0 + dx, nx - 1);
                    if (!horizon.defined(il, xl)) {
                        defined = false;
                        break;
                    }
                    sum += w * horizon.at(il, xl);
                }
            if (defined) grid.z[static_cast<std::size_t>(r * grid.columns + c)] = sum;
        }
    return grid;
}

HorizonGrid horizonFromMapGrid(const MapGrid& grid, const Survey& survey) {
    HorizonGrid out(survey.inlines.count(), survey.crosslines.count());
    for (int64_t il = 0; il < out.inlines; ++il)
        for (int64_t xl = 0; xl < out.crosslines; ++xl) {
            const InlineCrossline lines = survey.linesAt(double(il), double(xl));
            const XY p = survey.transform.toXY(lines.il, lines.xl);
            const double z = grid.sample(p.x, p.y);
            if (std::isfinite(z)) out.set(il, xl, static_cast<float>(z), HorizonCell::Interpolated);
        }
    return out;
}

}  // namespace penumbra
