#include "penumbra/render/BrickPool.h"

#include <algorithm>
#include <bit>
#include <numeric>
#include <string>

#include "penumbra/render/Renderer.h"

namespace penumbra::render {

PagedLayout pagedLayoutOf(const BrickedVolume& volume) {
    if (volume.levels.size() > static_cast<std::size_t>(kMaxPagedLevels))
        throw RenderError("render: the streamed volume has more than " +
                          std::to_string(kMaxPagedLevels) + " levels");
    PagedLayout l{};
    l.levels = static_cast<int>(volume.levels.size());
    l.brickSize = volume.brickSize;
    const auto size = static_cast<unsigned>(volume.brickSize);
    l.brickShift = std::has_single_bit(size) ? std::countr_zero(size) : -1;
    l.levelOfDetail = volume.levelOfDetail ? 1 : 0;
    int page = 0;
    float scale = 1.0f;
    for (int k = 0; k < l.levels; ++k) {
        const BrickedVolume::Level& level = volume.levels[static_cast<std::size_t>(k)];
        PagedLevel& d = l.level[k];
        d.dims[0] = level.dims.x, d.dims[1] = level.dims.y, d.dims[2] = level.dims.z;
        d.bricks[0] = level.bricks.x, d.bricks[1] = level.bricks.y, d.bricks[2] = level.bricks.z;
        d.firstPage = page;
        d.scale = scale;
        const std::size_t count = level.pages.size();
        if (count > static_cast<std::size_t>(INT32_MAX - page))
            throw RenderError("render: the streamed volume has too many bricks for a page table");
        page += static_cast<int>(count);
        scale *= 0.5f;
    }
    return l;
}

BrickPoolResidency::BrickPoolResidency(const BrickedVolume& volume, std::size_t slots,
                                       std::size_t voxelBytes)
    : layout_(pagedLayoutOf(volume)), voxelBytes_(voxelBytes) {
    const PagedLevel& last = layout_.level[layout_.levels - 1];
    table_.assign(static_cast<std::size_t>(last.firstPage) +
                      static_cast<std::size_t>(last.bricks[0]) * last.bricks[1] * last.bricks[2],
                  kNotInPool);
    const std::size_t coarsest = table_.size() - static_cast<std::size_t>(last.firstPage);
    if (slots < coarsest)
        throw RenderError("render: a brick pool of " + std::to_string(slots) +
                          " slots cannot hold the streamed volume's coarsest level (" +
                          std::to_string(coarsest) + " bricks)");
    if (slots > static_cast<std::size_t>(INT32_MAX)) slots = INT32_MAX;
    slots = std::min(slots, table_.size());  // more would never be used
    slotPage_.assign(slots, -1);
    slotLastRead_.assign(slots, 0);
    pinned_.assign(slots, 0);
}

std::size_t BrickPoolResidency::slotVoxels() const {
    const auto n = static_cast<std::size_t>(layout_.brickSize);
    return n * n * n;
}

BrickId BrickPoolResidency::brickOf(int page) const {
    int k = layout_.levels - 1;
    while (k > 0 && page < layout_.level[k].firstPage) --k;
    const PagedLevel& d = layout_.level[k];
    const int i = page - d.firstPage;
    return {k, {i % d.bricks[0], i / d.bricks[0] % d.bricks[1], i / (d.bricks[0] * d.bricks[1])}};
}

int BrickPoolResidency::pageOf(const BrickId& id) const {
    const PagedLevel& d = layout_.level[id.level];
    return d.firstPage + (id.index.z * d.bricks[1] + id.index.y) * d.bricks[0] + id.index.x;
}

std::size_t BrickPoolResidency::bytesOf(int page) const {
    const BrickId id = brickOf(page);
    const PagedLevel& d = layout_.level[id.level];
    const int n = layout_.brickSize;
    std::size_t voxels = 1;
    for (int axis = 0; axis < 3; ++axis)
        voxels *= static_cast<std::size_t>(std::min(n, d.dims[axis] - id.index[axis] * n));
    return voxels * voxelBytes_;
}

PoolUpload BrickPoolResidency::place(int page, int32_t slot, const void* source) {
    const int previous = slotPage_[static_cast<std::size_t>(slot)];
    if (previous >= 0) table_[static_cast<std::size_t>(previous)] = kNotInPool;
    slotPage_[static_cast<std::size_t>(slot)] = page;
    table_[static_cast<std::size_t>(page)] = slot;
    return {slot, page, brickOf(page), source, bytesOf(page)};
}

std::vector<PoolUpload> BrickPoolResidency::pinCoarsest(const BrickedVolume& snapshot) {
    std::vector<PoolUpload> uploads;
    const int k = layout_.levels - 1;
    const auto& pages = snapshot.levels[static_cast<std::size_t>(k)].pages;
    for (std::size_t i = 0; i < pages.size(); ++i) {
        const int page = layout_.level[k].firstPage + static_cast<int>(i);
        if (table_[static_cast<std::size_t>(page)] != kNotInPool) continue;
        if (!pages[i])
            throw RenderError("render: the coarsest level of the streamed volume is not resident");
        const auto slot = static_cast<int32_t>(i);  // the first slots, never evicted
        pinned_[static_cast<std::size_t>(slot)] = 1;
        uploads.push_back(place(page, slot, pages[i]));
    }
    return uploads;
}

BrickPoolResidency::Plan BrickPoolResidency::afterFrame(const uint8_t* flags,
                                                        const BrickedVolume& snapshot) {
    ++frame_;
    Plan plan;
    std::vector<int> wanted;
    for (std::size_t page = 0; page < table_.size(); ++page) {
        if (flags[page] == kBrickUsed) {
            const int32_t slot = table_[page];
            if (slot != kNotInPool) slotLastRead_[static_cast<std::size_t>(slot)] = frame_;
            plan.used.push_back(brickOf(static_cast<int>(page)));
        } else if (flags[page] == kBrickWanted && table_[page] == kNotInPool) {
            wanted.push_back(static_cast<int>(page));
        }
    }
    // Coarsest level first: a coarser brick stands in for many finer ones until they come.
    std::stable_sort(wanted.begin(), wanted.end(),
                     [&](int a, int b) { return brickOf(a).level > brickOf(b).level; });
    // Candidate slots: free ones first, then by the frame that last read them; none this one read.
    std::vector<int32_t> candidates;
    for (std::size_t s = 0; s < slotPage_.size(); ++s)
        if (!pinned_[s] && (slotPage_[s] < 0 || slotLastRead_[s] < frame_))
            candidates.push_back(static_cast<int32_t>(s));
    std::stable_sort(candidates.begin(), candidates.end(), [&](int32_t a, int32_t b) {
        const bool freeA = slotPage_[static_cast<std::size_t>(a)] < 0,
                   freeB = slotPage_[static_cast<std::size_t>(b)] < 0;
        if (freeA != freeB) return freeA;
        return slotLastRead_[static_cast<std::size_t>(a)] <
               slotLastRead_[static_cast<std::size_t>(b)];
    });
    std::size_t next = 0;
    for (int page : wanted) {
        const BrickId id = brickOf(page);
        const void* source =
            snapshot.levels[static_cast<std::size_t>(id.level)]
                .pages[static_cast<std::size_t>(page - layout_.level[id.level].firstPage)];
        if (!source) {
            plan.hostMissing.push_back(id);
            continue;
        }
        if (next == candidates.size()) {
            ++plan.skipped;
            continue;
        }
        const int32_t slot = candidates[next++];
        slotLastRead_[static_cast<std::size_t>(slot)] = frame_;  // wanted now: keep it a while
        plan.uploads.push_back(place(page, slot, source));
    }
    std::sort(plan.hostMissing.begin(), plan.hostMissing.end(),
              [](const BrickId& a, const BrickId& b) {
                  if (a.level != b.level) return a.level < b.level;
                  if (a.index.z != b.index.z) return a.index.z < b.index.z;
                  if (a.index.y != b.index.y) return a.index.y < b.index.y;
                  return a.index.x < b.index.x;
              });
    return plan;
}

}  // namespace penumbra::render
