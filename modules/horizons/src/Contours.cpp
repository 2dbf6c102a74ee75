#include "penumbra/horizons/Contours.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "penumbra/core/Error.h"

namespace penumbra {

double roundContourInterval(double lo, double hi, int levels) {
    const double span = hi - lo;
    if (!(span > 0.0) || !std::isfinite(span) || levels < 1) return 1.0;
    const double raw = span / levels;
    const double decade = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
        if (m * decade >= raw) return m * decade;
    return 10.0 * decade;
}

std::vector<ContourLevel> contourLevels(const HorizonGrid& grid, double interval) {
    if (!(std::isfinite(interval) && interval > 0.0))
        throw Error("the contour interval must be a positive number");
    double lo = INFINITY, hi = -INFINITY;
    for (int64_t i = 0; i < grid.size(); ++i)
        if (grid.cells[static_cast<std::size_t>(i)] != HorizonCell::Undefined) {
            lo = std::min<double>(lo, grid.z[static_cast<std::size_t>(i)]);
            hi = std::max<double>(hi, grid.z[static_cast<std::size_t>(i)]);
        }
    std::vector<ContourLevel> levels;
    if (!(lo <= hi)) return levels;
    const double first = std::ceil(lo / interval), last = std::floor(hi / interval);
    if (last - first + 1 > kMaxContourLevels)
        throw Error("a contour interval of " + std::to_string(interval) + " gives more than " +
                    std::to_string(kMaxContourLevels) + " contours; choose a larger one");
    for (double k = first; k <= last; ++k) levels.push_back({k * interval, {}});
    if (levels.empty()) return levels;
    // Corners of a cell in order around it: (il, xl), (il, xl+1), (il+1, xl+1), (il+1, xl);
    // edge e joins corner e to corner e + 1.
    constexpr std::array<std::array<int, 2>, 4> kCorner{{{0, 0}, {0, 1}, {1, 1}, {1, 0}}};
    for (int64_t il = 0; il + 1 < grid.inlines; ++il)
        for (int64_t xl = 0; xl + 1 < grid.crosslines; ++xl) {
            std::array<double, 4> v{};
            bool defined = true;
            for (int c = 0; c < 4 && defined; ++c) {
                const int64_t i = il + kCorner[static_cast<std::size_t>(c)][0],
                              x = xl + kCorner[static_cast<std::size_t>(c)][1];
                defined = grid.defined(i, x);
                if (defined) v[static_cast<std::size_t>(c)] = grid.at(i, x);
            }
            if (!defined) continue;
            const double cellLo = *std::min_element(v.begin(), v.end());
            const double cellHi = *std::max_element(v.begin(), v.end());
            const auto from =
                static_cast<std::size_t>(std::max(0.0, std::ceil(cellLo / interval) - first));
            for (std::size_t k = from; k < levels.size() && levels[k].value <= cellHi; ++k) {
                const double level = levels[k].value;
                std::array<std::array<double, 2>, 4> at{};
                std::array<bool, 4> crossed{};
                int crossings = 0;
                for (int e = 0; e < 4; ++e) {
                    const double a = v[static_cast<std::size_t>(e)],
                                 b = v[static_cast<std::size_t>((e + 1) % 4)];
                    if ((a < level) == (b < level)) continue;
                    const double t = (level - a) / (b - a);
                    const auto& p = kCorner[static_cast<std::size_t>(e)];
                    const auto& q = kCorner[static_cast<std::size_t>((e + 1) % 4)];
                    at[static_cast<std::size_t>(e)] = {double(il) + p[0] + t * (q[0] - p[0]),
                                                       double(xl) + p[1] + t * (q[1] - p[1])};
                    crossed[static_cast<std::size_t>(e)] = true;
                    ++crossings;
                }
                auto add = [&](int e0, int e1) {
                    const auto& a = at[static_cast<std::size_t>(e0)];
                    const auto& b = at[static_cast<std::size_t>(e1)];
                    levels[k].segments.push_back({a[0], a[1], b[0], b[1]});
                };
                if (crossings == 2) {
                    int e0 = -1, e1 = -1;
                    for (int e = 0; e < 4; ++e)
                        if (crossed[static_cast<std::size_t>(e)]) (e0 < 0 ? e0 : e1) = e;
                    add(e0, e1);
                } else if (crossings == 4) {
                    // Corners 0 and 2 lie on one side, 1 and 3 on the other; the mean decides
                    // which pair the contour leaves joined.
                    const double mean = (v[0] + v[1] + v[2] + v[3]) / 4.0;
                    if ((mean < level) == (v[0] < level)) {
                        add(0, 1);  // around corner 1
                        add(2, 3);  // around corner 3
                    } else {
                        add(3, 0);  // around corner 0
                        add(1, 2);  // around corner 2
                    }
                }
            }
        }
    return levels;
}

}  // namespace penumbra
