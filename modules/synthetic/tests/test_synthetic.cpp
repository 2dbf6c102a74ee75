#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstring>
#include <fstream>
#include <sstream>

#include "TestSupport.h"
#include "penumbra/seismic/Dataset.h"
#include "penumbra/synthetic/Synthetic.h"

using namespace penumbra;

namespace {

SyntheticSpec smallSpec(uint64_t seed = 3, double snr = 0.0) {
    SyntheticSpec spec;
    spec.shape = {64, 72, 128};
    spec.seed = seed;
    spec.snr = snr;
    return spec;
}

Volume generate(const SyntheticSpec& spec) {
    SyntheticModel model(spec);
    Volume v = Volume::allocate(spec.shape, VoxelType::Float32);
    model.fill(v);
    return v;
}

// Fraction of defined horizon traces whose nearest local maximum (searched ±3 samples) is within
// ±1 sample of the true depth.
double fractionOnPeak(const Volume& v, const TrueHorizon& h, int64_t& defined) {
    const VolumeShape s = v.shape();
    int64_t ok = 0;
    defined = 0;
    std::vector<float> trace(static_cast<std::size_t>(s.samples));
    for (int64_t t = 0; t < s.traceCount(); ++t) {
        const float z = h.depth[static_cast<std::size_t>(t)];
        if (!std::isfinite(z)) continue;
        ++defined;
        v.readTrace(t / s.crosslines, t % s.crosslines, trace.data());
        const int64_t centre = std::lround(z);
        int64_t best = centre;
        for (int64_t k = std::max<int64_t>(1, centre - 3);
             k <= std::min<int64_t>(s.samples - 2, centre + 3); ++k)
            if (trace[k] > trace[best]) best = k;
        if (std::abs(static_cast<double>(best) - z) <= 1.0) ++ok;
    }
    return defined ? static_cast<double>(ok) / static_cast<double>(defined) : 0.0;
}

}  // namespace

TEST(Synthetic, DeterministicFromSeed) {
    const Volume a = generate(smallSpec(5, 4.0));
    const Volume b = generate(smallSpec(5, 4.0));
    const Volume c = generate(smallSpec(6, 4.0));
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.byteSize()), 0);
    EXPECT_NE(std::memcmp(a.data(), c.data(), a.byteSize()), 0);
}

TEST(Synthetic, TrueHorizonsSitOnReflectionPeaks) {
    for (double snr : {0.0, 8.0}) {
        const SyntheticSpec spec = smallSpec(3, snr);
        SyntheticModel model(spec);
        const Volume v = generate(spec);
        const auto horizons = model.trueHorizons();
        ASSERT_GE(horizons.size(), 3u);
        for (const auto& h : horizons) {
            int64_t defined = 0;
            const double fraction = fractionOnPeak(v, h, defined);
            // Fault gaps remove a few traces, never most of them.
            EXPECT_GT(defined, spec.shape.traceCount() * 9 / 10) << h.name;
            // Noise-free: every trace but the handful where a reflector across a fault plane
            // interferes; with SNR 8 the noise may move a few peaks by more than a sample.
            EXPECT_GE(fraction, snr == 0.0 ? 0.995 : 0.98) << h.name << " at SNR " << snr;
        }
    }
}

TEST(Synthetic, FaultsDisplaceHorizonsByTheirThrow) {
    const SyntheticSpec spec = smallSpec();
    SyntheticModel model(spec);
    const auto horizon = model.trueHorizons()[1];
    const VolumeShape s = spec.shape;
    ASSERT_EQ(model.faults().size(), 2u);
    // Walk along each crossline, find where the block changes, and compare the depth on either
    // side (two traces apart) with the throw; the folds add at most ~0.6 sample over that step.
    for (std::size_t f = 0; f < 2; ++f) {
        int crossings = 0;
        for (int64_t xl = 0; xl < s.crosslines; xl += 7) {
            for (int64_t il = 2; il + 2 < s.inlines; ++il) {
                const auto before = static_cast<std::size_t>((il - 2) * s.crosslines + xl);
                const auto after = static_cast<std::size_t>((il + 2) * s.crosslines + xl);
                if (!std::isfinite(horizon.depth[before]) || !std::isfinite(horizon.depth[after]))
                    continue;
                const uint8_t bit = static_cast<uint8_t>(1u << f);
                if ((horizon.block[before] & bit) || !(horizon.block[after] & bit)) continue;
                if ((horizon.block[before] ^ horizon.block[after]) != bit) continue;
                EXPECT_NEAR(horizon.depth[after] - horizon.depth[before],
                            model.faults()[f].throwSamples, 1.0)
                    << "fault " << f << " at xl index " << xl;
                ++crossings;
                break;
            }
        }
        EXPECT_GT(crossings, 5) << "fault " << f;
    }
}

