#pragma once

#include "penumbra/data/Export.h"

#include <filesystem>
#include <memory>

#include "penumbra/store/VolumeStore.h"

namespace penumbra {

// The HDF5 volume store (docs/formats.md): one file holding a chunked dataset per level of
// detail, /levels/0 … /levels/N, shaped inlines × crosslines × samples, with the survey geometry
// and the amplitude statistics as attributes, so that h5py, xarray or ParaView (through an XDMF
// sidecar) read it without Penumbra. HDF5 stays behind this header.
inline constexpr const char* kStoreFileExtension = ".h5";

// Opens a store read-only. Throws penumbra::Error naming the file and the problem: not a
// regular file (a FIFO is refused without blocking), not HDF5, not a Penumbra store, a newer
// version, levels that do not match the shape.
PENUMBRA_DATA_EXPORT std::unique_ptr<VolumeStore> openHdf5Store(const std::filesystem::path& path);

struct PENUMBRA_DATA_EXPORT StoreWriteOptions {
    int brickSize = kDefaultBrickSize;
    StoreCompression compression = StoreCompression::None;
    int deflateLevel = 4;
    bool coarseLevels = true;  // false: level 0 only (a staging store)
};

// Writes a store inline by inline, building every coarser level on the way. It holds one layer of
// bricks per level (brickSize inlines of that level), about 1.15 × brickSize inlines of level 0,
// whatever the survey's size. Nothing appears at `path` until commit(): the file is written
// beside it under a hidden temporary name, which destroying the writer before commit() removes.
class PENUMBRA_DATA_EXPORT Hdf5StoreWriter {
  public:
    Hdf5StoreWriter(std::filesystem::path path, VolumeShape shape, VoxelType type,
                    ValueMapping mapping = {}, StoreWriteOptions options = {});
    ~Hdf5StoreWriter();
    Hdf5StoreWriter(const Hdf5StoreWriter&) = delete;
    Hdf5StoreWriter& operator=(const Hdf5StoreWriter&) = delete;

    // Appends `count` whole inlines of level 0 (count × crosslines × samples voxels of the type).
    void appendInlines(const std::byte* voxels, int64_t count);
    int64_t inlinesWritten() const;
    // Once every inline is in: writes the partial bricks and the last coarse inlines. The level-0
    // voxels can then be read back (readInlines), e.g. for the statistics' second pass.
    void finish();
    void readInlines(int64_t first, int64_t count, std::byte* out) const;
    // The memory its buffers hold (their capacity): the import's peak memory is this plus what
    // its caller holds, and it drops to 0 at finish().
    std::size_t bufferedBytes() const;
    // Writes the attributes, flushes, fsyncs and renames the file into place.
    void commit(const Survey& survey, const VolumeStatistics& statistics);

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Writes the XDMF 3 sidecar of a store (`volume.xdmf` beside `volume.h5`), through which ParaView
// and other XDMF readers open every level as a uniform grid in voxel-index coordinates (level k
// spaced 2^k, so that the levels overlay), its voxels read from the store. Written atomically.
inline constexpr const char* kXdmfSidecarExtension = ".xdmf";
PENUMBRA_DATA_EXPORT void writeXdmfSidecar(const VolumeStore& store,
                                           const std::filesystem::path& sidecar);

}  // namespace penumbra
