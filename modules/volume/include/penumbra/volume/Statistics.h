#pragma once

#include "penumbra/data/Export.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "penumbra/volume/Volume.h"

namespace penumbra {

// Amplitude statistics of a volume. Percentiles come from a fine histogram (default 4096 bins), so
// their error is at most one bin width, (max − min) / bins; that keeps them exact enough for
// display clipping while costing one pass over the data.
struct PENUMBRA_DATA_EXPORT VolumeStatistics {
    double min = 0.0;
    double max = 0.0;
    double mean = 0.0;
    double rms = 0.0;
    uint64_t count = 0;
    std::vector<uint64_t> histogram;  // equal bins over [min, max]

    double binWidth() const;
    // Percentile p in [0, 100], with the same convention as numpy's default ("linear"):
    // rank p/100 · (count − 1) between sorted values.
    double percentile(double p) const;
    // Histogram over [lo, hi] re-binned to `bins` bins (for the TF editor's backdrop).
    std::vector<double> rebinned(int bins, double lo, double hi) const;
};

PENUMBRA_DATA_EXPORT VolumeStatistics computeStatistics(const Volume& volume, int bins = 4096);

// The same statistics, gathered from a volume that arrives in pieces (an import that never holds
// the whole cube): every value once through addToRange(), then every value once more through
// addToHistogram(). min, max, count and the histogram equal computeStatistics()'s exactly; mean
// and rms differ only by the order of the sums (relative 1e-12 for 1e9 values).
class PENUMBRA_DATA_EXPORT StatisticsBuilder {
  public:
    explicit StatisticsBuilder(int bins = 4096);
    void addToRange(std::span<const float> values);
    // Ends the first pass: the histogram's bins span the range found.
    void startHistogram();
    void addToHistogram(std::span<const float> values);
    VolumeStatistics result() const;

  private:
    VolumeStatistics stats_;
    double sum_ = 0.0, sumSquares_ = 0.0, scale_ = 0.0;
    bool histogramStarted_ = false;
};

// Exact percentile of a small set of values (sorts a copy); the reference for tests.
PENUMBRA_DATA_EXPORT double exactPercentile(std::span<const float> values, double p);

// How float32 amplitudes are clipped before quantisation to uint8.
struct PENUMBRA_DATA_EXPORT QuantizeOptions {
    enum class Clip {
        Percentile,           // [P(p), P(100 − p)]
        SymmetricPercentile,  // ±max(|P(p)|, |P(100 − p)|): zero stays at the middle code
        SymmetricValue,       // ±value
    };
    Clip clip = Clip::SymmetricPercentile;
    double percentile = 0.5;  // for the percentile modes, in percent
    double value = 1.0;       // for SymmetricValue
};

// The amplitude range [lo, hi] the options select on these statistics.
PENUMBRA_DATA_EXPORT std::pair<double, double> quantizeRange(const VolumeStatistics& stats,
                                                             const QuantizeOptions& options);

// One amplitude's uint8 code for the range [lo, hi], toCode = 255 / (hi − lo); NaN and infinity
// map to the middle code.
inline uint8_t quantizedCode(double value, double lo, double toCode) {
    const double code = std::isfinite(value) ? std::round((value - lo) * toCode) : 127.0;
    return static_cast<uint8_t>(std::clamp(code, 0.0, 255.0));
}

// float32 → uint8: code = round((v − lo) / (hi − lo) · 255), clipped to [0, 255]. The returned
// volume's mapping() turns codes back into amplitudes (offset lo, scale (hi − lo)/255).
PENUMBRA_DATA_EXPORT Volume quantizeToUInt8(const Volume& volume, const VolumeStatistics& stats,
                                            const QuantizeOptions& options);
PENUMBRA_DATA_EXPORT Volume quantizeToUInt8(const Volume& volume, const QuantizeOptions& options);

}  // namespace penumbra