TEST(Synthetic, NoiseHasTheRequestedSnr) {
    const SyntheticSpec clean = smallSpec(9, 0.0);
    const SyntheticSpec noisy = smallSpec(9, 2.5);
    const Volume a = generate(clean);
    const Volume b = generate(noisy);
    double signal = 0.0, noise = 0.0;
    for (int64_t i = 0; i < a.shape().voxelCount(); ++i) {
        signal += double(a.f32()[i]) * a.f32()[i];
        const double d = double(b.f32()[i]) - a.f32()[i];
        noise += d * d;
    }
    // 589 824 Gaussian samples: the RMS estimate is good to ~0.1 %.
    EXPECT_NEAR(std::sqrt(signal / noise), 2.5, 0.025);
}

TEST(Synthetic, WaveletPeakFrequencyIsInTheSeismicBand) {
    // The major reflectors are isolated (no other interface within 7 samples), so a window
    // around one holds the wavelet alone. Its zero-padded spectrum peaks at the Ricker's peak
    // frequency, 30 Hz; the window's truncation moves that by under a couple of hertz.
    const SyntheticSpec spec = smallSpec();
    SyntheticModel model(spec);
    const Volume v = generate(spec);
    const auto h = model.trueHorizons()[1];
    std::vector<float> trace(static_cast<std::size_t>(spec.shape.samples));
    const int64_t t = 10 * spec.shape.crosslines + 10;
    ASSERT_TRUE(std::isfinite(h.depth[static_cast<std::size_t>(t)]));
    v.readTrace(10, 10, trace.data());
    const int64_t centre = std::lround(h.depth[static_cast<std::size_t>(t)]);
    const int padded = 1024;
    const double dt = spec.sampleIntervalMs / 1000.0;
    double bestPower = 0.0, bestHz = 0.0;
    for (int f = 1; f < padded / 2; ++f) {
        std::complex<double> sum = 0.0;
        for (int64_t k = centre - 6; k <= centre + 6; ++k)
            sum += double(trace[static_cast<std::size_t>(k)]) *
                   std::polar(1.0, -2.0 * M_PI * f * (k - centre) / padded);
        if (std::norm(sum) > bestPower) bestPower = std::norm(sum), bestHz = f / (padded * dt);
    }
    EXPECT_GE(bestHz, 25.0);
    EXPECT_LE(bestHz, 35.0);
}

TEST(Synthetic, GeoreferencedAtF3) {
    SyntheticModel model(smallSpec());
    const Survey s = model.survey();
    EXPECT_EQ(s.epsg, 23031);
    EXPECT_EQ(s.inlines.first, 100);
    EXPECT_EQ(s.crosslines.first, 300);
    const XY corner = s.transform.toXY(100, 300);
    EXPECT_NEAR(corner.x, 605835.47, 1e-6);
    EXPECT_NEAR(corner.y, 6073556.40, 1e-6);
    const XY far = s.transform.toXY(750, 1250);
    EXPECT_NEAR(far.x, 629122.56, 1e-6);
    EXPECT_NEAR(far.y, 6090463.20, 1e-6);
    EXPECT_NEAR(s.binSize()[0], 25.0, 0.01);
    EXPECT_NEAR(s.binSize()[1], 25.0, 0.01);
}

