#pragma once

#include "penumbra/data/Export.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>

#include "penumbra/store/VolumeStore.h"

namespace penumbra {

// Which brick: its level and its position in bricks along inline, crossline and sample.
struct PENUMBRA_DATA_EXPORT BrickKey {
    int level = 0;
    std::array<int64_t, 3> index{};
    bool operator==(const BrickKey&) const = default;
};

// One brick's voxels (survey order within `box`, the store's voxel type). Bricks at the far edge
// of a level are smaller than brickSize³.
struct PENUMBRA_DATA_EXPORT Brick {
    VoxelBox box;
    std::vector<std::byte> voxels;
};

// A store read through a cache of whole bricks in memory, within a budget of bytes: the RAM
// cache of the CPU side of the streaming renderers and of the slice views. The least recently
// used bricks are evicted once the resident bricks exceed the budget; a brick a caller still
// holds stays valid (it is shared), so memory exceeds the budget by at most the bricks in use.
// Reads are safe from several threads; a brick is read from the store once however many threads
// ask for it at the same time.
class PENUMBRA_DATA_EXPORT BrickCache final : public VolumeStore {
  public:
    BrickCache(std::shared_ptr<const VolumeStore> store, std::size_t budgetBytes);
    ~BrickCache() override;

    const std::filesystem::path& path() const override { return store_->path(); }
    const StoreLayout& layout() const override { return store_->layout(); }
    const VolumeStatistics& statistics() const override { return store_->statistics(); }
    const Survey& survey() const override { return store_->survey(); }
    // Assembles the box from the bricks it touches, loading the missing ones.
    void read(int level, const VoxelBox& box, std::byte* out) const override;

    // The brick, loaded from the store if it is not resident.
    std::shared_ptr<const Brick> brick(const BrickKey& key) const;
    // The brick if it is resident, else null (never reads the store).
    std::shared_ptr<const Brick> resident(const BrickKey& key) const;
    // Calls visit(key, brick) for every resident brick, under the cache's lock (keep it short),
    // without counting as a use: the recency order is left as it is.
    void forEachResident(
        const std::function<void(const BrickKey&, const std::shared_ptr<const Brick>&)>& visit)
        const;
    // The bricks along each axis of a level.
    std::array<int64_t, 3> brickCounts(int level) const;

    struct Counters {
        uint64_t hits = 0, misses = 0, evictions = 0;
        std::size_t residentBytes = 0, residentBricks = 0;
    };
    Counters counters() const;
    std::size_t budget() const { return budget_; }

  private:
    struct State;
    std::shared_ptr<const VolumeStore> store_;
    std::size_t budget_;
    std::unique_ptr<State> state_;
};

}  // namespace penumbra
