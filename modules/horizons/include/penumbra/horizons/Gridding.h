#pragma once

#include "penumbra/data/Export.h"

#include <array>
#include <cstdint>

#include "penumbra/horizons/Horizon.h"

namespace penumbra {

struct PENUMBRA_DATA_EXPORT GriddingParams {
    double maxDistance = 100.0;  // in CRS units (metres): cells farther from data stay undefined
    std::array<double, 2> binSize{25.0, 25.0};  // distance between inlines and between crosslines
    double power = 2.0;                         // inverse-distance weighting exponent
    int minNeighbours = 3;  // a cell needs at least this many data cells within maxDistance
};

// Fills undefined cells from the defined, non-interpolated ones within maxDistance by
// inverse-distance weighting. Filled cells are marked HorizonCell::Interpolated; existing
// interpolated cells are recomputed, so gridding twice gives the same result. Returns the number
// of cells filled.
PENUMBRA_DATA_EXPORT int64_t fillHoles(HorizonGrid& grid, const GriddingParams& params);

// Removes every interpolated cell again.
PENUMBRA_DATA_EXPORT void clearInterpolated(HorizonGrid& grid);

}  // namespace penumbra
