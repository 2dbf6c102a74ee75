#include "penumbra/horizons/Tracker.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "penumbra/core/Error.h"
#include "penumbra/core/Parallel.h"

namespace penumbra {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Reads runs of samples of one trace as amplitudes, clamping indices to the trace so that windows
// may hang over its ends (events there are rejected by index, not by the repeated samples).
class TraceReader {
  public:
    explicit TraceReader(const Volume& volume) : volume_(volume), shape_(volume.shape()) {
        if (volume.type() == VoxelType::UInt8) table_ = volume.codeAmplitudes();
    }

    int64_t samples() const { return shape_.samples; }

    void read(int64_t il, int64_t xl, int64_t first, int count, float* out) const {
        const int64_t base = (il * shape_.crosslines + xl) * shape_.samples;
        const int64_t last = shape_.samples - 1;
        if (volume_.type() == VoxelType::Float32) {
            const float* trace = volume_.f32() + base;
            if (first >= 0 && first + count - 1 <= last) {
                std::copy(trace + first, trace + first + count, out);
                return;
            }
            for (int i = 0; i < count; ++i) out[i] = trace[std::clamp<int64_t>(first + i, 0, last)];
        } else {
            const uint8_t* trace = volume_.u8() + base;
            for (int i = 0; i < count; ++i)
                out[i] = table_[trace[std::clamp<int64_t>(first + i, 0, last)]];
        }
    }

