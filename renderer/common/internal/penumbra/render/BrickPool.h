#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "penumbra/render/BrickedVolume.h"
#include "penumbra/render/PagedVolume.h"

namespace penumbra::render {

// The page-table numbering of a BrickedVolume's bricks (levels in order, bricks axis 0 fastest).
PagedLayout pagedLayoutOf(const BrickedVolume& volume);

// A brick to copy from host memory into a slot of the pool.
struct PoolUpload {
    int32_t slot = 0;
    int page = 0;
    BrickId id;
    const void* source = nullptr;
    std::size_t bytes = 0;
};

// What a device pool of brick slots holds (PagedVolume.h), kept on the host: the page table the
// rays read, and after each frame the uploads its rays asked for (ray-guided streaming). The
// coarsest level is pinned in the pool, so that every sample has a level to fall back to. The
// renderer copies the uploads it is given before its next frame, in stream order, so the page
// table names them at once.
class BrickPoolResidency {
  public:
    // A pool of `slots` slots of brickSize³ voxels of `voxelBytes` bytes for the bricks of
    // `volume`'s layout. Throws RenderError when the slots cannot hold the coarsest level.
    BrickPoolResidency(const BrickedVolume& volume, std::size_t slots, std::size_t voxelBytes);

    const PagedLayout& layout() const { return layout_; }
    const std::vector<int32_t>& pageTable() const { return table_; }
    std::size_t slots() const { return slotPage_.size(); }
    std::size_t slotVoxels() const;
    std::size_t pages() const { return table_.size(); }
    BrickId brickOf(int page) const;
    int pageOf(const BrickId& id) const;

    // The coarsest level's bricks not yet in the pool, from `snapshot` (the first frame).
    std::vector<PoolUpload> pinCoarsest(const BrickedVolume& snapshot);

    // After a frame of `snapshot` whose rays left `flags` (a BrickFlag per page): marks the
    // slots it read, and plans the uploads of the bricks it wanted that the snapshot holds in
    // host memory, coarsest level first, into free slots or else those read longest ago. Never
    // into a slot this frame read: a pool full of bricks the view reads is as good as the budget
    // allows, and the rest are left out (skipped). Wanted bricks the host lacks come back in
    // hostMissing, for the caller to load.
    struct Plan {
        std::vector<PoolUpload> uploads;
        std::vector<BrickId> hostMissing;
        std::vector<BrickId> used;
        std::size_t skipped = 0;
    };
    Plan afterFrame(const uint8_t* flags, const BrickedVolume& snapshot);

  private:
    std::size_t bytesOf(int page) const;
    PoolUpload place(int page, int32_t slot, const void* source);

    PagedLayout layout_;
    std::size_t voxelBytes_;
    std::vector<int32_t> table_;          // page → slot, or kNotInPool
    std::vector<int> slotPage_;           // slot → page, or −1 (free)
    std::vector<uint64_t> slotLastRead_;  // the frame that last read the slot
    std::vector<char> pinned_;
    uint64_t frame_ = 0;
};

}  // namespace penumbra::render
