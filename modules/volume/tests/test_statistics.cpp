#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "penumbra/volume/Statistics.h"

using namespace penumbra;

namespace {

Volume makeRandomVolume(VolumeShape shape, unsigned seed) {
    Volume v = Volume::allocate(shape, VoxelType::Float32);
    std::mt19937 rng(seed);
    std::normal_distribution<float> gauss(0.5f, 2.0f);
    for (int64_t i = 0; i < shape.voxelCount(); ++i) v.mutableF32()[i] = gauss(rng);
    return v;
}

}  // namespace

TEST(Statistics, MinMaxMeanRmsOfKnownValues) {
    Volume v = Volume::allocate({1, 2, 2}, VoxelType::Float32);
    const float values[] = {-2.0f, 1.0f, 3.0f, 6.0f};
    std::copy(std::begin(values), std::end(values), v.mutableF32());
    const VolumeStatistics s = computeStatistics(v, 8);
    EXPECT_DOUBLE_EQ(s.min, -2.0);
    EXPECT_DOUBLE_EQ(s.max, 6.0);
    EXPECT_DOUBLE_EQ(s.mean, 2.0);
    EXPECT_DOUBLE_EQ(s.rms, std::sqrt((4.0 + 1.0 + 9.0 + 36.0) / 4.0));
    EXPECT_EQ(s.count, 4u);
    // 8 bins of width 1 over [-2, 6]: -2 → bin 0, 1 → bin 3, 3 → bin 5, 6 → last bin.
    ASSERT_EQ(s.histogram.size(), 8u);
    EXPECT_EQ(s.histogram[0], 1u);
    EXPECT_EQ(s.histogram[3], 1u);
    EXPECT_EQ(s.histogram[5], 1u);
    EXPECT_EQ(s.histogram[7], 1u);
}

TEST(Statistics, HistogramPercentilesWithinOneBinOfExact) {
    Volume v = makeRandomVolume({16, 16, 64}, 7);
    const VolumeStatistics s = computeStatistics(v, 4096);
    std::span<const float> all(v.f32(), static_cast<std::size_t>(v.shape().voxelCount()));
    for (double p : {0.5, 5.0, 25.0, 50.0, 75.0, 95.0, 99.5}) {
        EXPECT_NEAR(s.percentile(p), exactPercentile(all, p), s.binWidth()) << "p = " << p;
    }
    EXPECT_DOUBLE_EQ(s.percentile(0.0), s.min);
    EXPECT_DOUBLE_EQ(s.percentile(100.0), s.max);
}

TEST(Statistics, ExactPercentileInterpolatesLikeNumpy) {
    const float values[] = {4.0f, 1.0f, 3.0f, 2.0f};
    EXPECT_DOUBLE_EQ(exactPercentile(values, 50.0), 2.5);
    EXPECT_DOUBLE_EQ(exactPercentile(values, 25.0), 1.75);
    EXPECT_DOUBLE_EQ(exactPercentile(values, 100.0), 4.0);
}

TEST(Quantize, SymmetricValueMapsZeroToMiddleAndClips) {
    Volume v = Volume::allocate({1, 1, 5}, VoxelType::Float32);
    const float values[] = {-10.0f, -1.0f, 0.0f, 1.0f, 10.0f};
    std::copy(std::begin(values), std::end(values), v.mutableF32());
    QuantizeOptions options;
    options.clip = QuantizeOptions::Clip::SymmetricValue;
    options.value = 1.0;
    Volume q = quantizeToUInt8(v, options);
    ASSERT_EQ(q.type(), VoxelType::UInt8);
    EXPECT_EQ(q.u8()[0], 0);  // clipped
    EXPECT_EQ(q.u8()[1], 0);
    EXPECT_EQ(q.u8()[2], 128);  // round(127.5)
    EXPECT_EQ(q.u8()[3], 255);
    EXPECT_EQ(q.u8()[4], 255);  // clipped
    EXPECT_NEAR(q.amplitude(0, 0, 2), 0.0f, 1.0 / 255.0 + 1e-6);
    EXPECT_NEAR(q.amplitude(0, 0, 3), 1.0f, 1e-6);
}

TEST(Quantize, PercentileClipRoundTripsWithinHalfAStep) {
    Volume v = makeRandomVolume({8, 8, 32}, 3);
    const VolumeStatistics s = computeStatistics(v);
    QuantizeOptions options;
    options.clip = QuantizeOptions::Clip::Percentile;
    options.percentile = 1.0;
    Volume q = quantizeToUInt8(v, s, options);
    const auto [lo, hi] = quantizeRange(s, options);
    const double step = (hi - lo) / 255.0;
    int64_t inside = 0;
    for (int64_t i = 0; i < v.shape().voxelCount(); ++i) {
        const double original = v.f32()[i];
        const double restored = q.mapping().offset + q.mapping().scale * q.u8()[i];
        if (original >= lo && original <= hi) {
            ++inside;
            ASSERT_LE(std::abs(original - restored), 0.5 * step + 1e-9);
        } else {
            ASSERT_NEAR(restored, original < lo ? lo : hi, 1e-9);
        }
    }
    // About 98 % of the values lie between the 1st and 99th percentiles.
    EXPECT_NEAR(static_cast<double>(inside) / v.shape().voxelCount(), 0.98, 0.01);
}
