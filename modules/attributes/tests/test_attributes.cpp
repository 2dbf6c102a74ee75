// Seismic attributes (docs/attributes.md) on traces whose answers are known: a cosine's envelope
// is its amplitude and its instantaneous frequency its frequency; the analytic signal is
// scipy.signal.hilbert's, checked against the definition's own discrete Fourier sums for odd and
// even lengths; semblance is 1 for identical traces and near 1/9 for independent noise; and the
// streamed dataset equals the volume computed in memory bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstring>
#include <numbers>
#include <random>

#include "TestSupport.h"
#include "TraceAttributes.h"
#include "penumbra/attributes/Attributes.h"
#include "penumbra/core/Error.h"
#include "penumbra/store/Hdf5Store.h"
#include "penumbra/synthetic/Synthetic.h"

using namespace penumbra;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = std::numbers::pi;

// One inline of `crosslines` traces, each filled by trace(xl, k).
template <typename Fill>
Volume volumeOf(VolumeShape shape, Fill fill) {
    Volume v = Volume::allocate(shape, VoxelType::Float32);
    float* p = v.mutableF32();
    for (int64_t il = 0; il < shape.inlines; ++il)
        for (int64_t xl = 0; xl < shape.crosslines; ++xl)
            for (int64_t k = 0; k < shape.samples; ++k) *p++ = fill(il, xl, k);
    return v;
}

AttributeParams paramsFor(AttributeKind kind, int window = kDefaultAttributeWindow) {
    AttributeParams p;
    p.kind = kind;
    p.window = window;
    p.sampleInterval = 0.004;
    p.threads = 2;
    return p;
}

}  // namespace

// scipy.signal.hilbert: X = DFT(x), times h (1 at 0 and, for even n, at n/2; 2 between; 0
// above), inverse DFT. Evaluated here as the O(n²) sums in long double, for both parities.
TEST(Attributes, AnalyticSignalIsScipysHilbert) {
    for (int n : {1, 2, 7, 64, 75, 128, 257}) {
        std::mt19937 random(static_cast<unsigned>(n));
        std::normal_distribution<float> noise(0.0f, 1.0f);
        std::vector<float> trace(static_cast<std::size_t>(n));
        for (float& v : trace) v = noise(random);
        std::vector<std::complex<long double>> spectrum(static_cast<std::size_t>(n));
        for (int k = 0; k < n; ++k)
            for (int t = 0; t < n; ++t)
                spectrum[k] += std::polar<long double>(trace[t], -2.0L * kPi * k * t / n);
        for (int k = 0; k < n; ++k) {
            const long double h = k == 0 || (n % 2 == 0 && k == n / 2) ? 1.0L
                                  : k < (n + 1) / 2                    ? 2.0L
                                                                       : 0.0L;
            spectrum[k] *= h;
        }
        attributes::TracePlans plans(n);
        attributes::TraceKernel kernel(plans, paramsFor(AttributeKind::Envelope));
        std::vector<double> re(static_cast<std::size_t>(n)), im(re.size());
        kernel.analyticSignal(trace.data(), re.data(), im.data());
        for (int t = 0; t < n; ++t) {
            std::complex<long double> z = 0;
            for (int k = 0; k < n; ++k) z += spectrum[k] * std::polar(1.0L, 2.0L * kPi * k * t / n);
            z /= n;
            // Double-precision FFT against long-double sums of values ~1: ~1e-15 · log n.
            EXPECT_NEAR(re[t], double(z.real()), 1e-12) << "n " << n << " t " << t;
            EXPECT_NEAR(im[t], double(z.imag()), 1e-12) << "n " << n << " t " << t;
            EXPECT_NEAR(re[t], trace[t], 1e-12);  // the real part is the trace itself
        }
    }
}

