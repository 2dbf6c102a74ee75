#include "penumbra/horizons/ArbitraryLine.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"
#include "penumbra/core/FileChecks.h"

namespace penumbra {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The cell below f on an axis of n cells and the weight of the one after it; false outside.
// Weights within 1e-9 of 0 or 1 become exact, so that a trace on a survey trace is that trace.
bool axisCell(double f, int64_t n, int64_t& i0, double& t) {
    if (!(f >= -1e-9 && f <= static_cast<double>(n - 1) + 1e-9)) return false;
    if (n == 1) {
        i0 = 0, t = 0.0;
        return true;
    }
    i0 = std::clamp<int64_t>(static_cast<int64_t>(std::floor(f)), 0, n - 2);
    t = std::clamp(f - static_cast<double>(i0), 0.0, 1.0);
    if (t < 1e-9) t = 0.0;
    if (t > 1.0 - 1e-9) t = 1.0;
    return true;
}

// The (up to) four cells around a trace with their weights; weights of 0 are left out.
struct Neighbours {
    int count = 0;
    int64_t il[4], xl[4];
    double weight[4];
};

bool neighbours(const LineTrace& trace, int64_t inlines, int64_t crosslines, Neighbours& n) {
    int64_t i0 = 0, x0 = 0;
    double ti = 0.0, tx = 0.0;
    if (!axisCell(trace.il, inlines, i0, ti) || !axisCell(trace.xl, crosslines, x0, tx))
        return false;
    n.count = 0;
    for (int di = 0; di < 2; ++di)
        for (int dx = 0; dx < 2; ++dx) {
            const double w = (di ? ti : 1.0 - ti) * (dx ? tx : 1.0 - tx);
            if (w == 0.0) continue;
            n.il[n.count] = i0 + di, n.xl[n.count] = x0 + dx, n.weight[n.count] = w;
            ++n.count;
        }
    return true;
}

}  // namespace

void checkLine(const ArbitraryLine& line, const std::string& what) {
    if (line.nodes.size() < 2)
        throw Error(what,
                    "a line needs at least 2 nodes, it has " + std::to_string(line.nodes.size()));
    for (std::size_t i = 0; i < line.nodes.size(); ++i)
        if (!std::isfinite(line.nodes[i].inlineNumber) ||
            !std::isfinite(line.nodes[i].crosslineNumber))
            throw Error(what, "node " + std::to_string(i + 1) + " is not a finite position");
        else if (std::abs(line.nodes[i].inlineNumber) > 1e9 ||
                 std::abs(line.nodes[i].crosslineNumber) > 1e9)
            throw Error(what, "node " + std::to_string(i + 1) +
                                  " lies beyond any survey's line numbers (over 10^9)");
    const bool onePlace = std::all_of(line.nodes.begin(), line.nodes.end(),
                                      [&](const LineNode& n) { return n == line.nodes.front(); });
    if (onePlace) throw Error(what, "all the line's nodes are at one place");
}

LinePath linePath(const Survey& survey, const ArbitraryLine& line) {
    checkLine(line, "line '" + line.name + "'");
    LinePath path;
    auto indexOf = [&](const LineNode& n) {
        return LineTrace{survey.inlines.indexOf(n.inlineNumber),
                         survey.crosslines.indexOf(n.crosslineNumber), 0.0};
    };
    LineTrace previous = indexOf(line.nodes.front());
    XY previousXY =
        survey.transform.toXY(line.nodes.front().inlineNumber, line.nodes.front().crosslineNumber);
    path.traces.push_back(previous);
    path.nodeTraces.push_back(0);
    for (std::size_t i = 1; i < line.nodes.size(); ++i) {
        const LineNode& node = line.nodes[i];
        const LineTrace next = indexOf(node);
        const XY nextXY = survey.transform.toXY(node.inlineNumber, node.crosslineNumber);
        const double length = std::hypot(nextXY.x - previousXY.x, nextXY.y - previousXY.y);
        if (length > 0.0) {
            // One trace per inline or crossline crossed, whichever is more: a diagonal passes
            // through the survey's traces, a line along an inline is that inline.
            const double across =
                std::max(std::abs(next.il - previous.il), std::abs(next.xl - previous.xl));
            const double steps = std::max(1.0, std::ceil(across - 1e-9));
            if (static_cast<double>(path.traces.size()) + steps > kMaxLineTraces)
                throw Error("line '" + line.name + "'",
                            "over " + std::to_string(kMaxLineTraces) +
                                " traces long: are its nodes in this survey's line numbers?");
            const int n = static_cast<int>(steps);
            for (int k = 1; k <= n; ++k) {
                const double t = static_cast<double>(k) / n;
                path.traces.push_back(k == n ? LineTrace{next.il, next.xl, path.length + length}
                                             : LineTrace{previous.il + (next.il - previous.il) * t,
                                                         previous.xl + (next.xl - previous.xl) * t,
                                                         path.length + length * t});
            }
            path.length += length;
        }
        path.nodeTraces.push_back(static_cast<int>(path.traces.size()) - 1);
        previous = next;
        previousXY = nextXY;
    }
    return path;
}

Slice2D lineSection(const Volume& volume, const LinePath& path) {
    if (volume.empty()) return lineSection(volume.shape(), path, nullptr);
    return lineSection(volume.shape(), path,
                       [&](int64_t il, int64_t xl, float* out) { volume.readTrace(il, xl, out); });
}

