#pragma once

#include "penumbra/data/Export.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "penumbra/core/Progress.h"
#include "penumbra/survey/Survey.h"
#include "penumbra/volume/Statistics.h"
#include "penumbra/volume/Volume.h"

namespace penumbra {

// A bricked multi-resolution volume store: the survey's voxels at full resolution (level 0) and
// at each coarser level of detail, each level 2× coarser per axis than the one before, read by
// boxes so that nothing needs the whole cube in memory. HDF5 on a local disk is the one
// implementation (Hdf5Store.h); docs/architecture.md sketches how a cloud store plugs in.

inline constexpr int kDefaultBrickSize = 64;
// Levels are added until no axis exceeds this many voxels.
inline constexpr int64_t kCoarsestLevelEdge = 128;

enum class StoreCompression { None, Deflate };
PENUMBRA_DATA_EXPORT const char* toString(StoreCompression compression);

// The shapes of a volume's levels: level 0 is `shape`; each next level has ceil(n / 2) voxels
// along each axis of the one before, until no axis exceeds kCoarsestLevelEdge.
PENUMBRA_DATA_EXPORT std::vector<VolumeShape> levelShapes(const VolumeShape& shape);

// One coarse inline of the next level from two consecutive inlines of a level (`second` null for
// a last, unpaired inline): each coarse voxel is the mean of the 2 × 2 × 2 voxels it covers, or of
// those that exist at an odd edge. float32 sums in double and rounds once; uint8 rounds the mean
// of the codes half up. `crosslines` × `samples` is the fine inline's shape.
PENUMBRA_DATA_EXPORT void downsampleInlines(VoxelType type, const std::byte* first,
                                            const std::byte* second, int64_t crosslines,
                                            int64_t samples, std::byte* coarse);

// A box of voxels of one level, in survey order: [begin, begin + size) along inline, crossline
// and sample.
struct PENUMBRA_DATA_EXPORT VoxelBox {
    std::array<int64_t, 3> begin{};
    std::array<int64_t, 3> size{};
    int64_t voxelCount() const { return size[0] * size[1] * size[2]; }
};

// What a store holds, from its attributes.
struct PENUMBRA_DATA_EXPORT StoreLayout {
    VoxelType type = VoxelType::Float32;
    ValueMapping mapping;
    int brickSize = kDefaultBrickSize;
    StoreCompression compression = StoreCompression::None;
    std::vector<VolumeShape> levels;  // levels[0] is the full resolution
    VolumeShape shape() const { return levels.empty() ? VolumeShape{} : levels.front(); }
};

// The read side of a store. Implementations are safe to read from several threads at once.
class PENUMBRA_DATA_EXPORT VolumeStore {
  public:
    virtual ~VolumeStore() = default;
    virtual const std::filesystem::path& path() const = 0;
    virtual const StoreLayout& layout() const = 0;
    virtual const VolumeStatistics& statistics() const = 0;
    virtual const Survey& survey() const = 0;
    // Reads a box of a level into `out` (box.voxelCount() voxels of the store's type, survey
    // order within the box). Throws penumbra::Error naming the file for a box outside the level
    // or data that cannot be read (a damaged or truncated file).
    virtual void read(int level, const VoxelBox& box, std::byte* out) const = 0;

    // A whole level as a volume in memory (with the store's value mapping).
    Volume readLevel(int level, const ProgressCallback& progress = {}) const;
    // Slices of a level by 0-based index, as Volume's (amplitudes, mapping applied).
    // slice() takes the axis (0 inline, 1 crossline, 2 time) and reads a brick layer at a time,
    // reporting the fraction read after each; it throws penumbra::Cancelled once `progress`
    // returns false.
    Slice2D slice(int level, int axis, int64_t index, const ProgressCallback& progress = {}) const;
    // One trace of a level (0-based inline and crossline indices) into `out` (the level's samples,
    // amplitudes with the mapping applied, as Volume::readTrace). Throws as read() does.
    void readTrace(int level, int64_t il, int64_t xl, float* out) const;
    Slice2D inlineSlice(int level, int64_t il) const;
    Slice2D crosslineSlice(int level, int64_t xl) const;
    Slice2D timeSlice(int level, int64_t z) const;
};

// A slice with level 0's geometry (the inline, crossline or sample `index` of `full`, axis 0, 1
// or 2, laid out as Volume's slices) taken from `coarse`, the store's level `level` in memory:
// each cell takes the coarse voxel that covers it (voxel i of level L covers level-0 voxels
// [2^L·i, 2^L·(i + 1))). What the slice views show while level 0's bricks are read.
PENUMBRA_DATA_EXPORT Slice2D previewSlice(const Volume& coarse, int level, int axis, int64_t index,
                                          const VolumeShape& full);
// The same from a slice already read at level `level` (its inline, crossline or time slice of the
// level, Volume's layout): each cell of level 0's slice takes the coarse cell covering it.
PENUMBRA_DATA_EXPORT Slice2D upsampledSlice(const Slice2D& coarse, int level, int axis,
                                            const VolumeShape& full);

// The bytes of whole bricks that a slice of `axis` (0 inline, 1 crossline, 2 time) crosses at
// `level`: what a cold read of it costs at most.
PENUMBRA_DATA_EXPORT uint64_t sliceBrickBytes(const StoreLayout& layout, int level, int axis);
// The level a slice view reads between the coarsest level's preview (in memory) and level 0:
// the finest level coarser than 0 whose slice crosses at most `budgetBytes` of bricks. None when
// level 0's slice is itself within the budget, or when no level between 0 and the coarsest is.
// The slice views' budget: 64 MiB, about a quarter of a second from a disk reading 250 MB/s.
inline constexpr uint64_t kSlicePreviewBudget = uint64_t(64) << 20;
PENUMBRA_DATA_EXPORT std::optional<int> intermediateSliceLevel(const StoreLayout& layout, int axis,
                                                               uint64_t budgetBytes);

// Statistics of a store's level 0, from two passes of inline slabs one brick thick.
PENUMBRA_DATA_EXPORT VolumeStatistics computeStatistics(const VolumeStore& store, int bins = 4096);

}  // namespace penumbra