// A cosine of a whole number of periods over the trace is its own periodic extension, so its
// analytic signal is exactly A·e^{i(2πft + φ)}: envelope A, phase 2πft + φ, cosine of phase
// cos(2πft + φ), and the central phase difference gives f exactly. Errors are float rounding
// of the outputs (A = 3: 2e-7) and of the transforms (~1e-14).
TEST(Attributes, ACosinesEnvelopeIsItsAmplitudeAndItsFrequencyItsFrequency) {
    const int n = 250, cycles = 12;
    const double dt = 0.004, amplitude = 3.0, phase0 = 0.7;
    const double frequency = cycles / (n * dt);  // 12 Hz
    const Volume v = volumeOf({2, 3, n}, [&](int64_t, int64_t, int64_t k) {
        return static_cast<float>(amplitude * std::cos(2 * kPi * frequency * k * dt + phase0));
    });
    const Volume envelope = computeAttribute(v, paramsFor(AttributeKind::Envelope));
    const Volume frequencyOut = computeAttribute(v, paramsFor(AttributeKind::Frequency));
    const Volume phase = computeAttribute(v, paramsFor(AttributeKind::Phase));
    const Volume cosine = computeAttribute(v, paramsFor(AttributeKind::CosinePhase));
    for (int64_t k = 0; k < n; ++k) {
        const double angle = 2 * kPi * frequency * k * dt + phase0;
        EXPECT_NEAR(envelope.f32()[k], amplitude, 1e-5) << k;
        EXPECT_NEAR(frequencyOut.f32()[k], frequency, 1e-4) << k;
        const double wrapped = std::remainder(angle, 2 * kPi) * 180.0 / kPi;
        EXPECT_NEAR(std::remainder(phase.f32()[k] - wrapped, 360.0), 0.0, 1e-3) << k;
        EXPECT_NEAR(cosine.f32()[k], std::cos(angle), 1e-6) << k;
    }
    // Every trace the same.
    for (int64_t i = 0; i < v.shape().voxelCount(); ++i)
        ASSERT_EQ(envelope.f32()[i], envelope.f32()[i % n]);
}

// RMS in ±N samples: a constant's is its magnitude; a sine over whole periods in the window,
// A/√2; at the trace's ends the window is cut to the samples there.
TEST(Attributes, RmsOfAConstantAndOfASine) {
    const int n = 200, window = 10;  // 21 samples: 21 periods of length 1… use period 21/3 = 7
    const Volume constant = volumeOf({1, 2, n}, [](int64_t, int64_t, int64_t) { return -2.5f; });
    const Volume rms = computeAttribute(constant, paramsFor(AttributeKind::Rms, window));
    for (int64_t i = 0; i < constant.shape().voxelCount(); ++i)
        EXPECT_NEAR(rms.f32()[i], 2.5f, 1e-6);
    const Volume sine = volumeOf({1, 1, n}, [](int64_t, int64_t, int64_t k) {
        return static_cast<float>(4.0 * std::sin(2 * kPi * k / 7.0 + 0.3));
    });
    const Volume sineRms = computeAttribute(sine, paramsFor(AttributeKind::Rms, window));
    for (int64_t k = window; k < n - window; ++k)  // 21 samples = 3 whole periods
        EXPECT_NEAR(sineRms.f32()[k], 4.0 / std::sqrt(2.0), 1e-5) << k;
    // The first sample's window is samples 0 … 10 only.
    double sum = 0;
    for (int k = 0; k <= window; ++k) sum += double(sine.f32()[k]) * sine.f32()[k];
    EXPECT_NEAR(sineRms.f32()[0], std::sqrt(sum / (window + 1)), 1e-5);
}

// Semblance of identical traces is 1, also at the survey's edges and corners where fewer than 9
// traces exist; of independent Gaussian noise it is near 1/9 (the ratio of the expectations is
// exactly 1/9; over 11 samples its mean is within a few hundredths of it).
TEST(Attributes, SemblanceOfIdenticalTracesIsOneAndOfNoiseNearOneNinth) {
    const VolumeShape shape{12, 10, 120};
    const Volume same = volumeOf(shape, [](int64_t, int64_t, int64_t k) {
        return static_cast<float>(std::sin(0.3 * k) + 0.2 * std::cos(1.1 * k));
    });
    const Volume s = computeAttribute(same, paramsFor(AttributeKind::Semblance));
    for (int64_t i = 0; i < shape.voxelCount(); ++i) ASSERT_NEAR(s.f32()[i], 1.0f, 1e-6) << i;
    std::mt19937 random(5);
    std::normal_distribution<float> noise(0.0f, 1.0f);
    const Volume independent =
        volumeOf({40, 40, 200}, [&](int64_t, int64_t, int64_t) { return noise(random); });
    const Volume n = computeAttribute(independent, paramsFor(AttributeKind::Semblance));
    double sum = 0;
    int64_t count = 0;
    for (int64_t il = 1; il < 39; ++il)
        for (int64_t xl = 1; xl < 39; ++xl)
            for (int64_t k = 0; k < 200; ++k) sum += n.f32()[n.index(il, xl, k)], ++count;
    EXPECT_NEAR(sum / count, 1.0 / 9.0, 0.02);
    // A window without energy: no discontinuity (1), by definition.
    const Volume dead = volumeOf({3, 3, 20}, [](int64_t, int64_t, int64_t) { return 0.0f; });
    EXPECT_EQ(computeAttribute(dead, paramsFor(AttributeKind::Semblance)).f32()[100], 1.0f);
}

