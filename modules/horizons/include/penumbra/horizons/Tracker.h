#pragma once

#include "penumbra/data/Export.h"

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "penumbra/core/Progress.h"
#include "penumbra/horizons/Horizon.h"
#include "penumbra/volume/Volume.h"

namespace penumbra {

// One acceptance level of the tracker. A neighbour is accepted when the waveform correlation with
// the trace it was reached from is at least minCorrelation and its event amplitude differs from
// its seed's by at most maxAmplitudeChange (relative).
struct PENUMBRA_DATA_EXPORT TrackerStage {
    double minCorrelation = 0.8;
    double maxAmplitudeChange = 0.5;
};

struct PENUMBRA_DATA_EXPORT TrackerParams {
    HorizonEvent event = HorizonEvent::Peak;
    int searchWindow = 3;             // ±N samples around the neighbour's time
    int correlationWindow = 7;        // ±W samples compared between the two traces
    double minCorrelation = 0.85;     // final (loosest) stage
    double maxAmplitudeChange = 0.5;  // final (loosest) stage
    // Stepwise growth: this many stages, from strict to the final thresholds. Stage s of S uses
    // correlation 1 − (1 − min)·(s + 1)/S and amplitude change max·(s + 1)/S, so that the horizon
    // grows where it is confident first and only then into the harder areas.
    int stages = 2;
    bool diagonalNeighbours = false;  // 8- instead of 4-connected growth

    std::vector<TrackerStage> stageList() const;
    bool operator==(const TrackerParams&) const = default;
};

// A seed in volume indices: 0-based inline and crossline, Z as a (fractional) sample index.
struct PENUMBRA_DATA_EXPORT TrackSeed {
    int64_t il = 0;
    int64_t xl = 0;
    double z = 0.0;
};

// An event found on one trace: its refined time (sample index) and strength (the amplitude at a
// peak or trough, the slope across a zero crossing, both positive for the chosen event).
struct PENUMBRA_DATA_EXPORT TraceEvent {
    double z = 0.0;
    double strength = 0.0;
};

// The chosen event nearest to z within ±window samples on one trace, refined to sub-sample
// accuracy (a parabola through the three samples around a peak or trough; linear interpolation
// across a zero crossing). None if the window holds no such event.
PENUMBRA_DATA_EXPORT std::optional<TraceEvent> snapToEvent(const Volume& volume, int64_t il,
                                                           int64_t xl, double z, HorizonEvent event,
                                                           int window);

// Why the growth stopped: the untracked neighbours of the tracked traces in the last round, by
// the furthest test each reached (all zero when the horizon covers the whole survey).
struct PENUMBRA_DATA_EXPORT TrackStop {
    int64_t noEvent = 0;          // no event of the kind within the search window
    int64_t amplitudeChange = 0;  // events, but their amplitude differs too much from the seed's
    int64_t lowCorrelation = 0;   // amplitude ok, waveform correlation below the minimum
    double bestRejectedCorrelation = -2.0;  // the highest correlation among those
    int64_t total() const { return noEvent + amplitudeChange + lowCorrelation; }
};

struct PENUMBRA_DATA_EXPORT TrackResult {
    std::vector<float> z;  // per trace, sample index; NaN where not tracked
    std::vector<HorizonCell> cells;
    std::vector<int64_t> acceptedPerStage;
    int64_t seedsUsed = 0;
    std::vector<std::size_t> rejectedSeeds;  // indices of seeds with no event in their window
    TrackStop stop;
};

// Breadth-first growth from the seeds over the volume's IL/XL grid (level-synchronous: every
// round accepts the untracked neighbours of the previous round's traces, each from the best of its
// tracked neighbours). The result does not depend on the thread count. Throws penumbra::Cancelled
// when progress returns false.
PENUMBRA_DATA_EXPORT TrackResult trackHorizon(const Volume& volume,
                                              std::span<const TrackSeed> seeds,
                                              const TrackerParams& params,
                                              const ProgressCallback& progress = {},
                                              int threads = 0);

// Survey-level convenience: tracks from the horizon's seeds (line numbers, survey Z) and replaces
// its grid (Z in survey units). Cells the tracker did not reach become undefined.
PENUMBRA_DATA_EXPORT TrackResult trackHorizon(Horizon& horizon, const Volume& volume,
                                              const Survey& survey, const TrackerParams& params,
                                              const ProgressCallback& progress = {},
                                              int threads = 0);

}  // namespace penumbra
