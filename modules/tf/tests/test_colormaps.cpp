#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "penumbra/tf/Colormaps.h"

using namespace penumbra;

namespace {

// CIE L* of an 8-bit sRGB colour (D65), for the perceptual checks.
double lightness(std::array<uint8_t, 3> c) {
    auto linear = [](uint8_t v) {
        const double s = v / 255.0;
        return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
    };
    const double y = 0.2126 * linear(c[0]) + 0.7152 * linear(c[1]) + 0.0722 * linear(c[2]);
    return y > 0.008856 ? 116.0 * std::cbrt(y) - 16.0 : 903.3 * y;
}

}  // namespace

TEST(Colormaps, SixStandardMapsWithKeysThatRoundTrip) {
    ASSERT_GE(allColormaps().size(), 6u);
    std::set<std::string> keys, titles;
    for (SeismicColormap map : allColormaps()) {
        keys.insert(colormapKey(map));
        titles.insert(colormapTitle(map));
        EXPECT_EQ(colormapFromKey(colormapKey(map)), map) << colormapKey(map);
    }
    EXPECT_EQ(keys.size(), allColormaps().size());
    EXPECT_EQ(titles.size(), allColormaps().size());
    EXPECT_FALSE(colormapFromKey("Red-White-Blue").has_value());  // keys are exact
    EXPECT_FALSE(colormapFromKey("").has_value());
}

TEST(Colormaps, EndsAreTheControlPointsAndOutsideIsClamped) {
    for (SeismicColormap map : allColormaps()) {
        const auto& points = colormapPoints(map);
        const auto first = colormapColour(map, 0.0), last = colormapColour(map, 1.0);
        EXPECT_EQ(first[0], std::lround(points.front().r * 255.0)) << colormapKey(map);
        EXPECT_EQ(last[2], std::lround(points.back().b * 255.0)) << colormapKey(map);
        EXPECT_EQ(colormapColour(map, -3.0), first);
        EXPECT_EQ(colormapColour(map, 7.0), last);
        // NaN (a dead trace) gets the zero-amplitude colour.
        EXPECT_EQ(colormapColour(map, std::numeric_limits<double>::quiet_NaN()),
                  colormapColour(map, 0.5));
    }
}

TEST(Colormaps, DivergingMapsAreNeutralAtZeroAndSymmetricInLightness) {
    for (SeismicColormap map : allColormaps()) {
        if (map == SeismicColormap::Grey) continue;
        const auto zero = colormapColour(map, 0.5);
        // Zero amplitude is near-white or light grey: within 10 of neutral, light.
        EXPECT_LE(std::abs(zero[0] - zero[2]), 10) << colormapKey(map);
        EXPECT_GE(lightness(zero), 85.0) << colormapKey(map);
        // In the default and the perceptual map, negative and positive of equal size are about
        // equally light (the eye reads no polarity bias): within 8 L*. The traditional maps
        // (pure blue against pure red, black peaks, ColorBrewer's) are not, by their design.
        if (map != SeismicColormap::RedWhiteBlue && map != SeismicColormap::CoolWarm) continue;
        for (double t : {0.1, 0.25, 0.4})
            EXPECT_NEAR(lightness(colormapColour(map, t)), lightness(colormapColour(map, 1 - t)),
                        8.0)
                << colormapKey(map) << " at " << t;
    }
}

TEST(Colormaps, CoolWarmLightnessFallsSteadilyFromTheMiddle) {
    // Moreland's design: L* decreases monotonically from the middle to either end.
    double previousLow = 101, previousHigh = 101;
    for (int i = 0; i <= 50; ++i) {
        const double d = i / 100.0;
        const double low = lightness(colormapColour(SeismicColormap::CoolWarm, 0.5 - d));
        const double high = lightness(colormapColour(SeismicColormap::CoolWarm, 0.5 + d));
        EXPECT_LE(low, previousLow + 0.6) << d;  // 8-bit rounding: 0.6 L* of slack
        EXPECT_LE(high, previousHigh + 0.6) << d;
        previousLow = low, previousHigh = high;
    }
    EXPECT_LT(previousLow, 55.0);
    EXPECT_LT(previousHigh, 55.0);
}
