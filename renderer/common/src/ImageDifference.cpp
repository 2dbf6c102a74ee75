#include "penumbra/render/ImageDifference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace penumbra::render {

ChannelDifference compareImages(const std::vector<glm::vec4>& a, const std::vector<glm::vec4>& b,
                                double outlierThreshold) {
    if (a.size() != b.size()) throw std::invalid_argument("compareImages: sizes differ");
    ChannelDifference d;
    if (a.empty()) return d;
    std::size_t outliers = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        bool off = false;
        for (int c = 0; c < 4; ++c) {
            const double e = std::fabs(static_cast<double>(a[i][c]) - b[i][c]);
            d.max[c] = std::max(d.max[c], e);
            d.mean[c] += e;
            off = off || e > outlierThreshold;
        }
        outliers += off;
    }
    d.outlierFraction = static_cast<double>(outliers) / static_cast<double>(a.size());
    for (double& m : d.mean) m /= static_cast<double>(a.size());
    return d;
}

bool withinParityTolerance(const ChannelDifference& d) {
    const double largest = std::max({d.max[0], d.max[1], d.max[2], d.max[3]});
    return largest <= kParityMaxDifference &&
           (d.mean[0] + d.mean[1] + d.mean[2]) / 3.0 <= kParityMeanDifference;
}

}  // namespace penumbra::render