Slice2D lineSection(const VolumeShape& shape, const LinePath& path, const TraceReader& readTrace,
                    const ProgressCallback& progress) {
    Slice2D out;
    out.width = static_cast<int64_t>(path.traces.size());
    out.height = shape.samples;
    out.values.assign(static_cast<std::size_t>(out.width * out.height),
                      std::numeric_limits<float>::quiet_NaN());
    if (!readTrace) return out;
    std::vector<float> trace(static_cast<std::size_t>(shape.samples));
    std::vector<double> sum(static_cast<std::size_t>(shape.samples));
    for (int64_t c = 0; c < out.width; ++c) {
        // Every 64 traces, and at the end.
        if (c % 64 == 0 && !reportProgress(progress, double(c) / double(out.width)))
            throw Cancelled();
        Neighbours n;
        if (!neighbours(path.traces[static_cast<std::size_t>(c)], shape.inlines, shape.crosslines,
                        n))
            continue;
        std::fill(sum.begin(), sum.end(), 0.0);
        for (int k = 0; k < n.count; ++k) {
            readTrace(n.il[k], n.xl[k], trace.data());
            for (int64_t s = 0; s < shape.samples; ++s)
                sum[static_cast<std::size_t>(s)] +=
                    n.weight[k] * trace[static_cast<std::size_t>(s)];
        }
        // A weight of exactly 1 leaves the survey's value itself (1 · v + 0 = v).
        for (int64_t s = 0; s < shape.samples; ++s)
            out.values[static_cast<std::size_t>(s * out.width + c)] =
                static_cast<float>(sum[static_cast<std::size_t>(s)]);
    }
    if (!reportProgress(progress, 1.0)) throw Cancelled();
    return out;
}

std::vector<double> gridAlongLine(const std::vector<float>& cells, int64_t inlines,
                                  int64_t crosslines, const LinePath& path) {
    std::vector<double> out(path.traces.size(), kNaN);
    if (cells.size() != static_cast<std::size_t>(inlines * crosslines)) return out;
    for (std::size_t c = 0; c < path.traces.size(); ++c) {
        Neighbours n;
        if (!neighbours(path.traces[c], inlines, crosslines, n)) continue;
        double z = 0.0;
        for (int k = 0; k < n.count; ++k)
            z += n.weight[k] * cells[static_cast<std::size_t>(n.il[k] * crosslines + n.xl[k])];
        out[c] = z;  // NaN where a weighted cell is undefined
    }
    return out;
}

const char* toString(LineColumns columns) {
    return columns == LineColumns::XY ? "x-y" : "il-xl";
}

ArbitraryLine parseLineText(const std::string& text, const std::string& what, const Survey& survey,
                            LineColumns columns, const std::string& name) {
    ArbitraryLine line;
    line.name = name;
    std::istringstream in(text);
    std::string row;
    int rowNumber = 0;
    auto parse = [&](std::string_view s, double& v) {
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        return ec == std::errc() && end == s.data() + s.size() && std::isfinite(v);
    };
    while (std::getline(in, row)) {
        ++rowNumber;
        if (!row.empty() && row.back() == '\r') row.pop_back();
        const auto first = row.find_first_not_of(" \t");
        if (first == std::string::npos || row[first] == '#') continue;
        std::replace(row.begin(), row.end(), ',', ' ');
        std::istringstream fields(row);
        std::vector<std::string> tokens;
        for (std::string t; fields >> t;) tokens.push_back(t);
        double a = 0.0, b = 0.0;
        if (tokens.size() != 2 || !parse(tokens[0], a) || !parse(tokens[1], b))
            throw Error(what, "row " + std::to_string(rowNumber) +
                                  ": expected two finite numbers (" +
                                  (columns == LineColumns::XY ? "X Y" : "IL XL") + "), found '" +
                                  row.substr(first, 60) + "'");
        if (columns == LineColumns::XY) {
            const InlineCrossline p = survey.transform.toInlineCrossline(a, b);
            line.nodes.push_back({p.il, p.xl});
        } else {
            line.nodes.push_back({a, b});
        }
    }
    checkLine(line, what);
    return line;
}

ArbitraryLine readLineText(const std::filesystem::path& path, const Survey& survey,
                           LineColumns columns, const std::string& name) {
    requireRegularFile(path);
    // A line of 10^6 nodes at 40 characters each is far beyond any real one.
    const std::string text = readTextDocument(path, std::size_t(40) << 20);
    return parseLineText(text, path.string(), survey, columns,
                         name.empty() ? path.stem().string() : name);
}

void writeLineText(const std::filesystem::path& path, const ArbitraryLine& line,
                   const Survey& survey, LineColumns columns) {
    checkLine(line, path.string());
    std::string text = "# Penumbra arbitrary line '" + line.name + "', survey '" + survey.name +
                       "'\n# " + (columns == LineColumns::XY ? "X Y" : "IL XL") + "\n";
    char buffer[96];
    for (const LineNode& n : line.nodes) {
        if (columns == LineColumns::XY) {
            const XY p = survey.transform.toXY(n.inlineNumber, n.crosslineNumber);
            std::snprintf(buffer, sizeof buffer, "%.3f %.3f\n", p.x, p.y);
        } else {
            std::snprintf(buffer, sizeof buffer, "%.17g %.17g\n", n.inlineNumber,
                          n.crosslineNumber);
        }
        text += buffer;
    }
    writeFileAtomically(path, text);
}

}  // namespace penumbra
