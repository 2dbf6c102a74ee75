#include "penumbra/synthetic/Synthetic.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"
#include "penumbra/core/Parallel.h"
#include "penumbra/horizons/HorizonIO.h"
#include "penumbra/seismic/Dataset.h"
#include "penumbra/seismic/Import.h"
#include "penumbra/survey/SurveyJson.h"
#include "penumbra/volume/VolumeFile.h"

namespace penumbra {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kAmplitudeScale =
    1000.0;  // reflection coefficients → amplitudes of real-data size
constexpr int kWaveletSubsamples = 64;

// SplitMix64: a tiny, portable generator, so that the survey is bit-identical everywhere for a
// given seed (std:: distributions differ between standard libraries).
struct SplitMix64 {
    uint64_t state;
    uint64_t next() {
        uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    // Standard normal by Box–Muller.
    double gaussian() {
        const double u1 = 1.0 - uniform();
        const double u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
    }
};

double ricker(double seconds, double peakHz) {
    const double a = kPi * kPi * peakHz * peakHz * seconds * seconds;
    return (1.0 - 2.0 * a) * std::exp(-a);
}

// The three faces of the F3 survey (ED50 / UTM 31N) that fix its transform.
const ControlPoint kF3IL100XL300{100, 300, 605835.47, 6073556.40};
const ControlPoint kF3IL100XL1250{100, 1250, 629576.52, 6074219.91};
const ControlPoint kF3IL750XL1250{750, 1250, 629122.56, 6090463.20};

}  // namespace

SyntheticModel::SyntheticModel(const SyntheticSpec& spec) : spec_(spec) {
    const VolumeShape& s = spec_.shape;
    if (s.inlines < 8 || s.crosslines < 8 || s.samples < 32)
        throw Error("synthetic survey needs at least 8 × 8 × 32 samples");
    if (s.samples > 65535) throw Error("synthetic survey: at most 65535 samples per trace");
    const double ni = static_cast<double>(s.inlines), nx = static_cast<double>(s.crosslines);
    const double nz = static_cast<double>(s.samples);
    SplitMix64 rng{spec_.seed * 0x2545F4914F6CDD1Dull + 17};

    foldPhase1_ = rng.uniform(0.0, 2.0 * kPi);
    foldPhase2_ = rng.uniform(0.0, 2.0 * kPi);
    channelPhase_ = rng.uniform(0.0, 2.0 * kPi);

    // Two normal faults striking roughly along the crosslines, both dipping towards higher
    // inlines (a domino pattern): three fault blocks, displaced 0, T0 and T0 + T1.
    const double dip = 0.12 * std::min(1.0, ni / nz);
    auto makeFault = [&](double angleDegrees, double centreIl, double throwSamples) {
        SyntheticFault f;
        const double a = angleDegrees * kPi / 180.0;
        f.normalIl = std::cos(a);
        f.normalXl = std::sin(a);
        f.dipTracesPerSample = dip;
        f.offset = f.normalIl * centreIl + f.normalXl * 0.5 * nx - dip * 0.5 * nz;
        f.throwSamples = throwSamples;
        return f;
    };
    faults_.push_back(
        makeFault(6.0 + rng.uniform(-1.0, 1.0), 0.34 * ni, std::max(4.0, std::round(0.055 * nz))));
    faults_.push_back(
        makeFault(-4.0 + rng.uniform(-1.0, 1.0), 0.68 * ni, std::max(6.0, std::round(0.085 * nz))));

    // Major reflectors (the true horizons): strong positive contrasts, isolated from the rest.
    majorLevels_ = {std::floor(0.25 * nz) + 0.37, std::floor(0.5 * nz) + 0.61,
                    std::floor(0.75 * nz) + 0.13};
    const double majorCoefficients[] = {0.30, 0.26, 0.32};
    for (std::size_t k = 0; k < majorLevels_.size(); ++k)
        interfaces_.push_back({majorLevels_[k], majorCoefficients[k] * kAmplitudeScale});

    channelLevel_ = std::floor(0.38 * nz) + 0.5;
    channelHalfWidth_ = std::max(2.5, 0.05 * nx);
    channelMaxThickness_ = std::max(3.0, 0.03 * nz);

    // Background layering: weak contrasts of random sign, kept clear of the major reflectors and
    // the channel so that those stay on their own peaks.
    const double guard = 7.0;
    double level = 3.0 + rng.uniform(0.0, 4.0);
    while (level < nz - 3.0) {
        bool clear = true;
        for (double m : majorLevels_) clear = clear && std::abs(level - m) > guard;
        clear = clear && (level < channelLevel_ - guard ||
                          level > channelLevel_ + channelMaxThickness_ + guard);
        const double magnitude = rng.uniform(0.03, 0.12) * kAmplitudeScale;
        const double sign = rng.uniform() < 0.5 ? -1.0 : 1.0;
        if (clear) interfaces_.push_back({level, sign * magnitude});
        level += rng.uniform(3.0, 9.0);
    }

    // Ricker table at 1/64-sample resolution out to where it is below 1e-5 of the peak.
    const double dt = spec_.sampleIntervalMs / 1000.0;
    waveletRadius_ = static_cast<int>(std::ceil(3.4 / (kPi * spec_.peakFrequencyHz * dt)));
    wavelet_.resize(static_cast<std::size_t>(2 * waveletRadius_ * kWaveletSubsamples + 2));
    for (std::size_t i = 0; i < wavelet_.size(); ++i) {
        const double offset = static_cast<double>(i) / kWaveletSubsamples - waveletRadius_;
        wavelet_[i] = static_cast<float>(ricker(offset * dt, spec_.peakFrequencyHz));
    }
}

Survey SyntheticModel::survey() const {
    Survey s;
    s.name = "Penumbra synthetic (seed " + std::to_string(spec_.seed) + ")";
    s.inlines = {spec_.firstInline, spec_.firstInline + static_cast<int>(spec_.shape.inlines) - 1,
                 1};
    s.crosslines = {spec_.firstCrossline,
                    spec_.firstCrossline + static_cast<int>(spec_.shape.crosslines) - 1, 1};
    s.z = {ZDomain::Time, ZUnit::Milliseconds, 0.0, spec_.sampleIntervalMs,
           static_cast<int>(spec_.shape.samples)};
    s.transform = AffineTransform::fromThreePoints(kF3IL100XL300, kF3IL100XL1250, kF3IL750XL1250);
    s.epsg = 23031;
    return s;
}

double SyntheticModel::fold(double il, double xl, double level) const {
    const double u = il / static_cast<double>(spec_.shape.inlines);
    const double v = xl / static_cast<double>(spec_.shape.crosslines);
    const double nz = static_cast<double>(spec_.shape.samples);
    const double depthFraction = level / nz;
    const double amplitude = 0.03 * nz * (0.4 + 0.6 * depthFraction);  // folds grow with depth
    const double waves = 0.6 * std::sin(2.0 * kPi * (0.8 * u + 0.3 * v) + foldPhase1_) +
                         0.4 * std::cos(2.0 * kPi * (0.5 * v - 0.4 * u) + foldPhase2_);
    const double dome = 0.04 * nz * depthFraction *
                        std::exp(-((u - 0.6) * (u - 0.6) + (v - 0.4) * (v - 0.4)) / 0.05);
    return amplitude * waves - dome;
}

uint8_t SyntheticModel::faultBlock(double il, double xl, double z) const {
    uint8_t mask = 0;
    for (std::size_t f = 0; f < faults_.size(); ++f)
        if (faults_[f].hangingWall(il, xl, z)) mask |= static_cast<uint8_t>(1u << f);
    return mask;
}

double SyntheticModel::depthOf(double level, double il, double xl) const {
    const double base = level + fold(il, xl, level);
    // Try every combination of hanging walls; the one whose displaced depth lands in that
    // combination is the answer. With normal faults there is at most one (none: fault gap).
    const unsigned combinations = 1u << faults_.size();
    for (unsigned mask = 0; mask < combinations; ++mask) {
        double shift = 0.0;
        for (std::size_t f = 0; f < faults_.size(); ++f)
            if (mask & (1u << f)) shift += faults_[f].throwSamples;
        const double z = base + shift;
        if (faultBlock(il, xl, z) == mask) return z;
    }
    return std::numeric_limits<double>::quiet_NaN();
}

double SyntheticModel::channelThickness(int64_t il, int64_t xl) const {
    const double ni = static_cast<double>(spec_.shape.inlines),
                 nx = static_cast<double>(spec_.shape.crosslines);
    const double centre =
        nx *
        (0.5 + 0.22 * std::sin(2.0 * kPi * 1.3 * static_cast<double>(il) / ni + channelPhase_));
    const double r = std::abs(static_cast<double>(xl) - centre) / channelHalfWidth_;
    return r < 1.0 ? channelMaxThickness_ * std::sqrt(1.0 - r * r) : 0.0;
}

bool SyntheticModel::channelAt(int64_t il, int64_t xl, double& top, double& base) const {
    const double thickness = channelThickness(il, xl);
    if (thickness < 0.5) return false;
    top = depthOf(channelLevel_, static_cast<double>(il), static_cast<double>(xl));
    base = depthOf(channelLevel_ + thickness, static_cast<double>(il), static_cast<double>(xl));
    return std::isfinite(top) && std::isfinite(base);
}

double SyntheticModel::horizonDepth(int k, int64_t il, int64_t xl) const {
    return depthOf(majorLevels_.at(static_cast<std::size_t>(k)), static_cast<double>(il),
                   static_cast<double>(xl));
}

void SyntheticModel::cleanTrace(int64_t il, int64_t xl, float* out) const {
    const int64_t n = spec_.shape.samples;
    std::fill(out, out + n, 0.0f);
    const double u = static_cast<double>(il) / static_cast<double>(spec_.shape.inlines);
    const double v = static_cast<double>(xl) / static_cast<double>(spec_.shape.crosslines);
    auto addSpike = [&](double z, double coefficient) {
        if (!std::isfinite(z)) return;
        const int64_t first =
            std::max<int64_t>(0, static_cast<int64_t>(std::ceil(z - waveletRadius_)));
        const int64_t last =
            std::min<int64_t>(n - 1, static_cast<int64_t>(std::floor(z + waveletRadius_)));
        for (int64_t k = first; k <= last; ++k) {
            const double position =
                (static_cast<double>(k) - z + waveletRadius_) * kWaveletSubsamples;
            const auto index = static_cast<std::size_t>(position);
            const double t = position - static_cast<double>(index);
            const double w = wavelet_[index] * (1.0 - t) + wavelet_[index + 1] * t;
            out[k] += static_cast<float>(coefficient * w);
        }
    };
    for (std::size_t k = 0; k < interfaces_.size(); ++k) {
        const Interface& f = interfaces_[k];
        // Gentle lateral amplitude variation, different for every reflector.
        const double modulation =
            1.0 + 0.15 * std::sin(2.0 * kPi * (1.1 * u + 0.7 * v) + 0.9 * static_cast<double>(k));
        addSpike(depthOf(f.level, static_cast<double>(il), static_cast<double>(xl)),
                 f.coefficient * modulation);
    }
    double top, base;
    if (channelAt(il, xl, top, base)) {
        addSpike(top, -0.14 * kAmplitudeScale);  // low-impedance fill: a trough on top
        addSpike(base, 0.11 * kAmplitudeScale);  // and a peak at its base
    }
}

void SyntheticModel::fill(Volume& volume, const ProgressCallback& progress) const {
    if (volume.shape() != spec_.shape || volume.type() != VoxelType::Float32)
        throw Error("synthetic volume must be float32 of the model's shape");
    const VolumeShape s = spec_.shape;
    const int64_t traces = s.traceCount();
    float* voxels = volume.mutableF32();
    // Progress is reported from the calling thread only (between batches of chunks), so that a
    // GUI callback never runs on a worker thread.
    const int64_t chunks = std::min<int64_t>(traces, 512);
    const int64_t batch = 32;
    std::vector<double> sumSquares(static_cast<std::size_t>(chunks), 0.0);
    for (int64_t first = 0; first < chunks; first += batch) {
        parallelFor(first, std::min(chunks, first + batch), [&](int64_t c) {
            double sum = 0.0;
            for (int64_t t = traces * c / chunks; t < traces * (c + 1) / chunks; ++t) {
                float* trace = voxels + t * s.samples;
                cleanTrace(t / s.crosslines, t % s.crosslines, trace);
                for (int64_t k = 0; k < s.samples; ++k) sum += double(trace[k]) * trace[k];
            }
            sumSquares[static_cast<std::size_t>(c)] = sum;
        });
        if (!reportProgress(progress,
                            0.8 * double(std::min(chunks, first + batch)) / double(chunks)))
            throw Cancelled();
    }
    if (spec_.snr > 0.0) {
        double total = 0.0;
        for (double v : sumSquares) total += v;
        const double signalRms = std::sqrt(total / static_cast<double>(s.voxelCount()));
        const double sigma = signalRms / spec_.snr;
        parallelFor(0, traces, [&](int64_t t) {
            SplitMix64 rng{(spec_.seed + 0x51ED27u) * 0x9E3779B97F4A7C15ull ^
                           static_cast<uint64_t>(t + 1) * 0xD1B54A32D192ED03ull};
            float* trace = voxels + t * s.samples;
            for (int64_t k = 0; k < s.samples; ++k)
                trace[k] += static_cast<float>(sigma * rng.gaussian());
        });
    }
    reportProgress(progress, 0.9);
}

double SyntheticModel::noiseSigma(const ProgressCallback& progress) const {
    if (spec_.snr <= 0.0) return 0.0;
    const VolumeShape s = spec_.shape;
    const int64_t traces = s.traceCount();
    // The chunks, their order and their sums are fill()'s, so that sigma is the same double.
    const int64_t chunks = std::min<int64_t>(traces, 512);
    const int64_t batch = 32;
    std::vector<double> sumSquares(static_cast<std::size_t>(chunks), 0.0);
    for (int64_t first = 0; first < chunks; first += batch) {
        parallelFor(first, std::min(chunks, first + batch), [&](int64_t c) {
            std::vector<float> trace(static_cast<std::size_t>(s.samples));
            double sum = 0.0;
            for (int64_t t = traces * c / chunks; t < traces * (c + 1) / chunks; ++t) {
                cleanTrace(t / s.crosslines, t % s.crosslines, trace.data());
                for (int64_t k = 0; k < s.samples; ++k) sum += double(trace[k]) * trace[k];
            }
            sumSquares[static_cast<std::size_t>(c)] = sum;
        });
        if (!reportProgress(progress, double(std::min(chunks, first + batch)) / double(chunks)))
            throw Cancelled();
    }
    double total = 0.0;
    for (double v : sumSquares) total += v;
    return std::sqrt(total / static_cast<double>(s.voxelCount())) / spec_.snr;
}

void SyntheticModel::trace(int64_t il, int64_t xl, double sigma, float* out) const {
    const VolumeShape s = spec_.shape;
    cleanTrace(il, xl, out);
    if (spec_.snr <= 0.0) return;
    const int64_t t = il * s.crosslines + xl;
    SplitMix64 rng{(spec_.seed + 0x51ED27u) * 0x9E3779B97F4A7C15ull ^
                   static_cast<uint64_t>(t + 1) * 0xD1B54A32D192ED03ull};
    for (int64_t k = 0; k < s.samples; ++k) out[k] += static_cast<float>(sigma * rng.gaussian());
}

std::vector<TrueHorizon> SyntheticModel::trueHorizons() const {
    const VolumeShape s = spec_.shape;
    std::vector<TrueHorizon> horizons;
    for (int k = 0; k < horizonCount(); ++k) {
        TrueHorizon h;
        h.name = "horizon_" + std::to_string(k + 1);
        h.depth.resize(static_cast<std::size_t>(s.traceCount()));
        h.block.resize(static_cast<std::size_t>(s.traceCount()));
        parallelFor(0, s.inlines, [&](int64_t il) {
            for (int64_t xl = 0; xl < s.crosslines; ++xl) {
                const auto t = static_cast<std::size_t>(il * s.crosslines + xl);
                double z = horizonDepth(k, il, xl);
                if (std::isfinite(z) && (z < 0.0 || z > static_cast<double>(s.samples - 1)))
                    z = std::numeric_limits<double>::quiet_NaN();
                h.depth[t] = static_cast<float>(z);
                h.block[t] = std::isfinite(z)
                                 ? faultBlock(static_cast<double>(il), static_cast<double>(xl), z)
                                 : 0;
            }
        });
        horizons.push_back(std::move(h));
    }
    return horizons;
}

std::vector<TrackSeed> seedsPerFaultBlock(const TrueHorizon& truth, int64_t crosslines,
                                          double offset) {
    std::map<int, std::array<double, 3>> sums;  // block → Σ il, Σ xl, count
    for (std::size_t t = 0; t < truth.depth.size(); ++t)
        if (std::isfinite(truth.depth[t])) {
            auto& s = sums[truth.block[t]];
            s[0] += double(int64_t(t) / crosslines);
            s[1] += double(int64_t(t) % crosslines);
            s[2] += 1.0;
        }
    std::vector<TrackSeed> seeds;
    for (const auto& [block, s] : sums) {
        if (s[2] < 100) continue;
        const double ci = s[0] / s[2], cx = s[1] / s[2];
        double best = std::numeric_limits<double>::infinity();
        TrackSeed seed;
        for (std::size_t t = 0; t < truth.depth.size(); ++t) {
            if (!std::isfinite(truth.depth[t]) || truth.block[t] != block) continue;
            const double il = double(int64_t(t) / crosslines), xl = double(int64_t(t) % crosslines);
            const double d = (il - ci) * (il - ci) + (xl - cx) * (xl - cx);
            if (d < best) {
                best = d;
                seed = {int64_t(il), int64_t(xl), std::round(truth.depth[t]) + offset};
            }
        }
        seeds.push_back(seed);
    }
    return seeds;
}

Horizon toHorizon(const TrueHorizon& truth, const Survey& survey) {
    Horizon h = makeHorizon(survey, truth.name, HorizonEvent::Peak);
    checkGridMatchesSurvey(h.grid, survey, truth.name);
    for (std::size_t t = 0; t < truth.depth.size() && t < h.grid.z.size(); ++t)
        if (std::isfinite(truth.depth[t])) {
            h.grid.z[t] = static_cast<float>(survey.z.valueAt(truth.depth[t]));
            h.grid.cells[t] = HorizonCell::Tracked;
        }
    return h;
}

void writeSyntheticDataset(const SyntheticModel& model, const std::filesystem::path& target,
                           const SyntheticOutput& output, const ProgressCallback& progress) {
    DatasetWriter dataset(target, output.existing);
    dataset.write([&] {
        const std::filesystem::path& folder = dataset.folder();
        const SyntheticSpec& spec = model.spec();
        const Survey survey = model.survey();
        auto scaled = [&](double from, double to) -> ProgressCallback {
            if (!progress) return {};
            return [=](double f) { return progress(from + (to - from) * f); };
        };
        if (output.store) {
            // Inline by inline, never the cube: sigma first, then each inline's traces. Both
            // once the store exists, so that its space is reserved before anything is computed.
            const int64_t crosslines = spec.shape.crosslines, samples = spec.shape.samples;
            std::vector<float> line(static_cast<std::size_t>(crosslines * samples));
            writeStoreFromInlines(
                survey, dataset.storePath(), output.format, output.quantize, output.storeOptions,
                folder,
                [&](const std::function<void(const float*)>& deliver,
                    const ProgressCallback& inlineProgress) {
                    const double sigma = model.noiseSigma(scaled(0.0, 0.3));
                    for (int64_t il = 0; il < spec.shape.inlines; ++il) {
                        parallelFor(0, crosslines, [&](int64_t xl) {
                            model.trace(il, xl, sigma, line.data() + xl * samples);
                        });
                        deliver(line.data());
                        if (!reportProgress(inlineProgress,
                                            double(il + 1) / double(spec.shape.inlines)))
                            throw Cancelled();
                    }
                },
                scaled(0.3, 0.95));
        } else if (output.format == VoxelType::Float32) {
            VolumeFileWriter writer(dataset.volumePath(), spec.shape, VoxelType::Float32);
            model.fill(writer.volume(), scaled(0.0, 0.85));
            writer.commit(scaled(0.85, 0.95));
        } else {
            VolumeFileWriter staging(folder / ".staging-float32.pvol", spec.shape,
                                     VoxelType::Float32);
            model.fill(staging.volume(), scaled(0.0, 0.75));
            const VolumeStatistics stats = computeStatistics(staging.volume());
            const auto [lo, hi] = quantizeRange(stats, output.quantize);
            VolumeFileWriter writer(dataset.volumePath(), spec.shape, VoxelType::UInt8,
                                    ValueMapping{lo, (hi - lo) / 255.0});
            const Volume quantised = quantizeToUInt8(staging.volume(), stats, output.quantize);
            std::memcpy(writer.volume().mutableData(), quantised.data(), quantised.byteSize());
            writer.commit(scaled(0.85, 0.95));
        }
        saveSurvey(dataset.surveyPath(), survey);

        nlohmann::json meta;
        meta["generator"] = "penumbra synth";
        meta["seed"] = spec.seed;
        meta["snr"] = spec.snr;
        meta["shape"] = {spec.shape.inlines, spec.shape.crosslines, spec.shape.samples};
        meta["peak_frequency_hz"] = spec.peakFrequencyHz;
        meta["sample_interval_ms"] = spec.sampleIntervalMs;
        meta["format"] = toString(output.format);
        if (output.store) meta["volume"] = kStoreFileName;
        for (const auto& f : model.faults())
            meta["faults"].push_back({{"normal_il", f.normalIl},
                                      {"normal_xl", f.normalXl},
                                      {"offset_traces", f.offset},
                                      {"dip_traces_per_sample", f.dipTracesPerSample},
                                      {"throw_samples", f.throwSamples}});
        for (const auto& h : model.trueHorizons()) {
            HorizonTextOptions text;
            text.zAs = HorizonZ::Samples;
            text.header = false;  // plain "IL XL Z" lines
            writeHorizonText(folder / (h.name + ".txt"), toHorizon(h, survey), survey, text);
            meta["horizons"].push_back({{"name", h.name},
                                        {"file", h.name + ".txt"},
                                        {"event", "peak"},
                                        {"z_unit", "samples"}});
        }
        writeFileAtomically(folder / "synthetic.json", meta.dump(2) + "\n");
        dataset.commit("penumbra synth --seed " + std::to_string(spec.seed));
    });
    reportProgress(progress, 1.0);
}

}  // namespace penumbra
