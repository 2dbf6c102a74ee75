#include "penumbra/horizons/Horizon.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "penumbra/core/Error.h"

namespace penumbra {

const char* toString(HorizonEvent event) {
    switch (event) {
        case HorizonEvent::Peak:
            return "peak";
        case HorizonEvent::Trough:
            return "trough";
        case HorizonEvent::ZeroCrossingUp:
            return "zc+";
        case HorizonEvent::ZeroCrossingDown:
            return "zc-";
    }
    return "peak";
}

HorizonEvent parseHorizonEvent(const std::string& text) {
    std::string t = text;
    std::transform(t.begin(), t.end(), t.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (t == "peak" || t == "max" || t == "maximum") return HorizonEvent::Peak;
    if (t == "trough" || t == "min" || t == "minimum") return HorizonEvent::Trough;
    if (t == "zc+" || t == "zero-crossing-up" || t == "zero crossing +" || t == "zc-up")
        return HorizonEvent::ZeroCrossingUp;
    if (t == "zc-" || t == "zero-crossing-down" || t == "zero crossing -" || t == "zc-down")
        return HorizonEvent::ZeroCrossingDown;
    throw Error("unknown horizon event '" + text + "' (expected peak, trough, zc+ or zc-)");
}

int64_t HorizonGrid::count(HorizonCell how) const {
    return static_cast<int64_t>(std::count(cells.begin(), cells.end(), how));
}

bool HorizonGrid::operator==(const HorizonGrid& other) const {
    if (inlines != other.inlines || crosslines != other.crosslines || cells != other.cells)
        return false;
    if (z.size() != other.z.size()) return false;
    for (std::size_t i = 0; i < z.size(); ++i) {
        const bool aNan = std::isnan(z[i]), bNan = std::isnan(other.z[i]);
        if (aNan != bNan || (!aNan && z[i] != other.z[i])) return false;
    }
    return true;
}

Horizon makeHorizon(const Survey& survey, std::string name, HorizonEvent event) {
    Horizon h;
    h.name = std::move(name);
    h.event = event;
    h.grid = HorizonGrid(survey.inlines.count(), survey.crosslines.count());
    return h;
}

Rgb8 horizonPalette(int n) {
    // Colour-blind-friendly (Okabe–Ito), bright enough to read over grey and red–blue seismic.
    static const Rgb8 palette[] = {{240, 228, 66},  {0, 158, 115}, {230, 159, 0}, {86, 180, 233},
                                   {204, 121, 167}, {213, 94, 0},  {0, 114, 178}, {255, 255, 255}};
    const int count = static_cast<int>(std::size(palette));
    return palette[((n % count) + count) % count];
}

void checkGridMatchesSurvey(const HorizonGrid& grid, const Survey& survey,
                            const std::string& what) {
    const int64_t il = survey.inlines.count(), xl = survey.crosslines.count();
    if (grid.inlines != il || grid.crosslines != xl)
        throw Error(what, "horizon grid is " + std::to_string(grid.inlines) + " × " +
                              std::to_string(grid.crosslines) + " traces but the survey has " +
                              std::to_string(il) + " × " + std::to_string(xl));
    if (grid.z.size() != static_cast<std::size_t>(il * xl) || grid.cells.size() != grid.z.size())
        throw Error(what, "horizon grid arrays do not match its size");
}

}  // namespace penumbra
