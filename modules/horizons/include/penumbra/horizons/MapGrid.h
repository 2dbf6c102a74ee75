#pragma once

#include "penumbra/data/Export.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "penumbra/horizons/Horizon.h"
#include "penumbra/survey/Survey.h"

namespace penumbra {

// A regular, unrotated map grid in the survey's X/Y, as the industry's grid exchange formats hold
// it (ZMAP+ and CPS-3, docs/horizons.md): node (column c, row r) at x = xMin + c·dx and
// y = yMax − r·dy, column 0 west, row 0 north. NaN: a null node.
struct PENUMBRA_DATA_EXPORT MapGrid {
    std::string name;
    int64_t columns = 0, rows = 0;
    double xMin = 0.0, xMax = 0.0, yMin = 0.0, yMax = 0.0;  // the first and last nodes
    std::vector<double> z;                                  // z[row · columns + column]

    double dx() const { return columns > 1 ? (xMax - xMin) / double(columns - 1) : 0.0; }
    double dy() const { return rows > 1 ? (yMax - yMin) / double(rows - 1) : 0.0; }
    double at(int64_t column, int64_t row) const {
        return z[static_cast<std::size_t>(row * columns + column)];
    }
    // Bilinear between the four nodes around (x, y); NaN outside the grid or where one of them is
    // null.
    double sample(double x, double y) const;
};

enum class MapGridFormat { ZmapPlus, Cps3 };
PENUMBRA_DATA_EXPORT const char* toString(MapGridFormat format);  // "zmap", "cps3"
// From a file name: .zmap, .zmp, .dat → ZMAP+; .cps, .cps3, .grd → CPS-3; none otherwise.
PENUMBRA_DATA_EXPORT std::optional<MapGridFormat> mapGridFormatOf(const std::filesystem::path& p);

// ZMAP+ (Landmark's ASCII grid, which Petrel, Kingdom and OpendTect read and write) and CPS-3
// ASCII (FSASCI), written atomically, nulls as 1.0E+30. Reading throws penumbra::Error naming the
// file and the problem (not a grid of that format, a bad header, too few or too many values, a
// grid of more than 2^28 nodes, non-finite numbers that are not the null value).
PENUMBRA_DATA_EXPORT void writeMapGrid(const std::filesystem::path& path, const MapGrid& grid,
                                       MapGridFormat format);
PENUMBRA_DATA_EXPORT MapGrid readMapGrid(const std::filesystem::path& path, MapGridFormat format);

// A horizon (or any value per trace: an isochron) as a map grid over the survey's X/Y extent,
// nodes `spacing` apart (0: the smaller bin size), each node bilinear between the four traces
// around it (null outside the survey or next to an undefined trace).
PENUMBRA_DATA_EXPORT MapGrid mapGridFromHorizon(const HorizonGrid& horizon, const Survey& survey,
                                                const std::string& name, double spacing = 0.0);
// The isochron (thickness in time, or isopach in depth) from `top` down to `base`: base − top per
// trace, defined where both are (HorizonCell::Interpolated). Throws penumbra::Error for grids of
// different sizes.
PENUMBRA_DATA_EXPORT HorizonGrid isochronGrid(const HorizonGrid& top, const HorizonGrid& base);
// The other way: each trace takes the grid at its X/Y (MapGrid::sample), undefined where that is
// null. Cells of the result are HorizonCell::Interpolated.
PENUMBRA_DATA_EXPORT HorizonGrid horizonFromMapGrid(const MapGrid& grid, const Survey& survey);

}  // namespace penumbra
