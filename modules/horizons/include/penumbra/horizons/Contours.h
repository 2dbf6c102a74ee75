#pragma once

#include "penumbra/data/Export.h"

#include <vector>

#include "penumbra/horizons/Horizon.h"

namespace penumbra {

// Contour lines of a value per trace (a horizon's Z, an isochron) by marching squares over the
// IL/XL grid: in each cell of four defined traces, a level v crosses an edge whose ends lie on
// either side of it (a < v ≤ b), at the linear interpolation; a saddle (all four edges crossed)
// is resolved by the cell's mean. Cells next to an undefined trace have no contour.
struct PENUMBRA_DATA_EXPORT ContourSegment {
    double il0, xl0, il1, xl1;  // 0-based fractional trace indices
};
struct PENUMBRA_DATA_EXPORT ContourLevel {
    double value;
    std::vector<ContourSegment> segments;
};
// Levels at the multiples of `interval` within the grid's range, lowest first. Throws
// penumbra::Error for an interval that is not a positive number or that would give more than
// kMaxContourLevels levels.
inline constexpr int kMaxContourLevels = 2000;
PENUMBRA_DATA_EXPORT std::vector<ContourLevel> contourLevels(const HorizonGrid& grid,
                                                             double interval);
// A round interval (1, 2, 2.5 or 5 × 10^k) giving about `levels` contours over [lo, hi].
PENUMBRA_DATA_EXPORT double roundContourInterval(double lo, double hi, int levels = 10);

}  // namespace penumbra
