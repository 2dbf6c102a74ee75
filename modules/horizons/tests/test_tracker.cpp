// The tracker against hand-made traces (exact sub-sample refinement) and against the synthetic
// survey's true horizons: coverage per fault block, jumps across faults and RMS error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numbers>

#include "penumbra/core/Error.h"
#include "penumbra/horizons/Gridding.h"
#include "penumbra/horizons/Tracker.h"
#include "penumbra/synthetic/Synthetic.h"

namespace penumbra {
namespace {

Volume traceVolume(const std::vector<float>& trace, int64_t inlines = 1, int64_t crosslines = 1) {
    Volume v = Volume::allocate({inlines, crosslines, static_cast<int64_t>(trace.size())},
                                VoxelType::Float32);
    for (int64_t t = 0; t < inlines * crosslines; ++t)
        std::copy(trace.begin(), trace.end(),
                  v.mutableF32() + t * static_cast<int64_t>(trace.size()));
    return v;
}

TEST(SnapToEvent, ParabolicPeakIsExactOnAParabola) {
    // A parabola peaking at 10.3: the three-point fit recovers it exactly (to rounding).
    std::vector<float> trace(32);
    for (int k = 0; k < 32; ++k) trace[k] = static_cast<float>(100.0 - (k - 10.3) * (k - 10.3));
    const auto event = snapToEvent(traceVolume(trace), 0, 0, 12.0, HorizonEvent::Peak, 3);
    ASSERT_TRUE(event);
    EXPECT_NEAR(event->z, 10.3, 1e-5);
    EXPECT_NEAR(event->strength, 100.0, 1e-3);
}

TEST(SnapToEvent, TroughAndZeroCrossingsOnACosine) {
    // cos(2π (k − 10.3) / 20): peak at 10.3, zero crossings at 15.3 (+ → −) and 25.3 (− → +),
    // trough at 20.3. The parabola's bias on a 20-sample cosine is below 0.01 sample.
    std::vector<float> trace(40);
    for (int k = 0; k < 40; ++k)
        trace[k] = static_cast<float>(std::cos(2.0 * std::numbers::pi * (k - 10.3) / 20.0));
    const Volume v = traceVolume(trace);
    EXPECT_NEAR(snapToEvent(v, 0, 0, 11, HorizonEvent::Peak, 3)->z, 10.3, 0.01);
    EXPECT_NEAR(snapToEvent(v, 0, 0, 19, HorizonEvent::Trough, 3)->z, 20.3, 0.01);
    // Linear interpolation across a zero crossing of a sine-like slope: error below 0.01 too.
    EXPECT_NEAR(snapToEvent(v, 0, 0, 15, HorizonEvent::ZeroCrossingDown, 3)->z, 15.3, 0.01);
    EXPECT_NEAR(snapToEvent(v, 0, 0, 25, HorizonEvent::ZeroCrossingUp, 3)->z, 25.3, 0.01);
    // Nothing of the kind within ±2 samples of 15: no event.
    EXPECT_FALSE(snapToEvent(v, 0, 0, 15, HorizonEvent::Peak, 2));
    // The nearest of two peaks wins (10.3 and 30.3).
    EXPECT_NEAR(snapToEvent(v, 0, 0, 28, HorizonEvent::Peak, 5)->z, 30.3, 0.01);
}

TEST(SnapToEvent, RejectsEventsAtTheTraceEnds) {
    std::vector<float> trace(16);
    for (int k = 0; k < 16; ++k) trace[k] = static_cast<float>(16 - k);  // maximum at sample 0
    EXPECT_FALSE(snapToEvent(traceVolume(trace), 0, 0, 1.0, HorizonEvent::Peak, 3));
}

TEST(Tracker, FollowsADippingEventOnAPlaneAndStopsAtTheGridEdge) {
    // A Ricker-like pulse on a plane dipping 0.4 sample per crossline: every trace is tracked and
    // matches the plane to 0.05 sample.
    const int64_t ni = 20, nx = 30, ns = 64;
    Volume v = Volume::allocate({ni, nx, ns}, VoxelType::Float32);
    for (int64_t il = 0; il < ni; ++il)
        for (int64_t xl = 0; xl < nx; ++xl) {
            const double centre = 20.0 + 0.4 * xl + 0.1 * il;
            for (int64_t k = 0; k < ns; ++k) {
                const double a = (k - centre) / 2.5;
                v.mutableF32()[v.index(il, xl, k)] =
                    static_cast<float>((1.0 - 2.0 * a * a) * std::exp(-a * a));
            }
        }
    const TrackSeed seed{10, 15, 27.0};
    const TrackResult r = trackHorizon(v, std::span(&seed, 1), TrackerParams{});
    int64_t tracked = 0;
    double worst = 0.0;
    for (int64_t il = 0; il < ni; ++il)
        for (int64_t xl = 0; xl < nx; ++xl) {
            const float z = r.z[static_cast<std::size_t>(il * nx + xl)];
            if (std::isnan(z)) continue;
            ++tracked;
            worst = std::max(worst, std::abs(z - (20.0 + 0.4 * xl + 0.1 * il)));
        }
    EXPECT_EQ(tracked, ni * nx);
    EXPECT_LT(worst, 0.05);
    EXPECT_EQ(r.cells[static_cast<std::size_t>(10 * nx + 15)], HorizonCell::Seed);
}

TEST(Tracker, RejectsSeedsWithoutEventsAndBadParameters) {
    const Volume flat = Volume::allocate({4, 4, 32}, VoxelType::Float32);
    const TrackSeed seed{1, 1, 10.0};
    const TrackResult r = trackHorizon(flat, std::span(&seed, 1), TrackerParams{});
    EXPECT_EQ(r.seedsUsed, 0);
    ASSERT_EQ(r.rejectedSeeds.size(), 1u);
    TrackerParams bad;
    bad.searchWindow = 0;
    EXPECT_THROW(trackHorizon(flat, std::span(&seed, 1), bad), Error);
}

// One inline of 10 crosslines: the pulse of the plane test on crosslines 0–4, and on 5–9 either
// nothing, the same pulse 3× stronger, or a much narrower pulse of the same height.
Volume halfAndHalf(int variant) {
    const int64_t nx = 10, ns = 64;
    Volume v = Volume::allocate({1, nx, ns}, VoxelType::Float32);
    for (int64_t xl = 0; xl < nx; ++xl) {
        const bool right = xl >= 5;
        if (right && variant == 0) continue;
        const double width = right && variant == 2 ? 0.9 : 2.5;
        const double gain = right && variant == 1 ? 3.0 : 1.0;
        for (int64_t k = 0; k < ns; ++k) {
            const double a = (k - 20.0) / width;
            v.mutableF32()[v.index(0, xl, k)] =
                static_cast<float>(gain * (1.0 - 2.0 * a * a) * std::exp(-a * a));
        }
    }
    return v;
}

TEST(Tracker, SaysWhyTheGrowthStopped) {
    const TrackSeed seed{0, 2, 20.0};
    const TrackerParams params;  // minimum correlation 0.85, amplitude change 50 %
    // Only crossline 5 borders the tracked traces 0–4; it is turned down for a different reason
    // in each variant.
    const TrackResult none = trackHorizon(halfAndHalf(0), std::span(&seed, 1), params);
    EXPECT_EQ(std::count_if(none.z.begin(), none.z.end(), [](float z) { return !std::isnan(z); }),
              5);
    EXPECT_EQ(none.stop.noEvent, 1);
    EXPECT_EQ(none.stop.total(), 1);
    const TrackResult stronger = trackHorizon(halfAndHalf(1), std::span(&seed, 1), params);
    EXPECT_EQ(stronger.stop.amplitudeChange, 1);
    EXPECT_EQ(stronger.stop.total(), 1);
    const TrackResult narrow = trackHorizon(halfAndHalf(2), std::span(&seed, 1), params);
    EXPECT_EQ(narrow.stop.lowCorrelation, 1);
    EXPECT_EQ(narrow.stop.total(), 1);
    EXPECT_LT(narrow.stop.bestRejectedCorrelation, params.minCorrelation);
    EXPECT_GT(narrow.stop.bestRejectedCorrelation, -1.0);
    // A horizon that covers the survey has no reason to give.
    TrackerParams loose = params;
    loose.minCorrelation = -1.0;
    loose.maxAmplitudeChange = 10.0;
    EXPECT_EQ(trackHorizon(halfAndHalf(2), std::span(&seed, 1), loose).stop.total(), 0);
}

// --- Against the synthetic survey's truth --------------------------------------------------------

struct BlockScore {
    int64_t traces = 0, withinOne = 0, tracked = 0, jumps = 0;
    double sumSquares = 0.0;
};

struct Accuracy {
    std::map<int, BlockScore> blocks;  // fault block mask → score
    int64_t tracked = 0, jumps = 0;
    double rms = 0.0;
};

Accuracy score(const TrueHorizon& truth, const TrackResult& r) {
    Accuracy a;
    double sumSquares = 0.0;
    for (std::size_t t = 0; t < truth.depth.size(); ++t) {
        const bool hasTruth = std::isfinite(truth.depth[t]);
        const bool tracked = !std::isnan(r.z[t]);
        if (hasTruth) ++a.blocks[truth.block[t]].traces;
        if (!tracked) continue;
        ++a.tracked;
        const double error = hasTruth ? std::abs(double(r.z[t]) - truth.depth[t]) : 1e9;
        if (error > 3.0) {
            ++a.jumps;  // a different reflector, or a trace where this one is faulted out
            if (hasTruth) ++a.blocks[truth.block[t]].jumps;
            continue;
        }
        BlockScore& b = a.blocks[truth.block[t]];
        ++b.tracked;
        if (error <= 1.0) ++b.withinOne;
        b.sumSquares += error * error;
        sumSquares += error * error;
    }
    a.rms = std::sqrt(sumSquares / std::max<int64_t>(1, a.tracked - a.jumps));
    return a;
}

struct SurveyCase {
    const char* label;
    double snr;
    double minCoverage;  // per block, within ±1 sample
};

class TrackerAccuracy : public ::testing::TestWithParam<SurveyCase> {};

TEST_P(TrackerAccuracy, OneSeedPerFaultBlock) {
    const SurveyCase c = GetParam();
    SyntheticSpec spec;  // the demo survey: 256³, seed 1
    spec.shape = {256, 256, 256};
    spec.snr = c.snr;
    const SyntheticModel model(spec);
    Volume volume = Volume::allocate(spec.shape, VoxelType::Float32);
    model.fill(volume);
    const auto truths = model.trueHorizons();
    const TrackerParams params;  // the defaults the horizons dock starts with
    std::printf(
        "| survey | horizon | block | traces | tracked within ±1 | jumps | RMS (samples) |\n");
    for (const TrueHorizon& truth : truths) {
        const auto seeds = seedsPerFaultBlock(truth, spec.shape.crosslines, 2.0);
        ASSERT_GE(seeds.size(), 3u) << truth.name;
        const TrackResult r = trackHorizon(volume, seeds, params);
        EXPECT_EQ(r.seedsUsed, static_cast<int64_t>(seeds.size()));
        const Accuracy a = score(truth, r);
        for (const auto& [block, b] : a.blocks) {
            if (b.traces < 100) continue;
            const double coverage = double(b.withinOne) / double(b.traces);
            std::printf("| %s | %s | %d | %lld | %.2f %% | %lld | %.3f |\n", c.label,
                        truth.name.c_str(), block, static_cast<long long>(b.traces),
                        100.0 * coverage, static_cast<long long>(b.jumps),
                        std::sqrt(b.sumSquares / std::max<int64_t>(1, b.tracked)));
            EXPECT_GE(coverage, c.minCoverage)
                << c.label << " " << truth.name << " block " << block;
        }
        const double jumpFraction = double(a.jumps) / double(std::max<int64_t>(1, a.tracked));
        std::printf("| %s | %s | all | %lld tracked | | %.3f %% | %.3f |\n", c.label,
                    truth.name.c_str(), static_cast<long long>(a.tracked), 100.0 * jumpFraction,
                    a.rms);
        EXPECT_LT(jumpFraction, 0.005) << c.label << " " << truth.name;
        EXPECT_LT(a.rms, 0.5) << c.label << " " << truth.name;
    }
}

// The demo survey (SNR 8) must be tracked almost completely, the noisy one (SNR 2) nearly so; at
// SNR 1 the tracker may stop wherever it is unsure (no coverage bound), but must not jump.
INSTANTIATE_TEST_SUITE_P(Synthetic, TrackerAccuracy,
                         ::testing::Values(SurveyCase{"demo (SNR 8)", 8.0, 0.98},
                                           SurveyCase{"noisy (SNR 2)", 2.0, 0.97},
                                           SurveyCase{"very noisy (SNR 1)", 1.0, 0.0}),
                         [](const auto& info) {
                             return info.param.snr > 4     ? std::string("Demo")
                                    : info.param.snr > 1.5 ? std::string("Noisy")
                                                           : std::string("VeryNoisy");
                         });

TEST(Tracker, ResultDoesNotDependOnTheThreadCount) {
    SyntheticSpec spec;
    spec.shape = {96, 96, 96};
    spec.snr = 3.0;
    const SyntheticModel model(spec);
    Volume volume = Volume::allocate(spec.shape, VoxelType::Float32);
    model.fill(volume);
    const auto seeds = seedsPerFaultBlock(model.trueHorizons()[1], spec.shape.crosslines, 2.0);
    const TrackResult one = trackHorizon(volume, seeds, TrackerParams{}, {}, 1);
    const TrackResult two = trackHorizon(volume, seeds, TrackerParams{}, {}, 2);
    const TrackResult four = trackHorizon(volume, seeds, TrackerParams{}, {}, 4);
    ASSERT_EQ(one.z.size(), two.z.size());
    EXPECT_EQ(0, std::memcmp(one.z.data(), two.z.data(), one.z.size() * sizeof(float)));
    EXPECT_EQ(0, std::memcmp(one.z.data(), four.z.data(), one.z.size() * sizeof(float)));
    EXPECT_EQ(one.cells, two.cells);
}

TEST(Tracker, CancelsThroughProgress) {
    SyntheticSpec spec;
    spec.shape = {64, 64, 64};
    const SyntheticModel model(spec);
    Volume volume = Volume::allocate(spec.shape, VoxelType::Float32);
    model.fill(volume);
    const auto seeds = seedsPerFaultBlock(model.trueHorizons()[0], spec.shape.crosslines, 2.0);
    int calls = 0;
    EXPECT_THROW(trackHorizon(volume, seeds, TrackerParams{}, [&](double) { return ++calls < 5; }),
                 Cancelled);
    EXPECT_EQ(calls, 5);
}

TEST(Tracker, UInt8VolumeTracksLikeFloat) {
    // Quantisation to 8 bits moves events by a small fraction of a sample only: the uint8 horizon
    // covers what the float one covers and agrees with it to a tenth of a sample on 99 % of it.
    SyntheticSpec spec;
    spec.shape = {64, 64, 96};
    const SyntheticModel model(spec);
    Volume f = Volume::allocate(spec.shape, VoxelType::Float32);
    model.fill(f);
    const VolumeStatistics stats = computeStatistics(f);
    const Volume q = quantizeToUInt8(f, stats, QuantizeOptions{});
    const auto truth = model.trueHorizons()[1];
    const auto seeds = seedsPerFaultBlock(truth, spec.shape.crosslines, 2.0);
    const TrackResult fromFloat = trackHorizon(f, seeds, TrackerParams{});
    const TrackResult fromCodes = trackHorizon(q, seeds, TrackerParams{});
    int64_t both = 0, close = 0, onlyFloat = 0;
    for (std::size_t t = 0; t < fromFloat.z.size(); ++t) {
        const bool a = !std::isnan(fromFloat.z[t]), b = !std::isnan(fromCodes.z[t]);
        if (a && !b) ++onlyFloat;
        if (!(a && b)) continue;
        ++both;
        if (std::abs(fromFloat.z[t] - fromCodes.z[t]) <= 0.1f) ++close;
    }
    EXPECT_LT(onlyFloat, 64 * 64 / 100);
    EXPECT_GE(close, both * 99 / 100);
    const Accuracy a = score(truth, fromCodes);
    EXPECT_LT(a.rms, 0.3);
    EXPECT_LT(double(a.jumps) / double(a.tracked), 0.005);
}

// --- Gridding ------------------------------------------------------------------------------------

TEST(Gridding, FillsHolesWithinReachAndMarksThem) {
    // A plane z = 2 il + 3 xl with a 3 × 3 hole and a far-away undefined strip.
    HorizonGrid g(40, 40);
    for (int64_t il = 0; il < 40; ++il)
        for (int64_t xl = 0; xl < 30; ++xl)
            g.set(il, xl, float(2 * il + 3 * xl), HorizonCell::Tracked);
    for (int64_t il = 10; il < 13; ++il)
        for (int64_t xl = 10; xl < 13; ++xl) g.clear(il, xl);
    GriddingParams p;
    p.maxDistance = 60.0;  // 2.4 bins of 25 m
    p.binSize = {25.0, 25.0};
    p.minNeighbours = 1;
    const int64_t filled = fillHoles(g, p);
    // The hole (9 cells) and the two columns of the strip within 60 m of xl 29 (40 × 2 cells).
    EXPECT_EQ(filled, 9 + 40 * 2);
    EXPECT_EQ(g.cells[g.index(11, 11)], HorizonCell::Interpolated);
    // Inverse-distance weighting of a plane, symmetric around the hole's centre: exact there.
    EXPECT_NEAR(g.at(11, 11), 2 * 11 + 3 * 11, 1e-3);
    EXPECT_FALSE(g.defined(5, 35));  // 6 bins from data
    // Gridding again recomputes from the data cells only: the same result.
    const HorizonGrid once = g;
    fillHoles(g, p);
    EXPECT_EQ(g, once);
    // Needing three data cells within reach drops the strip's corners at xl 31, which see two.
    p.minNeighbours = 3;
    EXPECT_EQ(fillHoles(g, p), 9 + 40 + 38);
    clearInterpolated(g);
    EXPECT_EQ(g.count(HorizonCell::Interpolated), 0);
    EXPECT_FALSE(g.defined(11, 11));
}

}  // namespace
}  // namespace penumbra
