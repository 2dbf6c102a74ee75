#pragma once

#include "penumbra/data/Export.h"

#include <filesystem>
#include <functional>
#include <optional>

#include "penumbra/seismic/Dataset.h"
#include "penumbra/seismic/Segy.h"
#include "penumbra/store/Hdf5Store.h"

namespace penumbra {

// The volume file an import writes: Penumbra's memory-mapped .pvol (volume.pvol), or the
// bricked multi-resolution HDF5 store (volume.h5), which is written streaming. Automatic: the
// store for a cube larger than half of the machine's memory (the workspace would stream it; a
// .pvol that size would page at every frame), the .pvol otherwise (resolveVolumeFormat).
enum class VolumeFormat { Native, Hdf5, Automatic };
// What Automatic means for a cube of `shape` and `type` on a machine with `memoryBytes`
// (physical memory when 0); other formats stay as they are.
PENUMBRA_DATA_EXPORT VolumeFormat resolveVolumeFormat(VolumeFormat format, const VolumeShape& shape,
                                                      VoxelType type, double memoryBytes = 0);

struct PENUMBRA_DATA_EXPORT ImportOptions {
    SegyReadOptions read;
    VoxelType output = VoxelType::Float32;  // float32 as stored, or quantised to uint8
    VolumeFormat format = VolumeFormat::Automatic;
    StoreWriteOptions store;                             // for VolumeFormat::Hdf5
    QuantizeOptions quantize;                            // for uint8 output
    std::optional<int> epsg;                             // CRS of the CDP coordinates
    ExistingDataset existing = ExistingDataset::Refuse;  // an output folder holding a dataset
    StagedFolder::Observer commitObserver;               // the folder swap's steps (kill tests)
};

struct PENUMBRA_DATA_EXPORT ImportResult {
    SegyInfo info;
    VolumeFormat format = VolumeFormat::Native;  // what was written (Automatic resolved)
    std::filesystem::path volumePath;
    std::filesystem::path surveyPath;
    VolumeStatistics statistics;
    bool crsDropped = false;  // a CRS was given, but the file has no usable coordinates
    // Samples that are NaN or infinite: kept as they are, "no data" (transparent in 3D, the
    // no-data colour in 2D) and left out of the statistics, which count only the others.
    uint64_t noDataSamples() const {
        const Survey& s = info.survey;
        const uint64_t all =
            uint64_t(s.inlines.count()) * uint64_t(s.crosslines.count()) * uint64_t(s.z.count);
        return all > statistics.count ? all - statistics.count : 0;
    }
};

// Imports a SEG-Y file into a dataset folder, written whole beside it and swapped in at the end
// (DatasetWriter): a cancelled, failed or killed import leaves the folder as it was, and an old
// dataset there is replaced only with ExistingDataset::Replace. Progress runs 0 → 1 over the
// header scan, the trace read and the statistics; returning false cancels. A file whose CDP X/Y
// cannot georeference the survey is imported with line-number geometry (SegyInfo says why).
// VolumeFormat::Hdf5 streams the file inline by inline and never holds the cube: its memory is
// one brick layer per level (Hdf5StoreWriter) plus 4 bytes per bin.
PENUMBRA_DATA_EXPORT ImportResult importSegy(const std::filesystem::path& segyPath,
                                             const std::filesystem::path& outputFolder,
                                             const ImportOptions& options = {},
                                             const ProgressCallback& progress = {});

// Writes an HDF5 store (and its XDMF sidecar) from a source of float32 inlines, streaming:
// `produce(deliver, progress)` calls deliver() once per inline, in order, with crosslines ×
// samples amplitudes. uint8 streams float32 into a hidden level-0-only store in
// `stagingFolder` first (quantisation needs the distribution), then quantises it slab by slab.
// Returns the statistics written (of the codes' amplitudes for uint8, as a .pvol's).
using InlineProducer = std::function<void(const std::function<void(const float*)>& deliver,
                                          const ProgressCallback& progress)>;
PENUMBRA_DATA_EXPORT VolumeStatistics
writeStoreFromInlines(const Survey& survey, const std::filesystem::path& path, VoxelType type,
                      const QuantizeOptions& quantize, const StoreWriteOptions& options,
                      const std::filesystem::path& stagingFolder, const InlineProducer& produce,
                      const ProgressCallback& progress = {});

struct PENUMBRA_DATA_EXPORT ConvertOptions {
    VolumeFormat format = VolumeFormat::Hdf5;
    StoreWriteOptions store;  // for VolumeFormat::Hdf5
    ExistingDataset existing = ExistingDataset::Refuse;
};

// Writes a dataset (a folder, a .pvol or a store) again with its volume in another format: the
// same voxels, mapping, statistics and survey, and the dataset's other files (horizons, the
// synthetic model) copied, swapped in whole like an import. A .pvol is read in slabs of whole
// inlines (pread, never mapped), so converting to the store holds one brick layer per level
// whatever the survey's size. Returns the new volume file's path.
PENUMBRA_DATA_EXPORT std::filesystem::path convertDataset(const std::filesystem::path& source,
                                                          const std::filesystem::path& outputFolder,
                                                          const ConvertOptions& options = {},
                                                          const ProgressCallback& progress = {});

}  // namespace penumbra
