#pragma once

#include "penumbra/data/Export.h"

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "penumbra/tf/TransferFunction.h"

namespace penumbra {

// The colour maps of the inline, crossline and time-slice views and of the 3D slice planes: the
// standard seismic amplitude maps, each from its most negative (t = 0) through zero (t = 0.5) to
// its most positive amplitude (t = 1). Polarity reversal is a display setting, not a map.
enum class SeismicColormap {
    RedWhiteBlue,   // negative blue, positive red (the workspace's default)
    Grey,           // negative black, positive white
    CoolWarm,       // Moreland's perceptually uniform diverging map (ParaView's "Cool to Warm")
    Seismic,        // dark blue, blue, white, red, dark red (matplotlib's "seismic")
    RedWhiteBlack,  // troughs red, peaks black, as for wiggle-trace plots on paper
    PurpleOrange,   // ColorBrewer PuOr: diverging and safe for red-green colour blindness
};

PENUMBRA_DATA_EXPORT std::span<const SeismicColormap> allColormaps();
// The key written in projects ("red-white-blue") and the name shown ("Red–white–blue").
PENUMBRA_DATA_EXPORT const char* colormapKey(SeismicColormap map);
PENUMBRA_DATA_EXPORT const char* colormapTitle(SeismicColormap map);
PENUMBRA_DATA_EXPORT std::optional<SeismicColormap> colormapFromKey(std::string_view key);

// The map's control points (position in [0, 1], sRGB in [0, 1]), linear between them.
PENUMBRA_DATA_EXPORT const std::vector<ColorPoint>& colormapPoints(SeismicColormap map);
// The colour at t in [0, 1] (clamped), 8-bit sRGB.
PENUMBRA_DATA_EXPORT std::array<uint8_t, 3> colormapColour(SeismicColormap map, double t);

}  // namespace penumbra