// A wrong tap would show: semblance with one trace of the 3 × 3 flipped in sign drops below 1
// at the centre, while its far neighbour (outside that trace's 3 × 3) stays 1.
TEST(Attributes, SemblanceSeesItsEightNeighbours) {
    const VolumeShape shape{5, 5, 40};
    const Volume v = volumeOf(shape, [](int64_t il, int64_t xl, int64_t k) {
        const float base = static_cast<float>(std::sin(0.4 * k));
        return il == 1 && xl == 1 ? -base : base;
    });
    const Volume s = computeAttribute(v, paramsFor(AttributeKind::Semblance));
    EXPECT_LT(s.f32()[s.index(2, 2, 20)], 0.7f);  // (1, 1) is its upper-left neighbour
    EXPECT_NEAR(s.f32()[s.index(3, 3, 20)], 1.0f, 1e-6);
    EXPECT_NEAR(s.f32()[s.index(4, 4, 20)], 1.0f, 1e-6);
}

// No data (NaN, infinity) is read as 0 and gives NaN at its own samples only.
TEST(Attributes, NoDataStaysNoDataAndGoesNoFurther) {
    Volume v = volumeOf({3, 3, 64}, [](int64_t, int64_t, int64_t k) {
        return static_cast<float>(std::cos(2 * kPi * 4 * k / 64.0));
    });
    v.mutableF32()[v.index(1, 1, 10)] = std::numeric_limits<float>::quiet_NaN();
    v.mutableF32()[v.index(1, 1, 11)] = std::numeric_limits<float>::infinity();
    for (AttributeKind kind :
         {AttributeKind::Envelope, AttributeKind::Phase, AttributeKind::Frequency,
          AttributeKind::CosinePhase, AttributeKind::Rms, AttributeKind::Semblance}) {
        const Volume a = computeAttribute(v, paramsFor(kind));
        for (int64_t i = 0; i < v.shape().voxelCount(); ++i) {
            const bool noData = i == v.index(1, 1, 10) || i == v.index(1, 1, 11);
            EXPECT_EQ(std::isnan(a.f32()[i]), noData) << toString(kind) << " voxel " << i;
        }
    }
}

TEST(Attributes, BadParametersAreRefused) {
    const Volume v = volumeOf({1, 1, 8}, [](int64_t, int64_t, int64_t) { return 1.0f; });
    AttributeParams p = paramsFor(AttributeKind::Rms, 0);
    EXPECT_THROW(computeAttribute(v, p), Error);
    p.window = kMaxAttributeWindow + 1;
    EXPECT_THROW(computeAttribute(v, p), Error);
    p = paramsFor(AttributeKind::Frequency);
    p.sampleInterval = std::nan("");
    EXPECT_THROW(computeAttribute(v, p), Error);
    p.sampleInterval = -0.004;
    EXPECT_THROW(computeAttribute(v, p), Error);
    EXPECT_EQ(attributeKindFromString("semblance"), AttributeKind::Semblance);
    EXPECT_FALSE(attributeKindFromString("coherency").has_value());
}

// uint8 codes are their amplitudes: the attribute of a quantised volume is that of the
// amplitudes its codes stand for.
TEST(Attributes, Uint8CodesAreReadAsTheirAmplitudes) {
    Volume codes = Volume::allocate({2, 2, 32}, VoxelType::UInt8, ValueMapping{-1.0, 2.0 / 255.0});
    for (int64_t i = 0; i < codes.shape().voxelCount(); ++i)
        codes.mutableU8()[i] = static_cast<uint8_t>((i * 37) % 256);
    const Volume floats = volumeOf(codes.shape(), [&](int64_t il, int64_t xl, int64_t k) {
        return codes.amplitude(il, xl, k);
    });
    const Volume a = computeAttribute(codes, paramsFor(AttributeKind::Envelope));
    const Volume b = computeAttribute(floats, paramsFor(AttributeKind::Envelope));
    for (int64_t i = 0; i < codes.shape().voxelCount(); ++i) ASSERT_EQ(a.f32()[i], b.f32()[i]);
}

