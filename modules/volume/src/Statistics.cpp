#include "penumbra/volume/Statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "penumbra/core/Error.h"
#include "penumbra/core/Parallel.h"

namespace penumbra {

double VolumeStatistics::binWidth() const {
    return histogram.empty() ? 0.0 : (max - min) / static_cast<double>(histogram.size());
}

double VolumeStatistics::percentile(double p) const {
    if (count == 0 || histogram.empty()) return 0.0;
    p = std::clamp(p, 0.0, 100.0);
    if (max <= min) return min;
    const double rank = p / 100.0 * static_cast<double>(count - 1);
    if (rank <= 0.0) return min;
    if (rank >= static_cast<double>(count - 1)) return max;
    // Values inside a bin are taken as evenly spread: the k-th of n values in bin b sits at
    // lo + (k + 0.5)/n · width. The error is then below one bin width.
    const double width = binWidth();
    double before = 0.0;
    for (std::size_t b = 0; b < histogram.size(); ++b) {
        const auto n = static_cast<double>(histogram[b]);
        if (n > 0.0 && rank < before + n) {
            const double lo = min + width * static_cast<double>(b);
            return lo + (rank - before + 0.5) / n * width;
        }
        before += n;
    }
    return max;
}

std::vector<double> VolumeStatistics::rebinned(int bins, double lo, double hi) const {
    std::vector<double> out(static_cast<std::size_t>(std::max(bins, 1)), 0.0);
    if (histogram.empty() || hi <= lo) return out;
    const double width = binWidth();
    for (std::size_t b = 0; b < histogram.size(); ++b) {
        const double centre = min + width * (static_cast<double>(b) + 0.5);
        const double t = (centre - lo) / (hi - lo);
        if (t < 0.0 || t >= 1.0) continue;
        out[static_cast<std::size_t>(t * static_cast<double>(out.size()))] +=
            static_cast<double>(histogram[b]);
    }
    return out;
}

namespace {

template <typename T>
void rangeAndMoments(const T* data, int64_t n, const std::array<float, 256>* table, double& lo,
                     double& hi, double& sum, double& sumSquares) {
    double localLo = std::numeric_limits<double>::infinity();
    double localHi = -localLo;
    double s = 0.0, s2 = 0.0;
    for (int64_t i = 0; i < n; ++i) {
        double v;
        if constexpr (std::is_same_v<T, uint8_t>)
            v = (*table)[data[i]];
        else
            v = data[i];
        if (!std::isfinite(v)) continue;
        localLo = std::min(localLo, v);
        localHi = std::max(localHi, v);
        s += v;
        s2 += v * v;
    }
    lo = localLo;
    hi = localHi;
    sum = s;
    sumSquares = s2;
}

}  // namespace

VolumeStatistics computeStatistics(const Volume& volume, int bins) {
    if (volume.empty()) throw Error("cannot compute statistics of an empty volume");
    bins = std::max(bins, 1);
    VolumeStatistics stats;
    const int64_t total = volume.shape().voxelCount();
    const auto table = volume.codeAmplitudes();
    // Chunks of whole traces, one partial result per chunk, merged in order (deterministic).
    const int64_t chunkCount = std::min<int64_t>(256, volume.shape().traceCount());
    const int64_t perTrace = volume.shape().samples;
    const int64_t traces = volume.shape().traceCount();
    struct Partial {
        double lo, hi, sum, sumSquares;
    };
    std::vector<Partial> partial(static_cast<std::size_t>(chunkCount));
    auto chunkBegin = [&](int64_t c) { return traces * c / chunkCount * perTrace; };
    parallelFor(0, chunkCount, [&](int64_t c) {
        const int64_t begin = chunkBegin(c), end = chunkBegin(c + 1);
        Partial& p = partial[static_cast<std::size_t>(c)];
        if (volume.type() == VoxelType::Float32)
            rangeAndMoments(volume.f32() + begin, end - begin, &table, p.lo, p.hi, p.sum,
                            p.sumSquares);
        else
            rangeAndMoments(volume.u8() + begin, end - begin, &table, p.lo, p.hi, p.sum,
                            p.sumSquares);
    });
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0.0, sumSquares = 0.0;
    for (const Partial& p : partial) {
        lo = std::min(lo, p.lo);
        hi = std::max(hi, p.hi);
        sum += p.sum;
        sumSquares += p.sumSquares;
    }
    if (!std::isfinite(lo)) lo = hi = 0.0;
    stats.min = lo;
    stats.max = hi;

    std::vector<std::vector<uint64_t>> partialHistograms(
        static_cast<std::size_t>(chunkCount),
        std::vector<uint64_t>(static_cast<std::size_t>(bins), 0));
    const double scale = hi > lo ? static_cast<double>(bins) / (hi - lo) : 0.0;
    parallelFor(0, chunkCount, [&](int64_t c) {
        auto& h = partialHistograms[static_cast<std::size_t>(c)];
        const int64_t begin = chunkBegin(c), end = chunkBegin(c + 1);
        for (int64_t i = begin; i < end; ++i) {
            const double v =
                volume.type() == VoxelType::Float32 ? volume.f32()[i] : table[volume.u8()[i]];
            if (!std::isfinite(v)) continue;
            const auto b = std::min<int64_t>(static_cast<int64_t>((v - lo) * scale), bins - 1);
            ++h[static_cast<std::size_t>(b)];
        }
    });
    stats.histogram.assign(static_cast<std::size_t>(bins), 0);
    for (const auto& h : partialHistograms)
        for (std::size_t b = 0; b < h.size(); ++b) stats.histogram[b] += h[b];
    for (uint64_t n : stats.histogram) stats.count += n;
    (void)total;
    if (stats.count > 0) {
        stats.mean = sum / static_cast<double>(stats.count);
        stats.rms = std::sqrt(sumSquares / static_cast<double>(stats.count));
    }
    return stats;
}

StatisticsBuilder::StatisticsBuilder(int bins) {
    stats_.histogram.assign(static_cast<std::size_t>(std::max(bins, 1)), 0);
    stats_.min = std::numeric_limits<double>::infinity();
    stats_.max = -stats_.min;
}

void StatisticsBuilder::addToRange(std::span<const float> values) {
    if (histogramStarted_) throw Error("statistics: a value was added to the range too late");
    for (const float value : values) {
        const double v = value;
        if (!std::isfinite(v)) continue;
        stats_.min = std::min(stats_.min, v);
        stats_.max = std::max(stats_.max, v);
        sum_ += v;
        sumSquares_ += v * v;
    }
}

void StatisticsBuilder::startHistogram() {
    if (!std::isfinite(stats_.min)) stats_.min = stats_.max = 0.0;
    const double bins = static_cast<double>(stats_.histogram.size());
    scale_ = stats_.max > stats_.min ? bins / (stats_.max - stats_.min) : 0.0;
    histogramStarted_ = true;
}

void StatisticsBuilder::addToHistogram(std::span<const float> values) {
    if (!histogramStarted_) throw Error("statistics: the histogram was not started");
    const auto last = static_cast<int64_t>(stats_.histogram.size()) - 1;
    for (const float value : values) {
        const double v = value;
        if (!std::isfinite(v)) continue;
        const auto b = std::min<int64_t>(static_cast<int64_t>((v - stats_.min) * scale_), last);
        ++stats_.histogram[static_cast<std::size_t>(b)];
        ++stats_.count;
    }
}

VolumeStatistics StatisticsBuilder::result() const {
    VolumeStatistics out = stats_;
    if (!histogramStarted_) throw Error("statistics: the histogram was not started");
    if (out.count > 0) {
        out.mean = sum_ / static_cast<double>(out.count);
        out.rms = std::sqrt(sumSquares_ / static_cast<double>(out.count));
    }
    return out;
}

double exactPercentile(std::span<const float> values, double p) {
    if (values.empty()) return 0.0;
    std::vector<float> sorted(values.begin(), values.end());
    std::sort(sorted.begin(), sorted.end());
    const double rank = std::clamp(p, 0.0, 100.0) / 100.0 * static_cast<double>(sorted.size() - 1);
    const auto below = static_cast<std::size_t>(std::floor(rank));
    const std::size_t above = std::min(below + 1, sorted.size() - 1);
    const double t = rank - static_cast<double>(below);
    return sorted[below] + t * (static_cast<double>(sorted[above]) - sorted[below]);
}

std::pair<double, double> quantizeRange(const VolumeStatistics& stats,
                                        const QuantizeOptions& options) {
    double lo = 0.0, hi = 0.0;
    switch (options.clip) {
        case QuantizeOptions::Clip::Percentile:
            lo = stats.percentile(options.percentile);
            hi = stats.percentile(100.0 - options.percentile);
            break;
        case QuantizeOptions::Clip::SymmetricPercentile: {
            const double c = std::max(std::abs(stats.percentile(options.percentile)),
                                      std::abs(stats.percentile(100.0 - options.percentile)));
            lo = -c;
            hi = c;
            break;
        }
        case QuantizeOptions::Clip::SymmetricValue:
            lo = -std::abs(options.value);
            hi = std::abs(options.value);
            break;
    }
    if (!(hi > lo)) {  // constant data: any non-empty range keeps the mapping invertible
        const double centre = 0.5 * (lo + hi);
        lo = centre - 0.5;
        hi = centre + 0.5;
    }
    return {lo, hi};
}

Volume quantizeToUInt8(const Volume& volume, const VolumeStatistics& stats,
                       const QuantizeOptions& options) {
    if (volume.type() != VoxelType::Float32) throw Error("only float32 volumes can be quantised");
    const auto range = quantizeRange(stats, options);
    const double lo = range.first, hi = range.second;  // (named: lambdas below capture them)
    Volume out =
        Volume::allocate(volume.shape(), VoxelType::UInt8, ValueMapping{lo, (hi - lo) / 255.0});
    const float* in = volume.f32();
    uint8_t* codes = out.mutableU8();
    const double toCode = 255.0 / (hi - lo);
    const int64_t traces = volume.shape().traceCount();
    const int64_t samples = volume.shape().samples;
    parallelFor(0, traces, [&](int64_t t) {
        for (int64_t i = t * samples; i < (t + 1) * samples; ++i)
            codes[i] = quantizedCode(in[i], lo, toCode);
    });
    return out;
}

Volume quantizeToUInt8(const Volume& volume, const QuantizeOptions& options) {
    return quantizeToUInt8(volume, computeStatistics(volume), options);
}

}  // namespace penumbra
