#pragma once

#include "penumbra/data/Export.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "penumbra/core/Progress.h"
#include "penumbra/horizons/Horizon.h"
#include "penumbra/horizons/Tracker.h"
#include "penumbra/seismic/Dataset.h"
#include "penumbra/store/Hdf5Store.h"
#include "penumbra/survey/Survey.h"
#include "penumbra/volume/Statistics.h"
#include "penumbra/volume/Volume.h"

namespace penumbra {

// Parameters of the synthetic survey. Everything is a deterministic function of these.
struct PENUMBRA_DATA_EXPORT SyntheticSpec {
    VolumeShape shape{128, 128, 128};
    uint64_t seed = 1;
    double snr = 8.0;               // RMS signal / RMS noise; <= 0 means no noise
    double peakFrequencyHz = 30.0;  // Ricker wavelet
    double sampleIntervalMs = 4.0;
    int firstInline = 100;  // F3 numbering: IL100 / XL300 is the survey's first corner
    int firstCrossline = 300;
};

// A normal fault: a plane dipping towards +normal in map view. Points on the hanging-wall side
// (normal · (i, j) − offset > dipTracesPerSample · z) are displaced down by throwSamples.
struct PENUMBRA_DATA_EXPORT SyntheticFault {
    double normalIl = 1.0, normalXl = 0.0;  // unit normal in (inline index, crossline index)
    double offset = 0.0;                    // signed distance of the plane at z = 0, in traces
    double dipTracesPerSample = 0.12;       // horizontal drift of the plane per sample of depth
    double throwSamples = 8.0;

    bool hangingWall(double il, double xl, double z) const {
        return normalIl * il + normalXl * xl - offset > dipTracesPerSample * z;
    }
};

// The true position of a reflector, per trace (index il · crosslines + xl), in samples
// (fractional); NaN where the reflector is absent (in a fault gap).
struct PENUMBRA_DATA_EXPORT TrueHorizon {
    std::string name;
    std::vector<float> depth;
    std::vector<uint8_t> block;  // fault block of each trace: bit f set on fault f's hanging wall
};

class PENUMBRA_DATA_EXPORT SyntheticModel {
  public:
    explicit SyntheticModel(const SyntheticSpec& spec);

    const SyntheticSpec& spec() const { return spec_; }
    const std::vector<SyntheticFault>& faults() const { return faults_; }
    // Survey geometry: F3 Netherlands location, EPSG:23031, 25 m bins, 4 ms.
    Survey survey() const;

    // Noise-free trace at (inline index, crossline index).
    void cleanTrace(int64_t il, int64_t xl, float* out) const;
    // Depth (samples) of the major reflector k at a trace; NaN where absent.
    double horizonDepth(int k, int64_t il, int64_t xl) const;
    int horizonCount() const { return static_cast<int>(majorLevels_.size()); }
    // Fault-block bit mask at a point.
    uint8_t faultBlock(double il, double xl, double z) const;
    // Whether a trace crosses the channel, and the channel's depth range there (top, base).
    bool channelAt(int64_t il, int64_t xl, double& top, double& base) const;

    // Fills a float32 volume of spec().shape: clean signal, then noise at the chosen SNR.
    void fill(Volume& volume, const ProgressCallback& progress = {}) const;
    // The same voxels without the cube in memory, for surveys larger than it: noiseSigma() makes
    // every clean trace once for the signal's RMS (summed as fill() sums it), then trace() makes
    // any trace as fill() does, bit for bit.
    double noiseSigma(const ProgressCallback& progress = {}) const;
    void trace(int64_t il, int64_t xl, double sigma, float* out) const;
    std::vector<TrueHorizon> trueHorizons() const;

  private:
    struct Interface {
        double level;        // stratigraphic level: depth in samples before folding and faulting
        double coefficient;  // reflection coefficient (scaled amplitude)
        bool channelTop = false;
        bool channelBase = false;
    };

    double fold(double il, double xl, double level) const;
    // Depth where a level appears on a trace; NaN if it falls in a fault gap.
    double depthOf(double level, double il, double xl) const;
    double channelThickness(int64_t il, int64_t xl) const;

    SyntheticSpec spec_;
    std::vector<SyntheticFault> faults_;
    std::vector<Interface> interfaces_;
    std::vector<double> majorLevels_;
    double channelLevel_ = 0.0;
    double channelHalfWidth_ = 0.0;
    double channelMaxThickness_ = 0.0;
    double foldPhase1_ = 0.0, foldPhase2_ = 0.0, channelPhase_ = 0.0;
    std::vector<float> wavelet_;  // Ricker, sampled at integer offsets −R..R (for reference)
    int waveletRadius_ = 0;
};

// Generates the survey into a dataset folder: survey.json, volume.pvol (float32, or uint8
// quantised with the given options), horizon_<k>.txt (the format of `penumbra track`: one
// "IL XL Z" line per defined trace, Z in samples, fractional)
// and synthetic.json (the model: faults, throws, seed, SNR). The folder is written whole or not
// at all (DatasetWriter); one that holds a dataset is replaced only with ExistingDataset::Replace.
struct PENUMBRA_DATA_EXPORT SyntheticOutput {
    VoxelType format = VoxelType::Float32;
    // The HDF5 store is written streaming (the cube is never in memory); the .pvol is filled in
    // place through its mapping.
    bool store = false;
    StoreWriteOptions storeOptions;
    QuantizeOptions quantize;
    ExistingDataset existing = ExistingDataset::Refuse;
};
PENUMBRA_DATA_EXPORT void writeSyntheticDataset(const SyntheticModel& model,
                                                const std::filesystem::path& folder,
                                                const SyntheticOutput& output = {},
                                                const ProgressCallback& progress = {});

// One tracker seed per fault block of a true horizon (blocks of fewer than 100 traces, slivers at
// the survey edge, are skipped): at the block's trace nearest the block's centroid, `offset`
// samples off the truth (rounded), so that a tracker has to snap it.
PENUMBRA_DATA_EXPORT std::vector<TrackSeed> seedsPerFaultBlock(const TrueHorizon& truth,
                                                               int64_t crosslines,
                                                               double offset = 0.0);

// A true horizon as a Horizon of the survey (Z in the survey's unit, every defined trace tracked).
PENUMBRA_DATA_EXPORT Horizon toHorizon(const TrueHorizon& truth, const Survey& survey);

}  // namespace penumbra
