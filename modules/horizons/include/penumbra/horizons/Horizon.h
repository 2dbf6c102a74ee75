#pragma once

#include "penumbra/data/Export.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "penumbra/survey/Survey.h"

namespace penumbra {

// The seismic event a horizon follows. Zero crossings are named by the sign change with
// increasing time: zc+ goes from negative to positive amplitude, zc- from positive to negative.
enum class HorizonEvent { Peak, Trough, ZeroCrossingUp, ZeroCrossingDown };

PENUMBRA_DATA_EXPORT const char* toString(HorizonEvent event);  // "peak", "trough", "zc+", "zc-"
PENUMBRA_DATA_EXPORT HorizonEvent
parseHorizonEvent(const std::string& text);  // also accepts the display names; throws

// Where a grid cell's value came from. Interpolated cells are never mistaken for tracked ones.
enum class HorizonCell : uint8_t { Undefined = 0, Seed = 1, Tracked = 2, Interpolated = 3 };

// A value per trace of the survey's IL/XL grid: cell (il, xl) at il * crosslines + xl, with
// il and xl 0-based volume indices. Z is in the survey's Z unit; NaN where undefined.
struct PENUMBRA_DATA_EXPORT HorizonGrid {
    int64_t inlines = 0;
    int64_t crosslines = 0;
    std::vector<float> z;
    std::vector<HorizonCell> cells;

    HorizonGrid() = default;
    HorizonGrid(int64_t inlineCount, int64_t crosslineCount)
        : inlines(inlineCount),
          crosslines(crosslineCount),
          z(static_cast<std::size_t>(inlineCount * crosslineCount),
            std::numeric_limits<float>::quiet_NaN()),
          cells(static_cast<std::size_t>(inlineCount * crosslineCount), HorizonCell::Undefined) {}

    int64_t size() const { return inlines * crosslines; }
    std::size_t index(int64_t il, int64_t xl) const {
        return static_cast<std::size_t>(il * crosslines + xl);
    }
    bool contains(int64_t il, int64_t xl) const {
        return il >= 0 && xl >= 0 && il < inlines && xl < crosslines;
    }
    float at(int64_t il, int64_t xl) const { return z[index(il, xl)]; }
    bool defined(int64_t il, int64_t xl) const {
        return cells[index(il, xl)] != HorizonCell::Undefined;
    }
    void set(int64_t il, int64_t xl, float value, HorizonCell how) {
        z[index(il, xl)] = value;
        cells[index(il, xl)] = how;
    }
    void clear(int64_t il, int64_t xl) {
        set(il, xl, std::numeric_limits<float>::quiet_NaN(), HorizonCell::Undefined);
    }
    int64_t count(HorizonCell how) const;
    int64_t definedCount() const { return size() - count(HorizonCell::Undefined); }
    bool operator==(const HorizonGrid& other) const;  // NaN == NaN for undefined cells
};

// A hand-placed seed: line numbers and Z in the survey's Z unit.
struct PENUMBRA_DATA_EXPORT HorizonPick {
    double il = 0.0;
    double xl = 0.0;
    double z = 0.0;
    bool operator==(const HorizonPick&) const = default;
};

struct PENUMBRA_DATA_EXPORT Rgb8 {
    uint8_t r = 255, g = 200, b = 0;
    bool operator==(const Rgb8&) const = default;
};

// One interpreted surface of a survey.
struct PENUMBRA_DATA_EXPORT Horizon {
    std::string name;
    Rgb8 colour;
    HorizonEvent event = HorizonEvent::Peak;
    std::vector<HorizonPick> seeds;
    HorizonGrid grid;

    bool operator==(const Horizon&) const = default;
};

// An empty horizon sized to the survey's grid.
PENUMBRA_DATA_EXPORT Horizon makeHorizon(const Survey& survey, std::string name,
                                         HorizonEvent event = HorizonEvent::Peak);

// A pleasant, distinct colour for the n-th horizon of a survey.
PENUMBRA_DATA_EXPORT Rgb8 horizonPalette(int n);

// Throws penumbra::Error (naming `what`) when the grid does not match the survey's IL/XL grid.
PENUMBRA_DATA_EXPORT void checkGridMatchesSurvey(const HorizonGrid& grid, const Survey& survey,
                                                 const std::string& what);

}  // namespace penumbra
