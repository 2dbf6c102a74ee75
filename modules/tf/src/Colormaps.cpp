#include "penumbra/tf/Colormaps.h"

#include <algorithm>
#include <cmath>

namespace penumbra {
namespace {

ColorPoint rgb255(double position, int r, int g, int b) {
    return {position, r / 255.0f, g / 255.0f, b / 255.0f};
}

struct Entry {
    SeismicColormap map;
    const char* key;
    const char* title;
    std::vector<ColorPoint> points;
};

const std::vector<Entry>& entries() {
    static const std::vector<Entry> all = {
        {SeismicColormap::RedWhiteBlue,
         "red-white-blue",
         "Red–white–blue",
         {{0.0, 0.05f, 0.10f, 0.55f},
          {0.25, 0.25f, 0.45f, 0.90f},
          {0.5, 1.0f, 1.0f, 1.0f},
          {0.75, 0.90f, 0.30f, 0.20f},
          {1.0, 0.55f, 0.0f, 0.0f}}},
        {SeismicColormap::Grey, "grey", "Grey", {{0.0, 0, 0, 0}, {1.0, 1, 1, 1}}},
        // Moreland, "Diverging Color Maps for Scientific Visualization" (2009), table 1.
        {SeismicColormap::CoolWarm,
         "cool-warm",
         "Cool–warm (perceptual)",
         {rgb255(0.0, 59, 76, 192), rgb255(0.125, 98, 130, 234), rgb255(0.25, 141, 176, 254),
          rgb255(0.375, 184, 208, 249), rgb255(0.5, 221, 221, 221), rgb255(0.625, 245, 196, 173),
          rgb255(0.75, 244, 154, 123), rgb255(0.875, 222, 96, 77), rgb255(1.0, 180, 4, 38)}},
        {SeismicColormap::Seismic,
         "seismic",
         "Seismic (dark ends)",
         {{0.0, 0.0f, 0.0f, 0.3f},
          {0.25, 0.0f, 0.0f, 1.0f},
          {0.5, 1.0f, 1.0f, 1.0f},
          {0.75, 1.0f, 0.0f, 0.0f},
          {1.0, 0.5f, 0.0f, 0.0f}}},
        {SeismicColormap::RedWhiteBlack,
         "red-white-black",
         "Red–white–black",
         {{0.0, 0.75f, 0.0f, 0.0f}, {0.5, 1.0f, 1.0f, 1.0f}, {1.0, 0.0f, 0.0f, 0.0f}}},
        // ColorBrewer PuOr, 9 classes, orange for negative.
        {SeismicColormap::PurpleOrange,
         "purple-orange",
         "Orange–white–purple",
         {rgb255(0.0, 179, 88, 6), rgb255(0.125, 224, 130, 20), rgb255(0.25, 253, 184, 99),
          rgb255(0.375, 254, 224, 182), rgb255(0.5, 247, 247, 247), rgb255(0.625, 216, 218, 235),
          rgb255(0.75, 178, 171, 210), rgb255(0.875, 128, 115, 172), rgb255(1.0, 84, 39, 136)}},
    };
    return all;
}

const Entry& entry(SeismicColormap map) {
    for (const Entry& e : entries())
        if (e.map == map) return e;
    return entries().front();
}

}  // namespace

std::span<const SeismicColormap> allColormaps() {
    static const std::vector<SeismicColormap> maps = [] {
        std::vector<SeismicColormap> out;
        for (const Entry& e : entries()) out.push_back(e.map);
        return out;
    }();
    return maps;
}

const char* colormapKey(SeismicColormap map) {
    return entry(map).key;
}

const char* colormapTitle(SeismicColormap map) {
    return entry(map).title;
}

std::optional<SeismicColormap> colormapFromKey(std::string_view key) {
    for (const Entry& e : entries())
        if (key == e.key) return e.map;
    return std::nullopt;
}

const std::vector<ColorPoint>& colormapPoints(SeismicColormap map) {
    return entry(map).points;
}

std::array<uint8_t, 3> colormapColour(SeismicColormap map, double t) {
    const std::vector<ColorPoint>& p = entry(map).points;
    t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.5;
    std::size_t i = 1;
    while (i + 1 < p.size() && p[i].position < t) ++i;
    const ColorPoint& a = p[i - 1];
    const ColorPoint& b = p[std::min(i, p.size() - 1)];
    const double f = b.position > a.position ? (t - a.position) / (b.position - a.position) : 0.0;
    auto channel = [f](float x, float y) {
        return static_cast<uint8_t>(std::lround(255.0 * (x + (y - x) * std::clamp(f, 0.0, 1.0))));
    };
    return {channel(a.r, b.r), channel(a.g, b.g), channel(a.b, b.b)};
}

}  // namespace penumbra