TEST(Synthetic, DatasetFolderHoldsVolumeSurveyAndHorizonFiles) {
    const auto dir = test::scratchDir() / "synth";
    const SyntheticSpec spec = smallSpec(4, 6.0);
    SyntheticModel model(spec);
    writeSyntheticDataset(model, dir);
    const Dataset d = openDataset(dir);
    EXPECT_EQ(d.volume.shape(), spec.shape);
    EXPECT_EQ(d.survey, model.survey());
    const Volume expected = generate(spec);
    EXPECT_EQ(std::memcmp(d.volume.data(), expected.data(), expected.byteSize()), 0);
    const auto truth = model.trueHorizons()[0];
    std::ifstream in(dir / "horizon_1.txt");
    int il, xl;
    double z;
    int64_t lines = 0, defined = 0;
    while (in >> il >> xl >> z) {
        const auto t = static_cast<std::size_t>((il - 100) * spec.shape.crosslines + (xl - 300));
        ASSERT_NEAR(z, truth.depth[t], 0.0005);
        ++lines;
    }
    for (float v : truth.depth) defined += std::isfinite(v);
    EXPECT_EQ(lines, defined);
    EXPECT_TRUE(std::filesystem::exists(dir / "horizon_3.txt"));
    EXPECT_TRUE(std::filesystem::exists(dir / "synthetic.json"));
}

TEST(Synthetic, UInt8DatasetIsQuantised) {
    const auto dir = test::scratchDir() / "synth8";
    SyntheticModel model(smallSpec(4, 6.0));
    writeSyntheticDataset(model, dir, {VoxelType::UInt8, {}});
    const Dataset d = openDataset(dir);
    EXPECT_EQ(d.volume.type(), VoxelType::UInt8);
    EXPECT_LT(d.info.statistics.percentile(1.0), 0.0);
    EXPECT_GT(d.info.statistics.percentile(99.0), 0.0);
    // Nothing but the dataset files: the float32 staging file is gone.
    for (const auto& e : std::filesystem::directory_iterator(dir))
        EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
}

// Trace by trace (for surveys larger than memory), the model makes fill()'s voxels bit for bit.
TEST(Synthetic, TracesMadeOneByOneEqualTheFilledVolume) {
    for (double snr : {0.0, 3.0}) {
        SyntheticSpec spec;
        spec.shape = {19, 23, 64};
        spec.seed = 12;
        spec.snr = snr;
        const SyntheticModel model(spec);
        Volume volume = Volume::allocate(spec.shape, VoxelType::Float32);
        model.fill(volume);
        const double sigma = model.noiseSigma();
        EXPECT_EQ(sigma > 0.0, snr > 0.0);
        std::vector<float> trace(64);
        int differing = 0;
        for (int64_t il = 0; il < 19; ++il)
            for (int64_t xl = 0; xl < 23; ++xl) {
                model.trace(il, xl, sigma, trace.data());
                differing += std::memcmp(trace.data(), volume.f32() + volume.index(il, xl, 0),
                                         64 * sizeof(float)) != 0;
            }
        EXPECT_EQ(differing, 0) << "snr " << snr;
    }
}

// `penumbra synth --format hdf5` streams the same survey into the store as the .pvol holds.
TEST(Synthetic, StreamedStoreHoldsThePvolsVoxels) {
    const auto dir = test::scratchDir();
    SyntheticSpec spec;
    spec.shape = {70, 20, 140};
    spec.seed = 4;
    const SyntheticModel model(spec);
    for (VoxelType type : {VoxelType::Float32, VoxelType::UInt8}) {
        const std::string tag = toString(type);
        writeSyntheticDataset(model, dir / (tag + "-pvol"), {.format = type});
        writeSyntheticDataset(model, dir / (tag + "-h5"),
                              {.format = type, .store = true, .storeOptions = {.brickSize = 16}});
        const Dataset pvol = openDataset(dir / (tag + "-pvol")),
                      store = openDataset(dir / (tag + "-h5"));
        ASSERT_TRUE(store.store);
        EXPECT_EQ(store.volume.mapping(), pvol.volume.mapping()) << tag;
        EXPECT_EQ(std::memcmp(store.volume.data(), pvol.volume.data(), pvol.volume.byteSize()), 0)
            << tag;
        EXPECT_EQ(store.info.statistics.histogram, pvol.info.statistics.histogram) << tag;
        EXPECT_TRUE(std::filesystem::exists(dir / (tag + "-h5") / "horizon_1.txt"));
    }
}
