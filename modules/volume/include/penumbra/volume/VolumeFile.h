#pragma once

#include "penumbra/data/Export.h"

#include <filesystem>
#include <memory>

#include "penumbra/core/Progress.h"
#include "penumbra/volume/Statistics.h"
#include "penumbra/volume/Volume.h"

namespace penumbra {

// Penumbra's native volume file (.pvol): a 64 KiB little-endian header (shape, voxel type, value
// mapping, statistics with histogram, checksum) followed by the raw voxels in survey order,
// page-aligned so that the voxels can be memory-mapped. See docs/formats.md.
inline constexpr const char* kVolumeFileExtension = ".pvol";

struct PENUMBRA_DATA_EXPORT VolumeFileInfo {
    VolumeShape shape;
    VoxelType type = VoxelType::Float32;
    ValueMapping mapping;
    VolumeStatistics statistics;
    uint64_t dataOffset = 0;
};

// Reads and validates the header only. Throws penumbra::Error naming the file and the problem
// (not a Penumbra volume, truncated, corrupt header, unsupported version...).
PENUMBRA_DATA_EXPORT VolumeFileInfo readVolumeInfo(const std::filesystem::path& path);

// Opens a volume by memory-mapping it read-only: no voxel is read until a slice or a render
// touches it, so opening takes the same time for 1 MB and 4 GB.
PENUMBRA_DATA_EXPORT Volume openVolume(const std::filesystem::path& path,
                                       VolumeFileInfo* info = nullptr);

// Writes a volume file atomically (temporary file, fsync, rename). Computes the statistics when
// none are given.
PENUMBRA_DATA_EXPORT void writeVolume(const std::filesystem::path& path, const Volume& volume,
                                      const VolumeStatistics* statistics = nullptr);

// Creates a volume file of a known shape whose voxels are filled in place through a writable
// mapping (for imports and large synthetic surveys that would not fit in memory twice).
// Nothing appears at `path` until commit(); destroying the writer before that removes the
// temporary file, so a cancelled or failed import leaves no half-written volume behind.
class PENUMBRA_DATA_EXPORT VolumeFileWriter {
  public:
    VolumeFileWriter(std::filesystem::path path, VolumeShape shape, VoxelType type,
                     ValueMapping mapping = {});
    ~VolumeFileWriter();
    VolumeFileWriter(const VolumeFileWriter&) = delete;
    VolumeFileWriter& operator=(const VolumeFileWriter&) = delete;

    // The writable voxels (zero-filled at start).
    Volume& volume() { return volume_; }
    void setMapping(ValueMapping mapping) { volume_.setMapping(mapping); }

    // Computes statistics, writes the header, flushes and renames into place.
    void commit(const ProgressCallback& progress = {});

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    Volume volume_;
};

}  // namespace penumbra