  private:
    const Volume& volume_;
    VolumeShape shape_;
    std::array<float, 256> table_{};
};

// The event of the chosen kind at buffer index j (sample first + j), if there is one. Needs
// buffer indices j − 1 .. j + 1 and trace samples k − 1 .. k + 1 to exist.
bool eventAt(const float* x, int j, HorizonEvent event, double sampleOfJ, TraceEvent& found) {
    const double a = x[j - 1], b = x[j], c = x[j + 1];
    switch (event) {
        case HorizonEvent::Peak:
        case HorizonEvent::Trough: {
            const double sign = event == HorizonEvent::Peak ? 1.0 : -1.0;
            const double l = sign * a, m = sign * b, r = sign * c;
            if (!(m > 0.0 && m >= l && m > r)) return false;
            const double curvature = l - 2.0 * m + r;  // < 0 at a strict maximum
            double offset = curvature < 0.0 ? 0.5 * (l - r) / curvature : 0.0;
            offset = std::clamp(offset, -0.5, 0.5);
            found.z = sampleOfJ + offset;
            found.strength = m - 0.25 * (l - r) * offset;
            return true;
        }
        case HorizonEvent::ZeroCrossingUp:
            if (!(b < 0.0 && c >= 0.0)) return false;
            found.z = sampleOfJ + b / (b - c);
            found.strength = c - b;
            return true;
        case HorizonEvent::ZeroCrossingDown:
            if (!(b > 0.0 && c <= 0.0)) return false;
            found.z = sampleOfJ + b / (b - c);
            found.strength = b - c;
            return true;
    }
    return false;
}

// Zero-mean normalised cross-correlation of two runs of n samples.
double correlation(const float* a, const float* b, int n) {
    double ma = 0.0, mb = 0.0;
    for (int i = 0; i < n; ++i) {
        ma += a[i];
        mb += b[i];
    }
    ma /= n;
    mb /= n;
    double ab = 0.0, aa = 0.0, bb = 0.0;
    for (int i = 0; i < n; ++i) {
        const double da = a[i] - ma, db = b[i] - mb;
        ab += da * db;
        aa += da * da;
        bb += db * db;
    }
    return aa > 0.0 && bb > 0.0 ? ab / std::sqrt(aa * bb) : 0.0;
}

// Why a neighbour was not accepted, the furthest test it reached (larger: closer to accepted).
enum class Rejection : uint8_t { None, NoEvent, Amplitude, Correlation };

struct Candidate {
    bool accepted = false;
    float z = kNaN;
    int32_t origin = -1;
    Rejection rejection = Rejection::None;
    double bestRejectedCorrelation = -2.0;
};

// What one round needs to evaluate a neighbour.
struct TrackerState {
    const TraceReader& reader;
    const TrackerParams& params;
    int64_t inlines, crosslines;
    std::vector<float>& z;
    std::vector<HorizonCell>& cells;
    std::vector<int32_t>& origin;
    const std::vector<double>& seedStrength;
};

// Evaluates trace `target` from one tracked neighbour `source`; updates best if it is better.
void evaluate(const TrackerState& s, const TrackerStage& stage, std::size_t source,
              int64_t targetIl, int64_t targetXl, Candidate& best, double& bestCorrelation,
              double& bestShift) {
    const int N = s.params.searchWindow, W = s.params.correlationWindow;
    const int64_t sourceIl = static_cast<int64_t>(source) / s.crosslines;
    const int64_t sourceXl = static_cast<int64_t>(source) % s.crosslines;
    const double sourceZ = s.z[source];
    const auto centre = static_cast<int64_t>(std::lround(sourceZ));
    const int64_t lastSample = s.reader.samples() - 1;

    constexpr int kMaxWindow = 256;
    float reference[2 * kMaxWindow + 1];
    float target[2 * (2 * kMaxWindow + 1) + 8];
    const int referenceCount = 2 * W + 1;
    s.reader.read(sourceIl, sourceXl, centre - W, referenceCount, reference);
    const int64_t first = centre - N - W - 2;
    const int targetCount = 2 * (N + W + 2) + 1;
    s.reader.read(targetIl, targetXl, first, targetCount, target);

    const double seed = s.seedStrength[static_cast<std::size_t>(s.origin[source])];
    for (int64_t k = std::max<int64_t>(1, centre - N);
         k <= std::min<int64_t>(lastSample - 1, centre + N); ++k) {
        const int j = static_cast<int>(k - first);
        TraceEvent event;
        if (!eventAt(target, j, s.params.event, static_cast<double>(k), event)) continue;
        if (std::abs(event.strength - seed) > stage.maxAmplitudeChange * std::abs(seed)) {
            best.rejection = std::max(best.rejection, Rejection::Amplitude);
            continue;
        }
        // Compare the waveforms aligned on the events: the target is resampled (linearly) at the
        // reference's samples shifted by the event's time difference. Rounding both to whole
        // samples instead would misalign them by up to a sample where the event crosses a
        // half-sample, enough to break the correlation of a narrow wavelet.
        const double shiftSamples = event.z - sourceZ;
        float aligned[2 * kMaxWindow + 1];
        bool inside = true;
        for (int i = 0; i < referenceCount && inside; ++i) {
            const double at =
                static_cast<double>(centre - W + i) + shiftSamples - static_cast<double>(first);
            const auto lo = static_cast<int>(std::floor(at));
            if (lo < 0 || lo + 1 >= targetCount)
                inside = false;
            else {
                const double f = at - lo;
                aligned[i] = static_cast<float>(target[lo] * (1.0 - f) + target[lo + 1] * f);
            }
        }
        if (!inside) continue;
        const double r = correlation(reference, aligned, referenceCount);
        if (r < stage.minCorrelation) {
            best.rejection = Rejection::Correlation;
            best.bestRejectedCorrelation = std::max(best.bestRejectedCorrelation, r);
            continue;
        }
        const double shift = std::abs(event.z - sourceZ);
        if (r > bestCorrelation || (r == bestCorrelation && shift < bestShift)) {
            bestCorrelation = r;
            bestShift = shift;
            best.accepted = true;
            best.z = static_cast<float>(event.z);
            best.origin = s.origin[source];
        }
    }
}

// The amplitude a seed's horizon is held to: the median event strength over the seed's 3 × 3
// traces (the event nearest to the seed's time on each), so that noise on the one picked trace
// does not set the bar for the whole horizon.
double referenceStrength(const Volume& volume, int64_t il, int64_t xl, const TraceEvent& atSeed,
                         const TrackerParams& params) {
    std::vector<double> strengths{atSeed.strength};
    for (int64_t di = -1; di <= 1; ++di)
        for (int64_t dx = -1; dx <= 1; ++dx) {
            if (di == 0 && dx == 0) continue;
            const auto e = snapToEvent(volume, il + di, xl + dx, atSeed.z, params.event, 1);
            if (e) strengths.push_back(e->strength);
        }
    std::nth_element(strengths.begin(), strengths.begin() + strengths.size() / 2, strengths.end());
    return strengths[strengths.size() / 2];
}

}  // namespace

