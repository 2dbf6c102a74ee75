#pragma once

#include "penumbra/data/Export.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string_view>

#include "penumbra/core/Progress.h"
#include "penumbra/seismic/Dataset.h"
#include "penumbra/store/Hdf5Store.h"
#include "penumbra/survey/Survey.h"
#include "penumbra/volume/Volume.h"

namespace penumbra {

// Seismic attributes: new float32 volumes computed trace by trace (or over a trace's 3 × 3
// neighbourhood) from a survey's amplitudes. The exact definitions, edges and no-data handling
// are docs/attributes.md; FFTW does every Fourier transform.
enum class AttributeKind { Envelope, Phase, Frequency, CosinePhase, Rms, Semblance };

// The command line's names: envelope, phase, frequency, cosphase, rms, semblance.
PENUMBRA_DATA_EXPORT const char* toString(AttributeKind kind);
PENUMBRA_DATA_EXPORT std::optional<AttributeKind> attributeKindFromString(std::string_view name);
// What an interpreter calls it ("Instantaneous frequency") and its values' unit ("Hz", "degrees";
// empty where it has none) on a survey of `domain`.
PENUMBRA_DATA_EXPORT const char* attributeTitle(AttributeKind kind);
PENUMBRA_DATA_EXPORT const char* attributeUnit(AttributeKind kind, ZDomain domain);
// RMS amplitude and semblance take a window of ±window samples; the others take none.
inline bool usesWindow(AttributeKind kind) {
    return kind == AttributeKind::Rms || kind == AttributeKind::Semblance;
}
inline constexpr int kDefaultAttributeWindow = 5;
inline constexpr int kMaxAttributeWindow = 1000;

struct PENUMBRA_DATA_EXPORT AttributeParams {
    AttributeKind kind = AttributeKind::Envelope;
    int window = kDefaultAttributeWindow;  // ± samples (RMS, semblance)
    // The sample interval in the unit frequency is per: seconds (Hz) for a time survey,
    // kilometres or kilofeet for a depth survey (attributeSampleInterval).
    double sampleInterval = 0.004;
    int threads = 0;  // 0: one per core
};
PENUMBRA_DATA_EXPORT double attributeSampleInterval(const ZAxis& z);
// Throws penumbra::Error for a window outside [1, kMaxAttributeWindow] (where used), a sample
// interval that is not a positive finite number, or negative threads.
PENUMBRA_DATA_EXPORT void checkAttributeParams(const AttributeParams& params);

// The streaming form, which everything else calls: reads the input's amplitudes (NaN and
// infinity are no data) in slabs of at most slabInlines inlines, with one more inline on either
// side for semblance, and hands each output inline (crosslines × samples, survey order) to
// `write`, in order. Memory: about (2 · slabInlines + 2) inlines, plus one trace's transforms per
// thread. `progress` runs 0 → 1; returning false throws penumbra::Cancelled.
using InlineRead = std::function<void(int64_t first, int64_t count, float* amplitudes)>;
using InlineWrite = std::function<void(const float* values)>;
PENUMBRA_DATA_EXPORT void streamAttribute(const VolumeShape& shape, const AttributeParams& params,
                                          int64_t slabInlines, const InlineRead& read,
                                          const InlineWrite& write,
                                          const ProgressCallback& progress = {});

// The attribute of a volume in memory (uint8 codes read as their amplitudes): a float32 volume
// of the same shape.
PENUMBRA_DATA_EXPORT Volume computeAttribute(const Volume& amplitudes,
                                             const AttributeParams& params,
                                             const ProgressCallback& progress = {});

struct PENUMBRA_DATA_EXPORT AttributeDatasetOptions {
    AttributeParams params;  // sampleInterval ≤ 0: from the survey (attributeSampleInterval)
    StoreWriteOptions store;
    ExistingDataset existing = ExistingDataset::Refuse;
    // The input and output slabs' share of memory; the store writer's brick layer comes on top.
    std::size_t slabBytes = std::size_t(512) << 20;
};

// The attribute of a dataset (a folder, .pvol or store) as a new dataset: its survey, the
// attribute as an HDF5 store (volume.h5, float32, with its levels and statistics) and
// attribute.json (kind, window, source), written whole beside `outputFolder` and swapped in
// (DatasetWriter): a cancel or failure leaves no half volume and the folder as it was. A store is
// read brick layer by layer and never whole. Returns the new store's path.
PENUMBRA_DATA_EXPORT std::filesystem::path computeAttributeDataset(
    const std::filesystem::path& source, const std::filesystem::path& outputFolder,
    const AttributeDatasetOptions& options, const ProgressCallback& progress = {});

}  // namespace penumbra
