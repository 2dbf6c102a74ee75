#include "penumbra/horizons/Gridding.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "penumbra/core/Error.h"
#include "penumbra/core/Parallel.h"

namespace penumbra {

void clearInterpolated(HorizonGrid& grid) {
    for (std::size_t i = 0; i < grid.cells.size(); ++i)
        if (grid.cells[i] == HorizonCell::Interpolated) {
            grid.cells[i] = HorizonCell::Undefined;
            grid.z[i] = std::numeric_limits<float>::quiet_NaN();
        }
}

int64_t fillHoles(HorizonGrid& grid, const GriddingParams& params) {
    if (!(params.maxDistance >= 0.0)) throw Error("gridding distance must not be negative");
    const double di = params.binSize[0], dx = params.binSize[1];
    if (!(di > 0.0 && dx > 0.0)) throw Error("gridding needs positive bin sizes");
    clearInterpolated(grid);
    const int64_t ni = grid.inlines, nx = grid.crosslines;
    if (ni == 0 || nx == 0 || params.maxDistance == 0.0) return 0;

    // Chamfer distance to the nearest data cell (two passes, 3 × 3 mask). It overestimates the
    // Euclidean distance by at most ~8 %, so it only rules out cells clearly out of reach; the
    // exact test is the window scan below.
    const double diagonal = std::hypot(di, dx);
    const double far = std::numeric_limits<double>::infinity();
    std::vector<double> distance(static_cast<std::size_t>(ni * nx), far);
    for (std::size_t t = 0; t < distance.size(); ++t)
        if (grid.cells[t] != HorizonCell::Undefined) distance[t] = 0.0;
    auto relax = [&](int64_t il, int64_t xl, int64_t oil, int64_t oxl, double step) {
        if (oil < 0 || oxl < 0 || oil >= ni || oxl >= nx) return;
        double& d = distance[static_cast<std::size_t>(il * nx + xl)];
        d = std::min(d, distance[static_cast<std::size_t>(oil * nx + oxl)] + step);
    };
    for (int64_t il = 0; il < ni; ++il)
        for (int64_t xl = 0; xl < nx; ++xl) {
            relax(il, xl, il - 1, xl, di);
            relax(il, xl, il, xl - 1, dx);
            relax(il, xl, il - 1, xl - 1, diagonal);
            relax(il, xl, il - 1, xl + 1, diagonal);
        }
    for (int64_t il = ni - 1; il >= 0; --il)
        for (int64_t xl = nx - 1; xl >= 0; --xl) {
            relax(il, xl, il + 1, xl, di);
            relax(il, xl, il, xl + 1, dx);
            relax(il, xl, il + 1, xl + 1, diagonal);
            relax(il, xl, il + 1, xl - 1, diagonal);
        }

    const double reach = params.maxDistance;
    const auto ri = static_cast<int64_t>(std::floor(reach / di)),
               rx = static_cast<int64_t>(std::floor(reach / dx));
    std::vector<float> filled(static_cast<std::size_t>(ni * nx),
                              std::numeric_limits<float>::quiet_NaN());
    parallelFor(0, ni, [&](int64_t il) {
        for (int64_t xl = 0; xl < nx; ++xl) {
            const auto t = static_cast<std::size_t>(il * nx + xl);
            if (grid.cells[t] != HorizonCell::Undefined || distance[t] > 1.09 * reach) continue;
            double weightSum = 0.0, valueSum = 0.0;
            int neighbours = 0;
            for (int64_t oil = std::max<int64_t>(0, il - ri); oil <= std::min(ni - 1, il + ri);
                 ++oil)
                for (int64_t oxl = std::max<int64_t>(0, xl - rx); oxl <= std::min(nx - 1, xl + rx);
                     ++oxl) {
                    const auto o = static_cast<std::size_t>(oil * nx + oxl);
                    if (grid.cells[o] == HorizonCell::Undefined) continue;
                    const double d = std::hypot(double(oil - il) * di, double(oxl - xl) * dx);
                    if (d > reach) continue;
                    const double w = 1.0 / std::pow(d, params.power);
                    weightSum += w;
                    valueSum += w * grid.z[o];
                    ++neighbours;
                }
            if (neighbours >= std::max(1, params.minNeighbours))
                filled[t] = static_cast<float>(valueSum / weightSum);
        }
    });
    int64_t count = 0;
    for (std::size_t t = 0; t < filled.size(); ++t)
        if (!std::isnan(filled[t])) {
            grid.z[t] = filled[t];
            grid.cells[t] = HorizonCell::Interpolated;
            ++count;
        }
    return count;
}

}  // namespace penumbra