std::vector<TrackerStage> TrackerParams::stageList() const {
    const int count = std::max(1, stages);
    std::vector<TrackerStage> list;
    for (int s = 0; s < count; ++s) {
        const double f = static_cast<double>(s + 1) / count;
        list.push_back({1.0 - (1.0 - minCorrelation) * f, maxAmplitudeChange * f});
    }
    return list;
}

std::optional<TraceEvent> snapToEvent(const Volume& volume, int64_t il, int64_t xl, double z,
                                      HorizonEvent event, int window) {
    const VolumeShape shape = volume.shape();
    if (il < 0 || xl < 0 || il >= shape.inlines || xl >= shape.crosslines || !std::isfinite(z))
        return std::nullopt;
    window = std::clamp(window, 0, 256);
    const TraceReader reader(volume);
    const auto centre = static_cast<int64_t>(std::lround(z));
    const int64_t first = centre - window - 1;
    std::vector<float> buffer(static_cast<std::size_t>(2 * window + 3));
    reader.read(il, xl, first, static_cast<int>(buffer.size()), buffer.data());
    std::optional<TraceEvent> best;
    for (int64_t k = std::max<int64_t>(1, centre - window);
         k <= std::min<int64_t>(shape.samples - 2, centre + window); ++k) {
        TraceEvent found;
        if (!eventAt(buffer.data(), static_cast<int>(k - first), event, static_cast<double>(k),
                     found))
            continue;
        if (!best || std::abs(found.z - z) < std::abs(best->z - z)) best = found;
    }
    return best;
}