// The dataset command streams the store slab by slab (here down to one inline, so that every
// inline's semblance takes its neighbours from other slabs) and equals the attribute computed
// in memory bit for bit, with any thread count; the store keeps the survey.
TEST(Attributes, StreamingEqualsInMemoryBitForBit) {
    const fs::path dir = test::scratchDir();
    SyntheticSpec spec;
    spec.shape = {23, 17, 50};
    spec.seed = 3;
    SyntheticModel model(spec);
    SyntheticOutput output;
    output.store = true;
    output.storeOptions.brickSize = 8;
    writeSyntheticDataset(model, dir / "input", output);
    const Dataset input = openDataset(dir / "input");
    for (AttributeKind kind :
         {AttributeKind::Semblance, AttributeKind::Envelope, AttributeKind::Frequency}) {
        AttributeParams params = paramsFor(kind, 3);
        params.sampleInterval = attributeSampleInterval(input.survey.z);
        const Volume expected = computeAttribute(input.volume, params);
        for (auto [slabBytes, threads] : {std::pair<std::size_t, int>{1, 1},
                                          {3 * 17 * 50 * 4 * 5, 3},
                                          {std::size_t(1) << 30, 2}}) {
            AttributeDatasetOptions options;
            options.params = params;
            options.params.threads = threads;
            options.params.sampleInterval = 0;  // from the survey
            options.slabBytes = slabBytes;
            options.existing = ExistingDataset::Replace;
            const fs::path store = computeAttributeDataset(dir / "input", dir / "out", options);
            const Dataset streamed = openDataset(dir / "out");
            ASSERT_EQ(streamed.volume.shape(), expected.shape());
            EXPECT_EQ(streamed.survey.inlines, input.survey.inlines);
            EXPECT_EQ(store, dir / "out" / kStoreFileName);
            std::size_t differing = 0;
            for (int64_t i = 0; i < expected.shape().voxelCount(); ++i)
                differing += std::memcmp(&streamed.volume.f32()[i], &expected.f32()[i], 4) != 0;
            EXPECT_EQ(differing, 0u) << toString(kind) << " slab bytes " << slabBytes;
            EXPECT_TRUE(fs::exists(dir / "out" / kAttributeFileName));
        }
    }
}

// A cancel, at any point, leaves no half volume: the folder that was there stays as it was.
TEST(Attributes, ACancelLeavesTheFolderAsItWas) {
    const fs::path dir = test::scratchDir();
    SyntheticSpec spec;
    spec.shape = {20, 12, 40};
    SyntheticModel model(spec);
    SyntheticOutput output;
    output.store = true;
    output.storeOptions.brickSize = 8;
    writeSyntheticDataset(model, dir / "input", output);
    AttributeDatasetOptions options;
    options.params = paramsFor(AttributeKind::Envelope);
    options.slabBytes = 1;  // a slab per inline: many chances to cancel
    computeAttributeDataset(dir / "input", dir / "old", options);
    const auto before = fs::file_size(dir / "old" / kStoreFileName);
    for (double at : {0.0, 0.3, 0.95, 0.99}) {  // 0.99: after the store, before the swap
        options.existing = ExistingDataset::Replace;
        options.params.kind = AttributeKind::Semblance;
        EXPECT_THROW(computeAttributeDataset(dir / "input", dir / "old", options,
                                             [&](double f) { return f < at; }),
                     Cancelled)
            << at;
        // The old dataset whole, and nothing else beside it.
        EXPECT_EQ(fs::file_size(dir / "old" / kStoreFileName), before);
        EXPECT_EQ(openDataset(dir / "old").volume.shape(), (VolumeShape{20, 12, 40}));
        int entries = 0;
        for (const auto& e : fs::directory_iterator(dir)) entries += 1, (void)e;
        EXPECT_EQ(entries, 2) << "at " << at;  // input and old
    }
}
