#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "penumbra/ui/SurveySession.h"

namespace penumbra::ui {

// The values along a slice axis of the survey: line numbers (inline, crossline) or the samples'
// Z, first + index · step for count indices.
struct AxisValues {
    double first, step;
    int count;
    // As whole numbers, for the go-to boxes.
    int numberAt(int index) const { return static_cast<int>(std::lround(first + index * step)); }
    int indexOf(int number) const { return static_cast<int>(std::lround((number - first) / step)); }
};

inline AxisValues axisValues(const Survey& s, SliceAxis axis) {
    switch (axis) {
        case SliceAxis::Inline:
            return {double(s.inlines.first), double(s.inlines.step), s.inlines.count()};
        case SliceAxis::Crossline:
            return {double(s.crosslines.first), double(s.crosslines.step), s.crosslines.count()};
        case SliceAxis::Time:
            break;
    }
    return {s.z.start, s.z.step, s.z.count};
}

// The step of an axis's labels: the smallest 1, 2 or 5 × 10^k of at least `least`.
inline double niceStep(double least) {
    if (!(least > 0.0) || !std::isfinite(least)) return 1.0;
    const double magnitude = std::pow(10.0, std::floor(std::log10(least)));
    const double ratio = least / magnitude;  // in [1, 10)
    return (ratio <= 1.0 + 1e-9   ? 1
            : ratio <= 2.0 + 1e-9 ? 2
            : ratio <= 5.0 + 1e-9 ? 5
                                  : 10) *
           magnitude;
}

// The labelled values of an axis that runs over `count` values first + i · step (line numbers,
// or the Z of samples), so that labels `spacing` apart fit into `pixels`: every value is one of
// the axis's own (a line that exists, a sample's Z), at a round multiple of a nice step where
// the axis has such values, else at the same distance from its first.
inline std::vector<double> axisTicks(double first, double step, int count, double pixels,
                                     double spacing) {
    std::vector<double> ticks;
    if (count <= 0 || !(pixels > 0.0) || step == 0.0) return ticks;
    const double span = std::abs(step) * std::max(1, count - 1);
    const int most = std::max(1, static_cast<int>(pixels / std::max(spacing, 1.0)));
    // A multiple of the axis's own step, so that every tick is one of its values.
    const double units = niceStep(span / std::abs(step) / most);
    const double tickStep = std::abs(step) * std::max(1.0, std::round(units));
    const double lo = std::min(first, first + step * (count - 1));
    const double hi = std::max(first, first + step * (count - 1));
    auto onAxis = [&](double v) {
        const double k = (v - first) / step;
        return std::abs(k - std::round(k)) < 1e-6;
    };
    double start = std::ceil(lo / tickStep - 1e-9) * tickStep;
    if (!onAxis(start)) start = lo;  // no round multiple is a value here: count from the first
    for (double v = start; v <= hi + 1e-9 * tickStep; v += tickStep)
        if (onAxis(v)) ticks.push_back(v);
    // The axis's ends too, where they clear the other labels: a short axis (a fixed scale, a
    // small survey) otherwise labelled a single round value.
    const double perValue = pixels / std::max(span, 1e-12);
    for (const double end : {lo, hi}) {
        bool clear = true;
        for (double v : ticks) clear = clear && std::abs(v - end) * perValue >= spacing;
        if (clear) ticks.push_back(end);
    }
    std::sort(ticks.begin(), ticks.end());
    return ticks;
}

}  // namespace penumbra::ui