TrackResult trackHorizon(const Volume& volume, std::span<const TrackSeed> seeds,
                         const TrackerParams& params, const ProgressCallback& progress,
                         int threads) {
    if (volume.empty()) throw Error("cannot track a horizon: no volume is loaded");
    if (params.searchWindow < 1 || params.searchWindow > 64)
        throw Error("tracker search window must be 1–64 samples");
    if (params.correlationWindow < 1 || params.correlationWindow > 64)
        throw Error("tracker correlation window must be 1–64 samples");
    if (!(params.minCorrelation >= -1.0 && params.minCorrelation <= 1.0))
        throw Error("tracker correlation threshold must be in [-1, 1]");
    if (!(params.maxAmplitudeChange >= 0.0))
        throw Error("tracker amplitude change must not be negative");

    const VolumeShape shape = volume.shape();
    const int64_t traces = shape.traceCount();
    TrackResult result;
    result.z.assign(static_cast<std::size_t>(traces), kNaN);
    result.cells.assign(static_cast<std::size_t>(traces), HorizonCell::Undefined);
    std::vector<int32_t> origin(static_cast<std::size_t>(traces), -1);
    std::vector<double> seedStrength;
    const TraceReader reader(volume);

    std::vector<std::size_t> frontier;
    for (std::size_t i = 0; i < seeds.size(); ++i) {
        const TrackSeed& seed = seeds[i];
        const auto event =
            snapToEvent(volume, seed.il, seed.xl, seed.z, params.event, params.searchWindow);
        const std::size_t t = static_cast<std::size_t>(seed.il * shape.crosslines + seed.xl);
        if (!event || result.cells[t] != HorizonCell::Undefined) {
            result.rejectedSeeds.push_back(i);
            continue;
        }
        result.z[t] = static_cast<float>(event->z);
        result.cells[t] = HorizonCell::Seed;
        origin[t] = static_cast<int32_t>(seedStrength.size());
        seedStrength.push_back(referenceStrength(volume, seed.il, seed.xl, *event, params));
        frontier.push_back(t);
    }
    result.seedsUsed = static_cast<int64_t>(seedStrength.size());

    const TrackerState state{reader,   params,       shape.inlines, shape.crosslines,
                             result.z, result.cells, origin,        seedStrength};
    static constexpr int kOffsets[8][2] = {{-1, 0},  {1, 0},  {0, -1}, {0, 1},
                                           {-1, -1}, {-1, 1}, {1, -1}, {1, 1}};
    const int neighbourCount = params.diagonalNeighbours ? 8 : 4;
    std::vector<uint32_t> mark(static_cast<std::size_t>(traces), 0);
    // Why each neighbour of the tracked traces was turned down in the last stage (TrackStop).
    std::vector<Rejection> rejection(static_cast<std::size_t>(traces), Rejection::None);
    std::vector<double> rejectedCorrelation(static_cast<std::size_t>(traces), -2.0);
    uint32_t round = 0;
    std::vector<std::size_t> candidates;
    std::vector<Candidate> outcome;
    int64_t defined = result.seedsUsed;

    const auto stages = params.stageList();
    for (std::size_t stageIndex = 0; stageIndex < stages.size(); ++stageIndex) {
        const TrackerStage& stage = stages[stageIndex];
        int64_t accepted = 0;
        if (stageIndex > 0) {  // later stages restart from every tracked trace
            frontier.clear();
            for (int64_t t = 0; t < traces; ++t)
                if (result.cells[static_cast<std::size_t>(t)] != HorizonCell::Undefined)
                    frontier.push_back(static_cast<std::size_t>(t));
        }
        while (!frontier.empty()) {
            ++round;
            candidates.clear();
            for (std::size_t f : frontier) {
                const int64_t il = static_cast<int64_t>(f) / shape.crosslines,
                              xl = static_cast<int64_t>(f) % shape.crosslines;
                for (int n = 0; n < neighbourCount; ++n) {
                    const int64_t nil = il + kOffsets[n][0], nxl = xl + kOffsets[n][1];
                    if (nil < 0 || nxl < 0 || nil >= shape.inlines || nxl >= shape.crosslines)
                        continue;
                    const auto t = static_cast<std::size_t>(nil * shape.crosslines + nxl);
                    if (result.cells[t] != HorizonCell::Undefined || mark[t] == round) continue;
                    mark[t] = round;
                    candidates.push_back(t);
                }
            }
            // In memory order: neighbouring candidates share cache lines and the prefetcher.
            std::sort(candidates.begin(), candidates.end());
            outcome.assign(candidates.size(), Candidate{});
            // Every candidate is judged against traces tracked in earlier rounds only, so the
            // order of evaluation (and the thread count) cannot change the result.
            auto judge = [&](int64_t c) {
                const std::size_t t = candidates[static_cast<std::size_t>(c)];
                const int64_t il = static_cast<int64_t>(t) / shape.crosslines,
                              xl = static_cast<int64_t>(t) % shape.crosslines;
                double bestCorrelation = -2.0, bestShift = 1e30;
                Candidate& best = outcome[static_cast<std::size_t>(c)];
                for (int n = 0; n < neighbourCount; ++n) {
                    const int64_t sil = il + kOffsets[n][0], sxl = xl + kOffsets[n][1];
                    if (sil < 0 || sxl < 0 || sil >= shape.inlines || sxl >= shape.crosslines)
                        continue;
                    const auto source = static_cast<std::size_t>(sil * shape.crosslines + sxl);
                    if (result.cells[source] == HorizonCell::Undefined) continue;
                    evaluate(state, stage, source, il, xl, best, bestCorrelation, bestShift);
                }
                if (!best.accepted && best.rejection == Rejection::None)
                    best.rejection = Rejection::NoEvent;
            };
            const int64_t count = static_cast<int64_t>(candidates.size());
            constexpr int64_t kSerialBelow = 256;
            if (count < kSerialBelow || threads == 1) {
                for (int64_t c = 0; c < count; ++c) judge(c);
            } else {
                const int64_t chunks = std::min<int64_t>(64, count / 256);
                parallelFor(
                    0, chunks,
                    [&](int64_t chunk) {
                        for (int64_t c = count * chunk / chunks; c < count * (chunk + 1) / chunks;
                             ++c)
                            judge(c);
                    },
                    threads);
            }
            frontier.clear();
            const bool lastStage = stageIndex + 1 == stages.size();
            for (std::size_t c = 0; c < candidates.size(); ++c) {
                if (lastStage && !outcome[c].accepted) {
                    // A later round may still reach it from another neighbour: counted at the end.
                    rejection[candidates[c]] = outcome[c].rejection;
                    rejectedCorrelation[candidates[c]] = outcome[c].bestRejectedCorrelation;
                }
                if (!outcome[c].accepted) continue;
                const std::size_t t = candidates[c];
                result.z[t] = outcome[c].z;
                result.cells[t] = HorizonCell::Tracked;
                origin[t] = outcome[c].origin;
                frontier.push_back(t);
            }
            accepted += static_cast<int64_t>(frontier.size());
            defined += static_cast<int64_t>(frontier.size());
            const double fraction =
                (static_cast<double>(stageIndex) + static_cast<double>(defined) / traces) /
                stages.size();
            if (!reportProgress(progress, std::min(1.0, fraction))) throw Cancelled();
        }
        result.acceptedPerStage.push_back(accepted);
    }
    for (std::size_t t = 0; t < rejection.size(); ++t) {
        if (result.cells[t] != HorizonCell::Undefined) continue;
        TrackStop& stop = result.stop;
        switch (rejection[t]) {
            case Rejection::None:
                break;
            case Rejection::NoEvent:
                ++stop.noEvent;
                break;
            case Rejection::Amplitude:
                ++stop.amplitudeChange;
                break;
            case Rejection::Correlation:
                ++stop.lowCorrelation;
                stop.bestRejectedCorrelation =
                    std::max(stop.bestRejectedCorrelation, rejectedCorrelation[t]);
                break;
        }
    }
    reportProgress(progress, 1.0);
    return result;
}

TrackResult trackHorizon(Horizon& horizon, const Volume& volume, const Survey& survey,
                         const TrackerParams& params, const ProgressCallback& progress,
                         int threads) {
    const VolumeShape shape = volume.shape();
    if (shape.inlines != survey.inlines.count() || shape.crosslines != survey.crosslines.count() ||
        shape.samples != survey.z.count)
        throw Error("the volume does not match the survey geometry");
    std::vector<TrackSeed> seeds;
    std::vector<std::size_t> seedIndex;  // seeds[i] came from horizon.seeds[seedIndex[i]]
    std::vector<std::size_t> outside;
    for (std::size_t i = 0; i < horizon.seeds.size(); ++i) {
        const HorizonPick& p = horizon.seeds[i];
        const auto il = static_cast<int64_t>(std::lround(survey.inlines.indexOf(p.il)));
        const auto xl = static_cast<int64_t>(std::lround(survey.crosslines.indexOf(p.xl)));
        const double z = survey.z.indexOf(p.z);
        if (il < 0 || xl < 0 || il >= shape.inlines || xl >= shape.crosslines ||
            !(z >= 0.0 && z <= shape.samples - 1.0)) {
            outside.push_back(i);
            continue;
        }
        seeds.push_back({il, xl, z});
        seedIndex.push_back(i);
    }
    TrackerParams p = params;
    p.event = horizon.event;
    TrackResult result = trackHorizon(volume, seeds, p, progress, threads);
    for (auto& r : result.rejectedSeeds) r = seedIndex[r];
    result.rejectedSeeds.insert(result.rejectedSeeds.end(), outside.begin(), outside.end());
    std::sort(result.rejectedSeeds.begin(), result.rejectedSeeds.end());

    HorizonGrid grid(shape.inlines, shape.crosslines);
    for (std::size_t t = 0; t < result.z.size(); ++t) {
        if (result.cells[t] == HorizonCell::Undefined) continue;
        grid.z[t] = static_cast<float>(survey.z.valueAt(result.z[t]));
        grid.cells[t] = result.cells[t];
    }
    horizon.grid = std::move(grid);
    return result;
}

}  // namespace penumbra
