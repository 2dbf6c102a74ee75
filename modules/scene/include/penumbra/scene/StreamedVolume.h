#pragma once

#include "penumbra/data/Export.h"

#include <cstddef>
#include <memory>
#include <vector>

#include "penumbra/render/Renderer.h"
#include "penumbra/render/Scene.h"
#include "penumbra/store/BrickCache.h"

namespace penumbra {

// A store's volume as the streaming renderer samples it (render::BrickedVolume): bricks in a RAM
// cache within a budget, snapshots of what is resident as page tables, and the loading of the
// bricks that a frame found missing. The coarsest level is read whole when it opens and stays
// resident outside the budget, so that the first frame renders at once.
class PENUMBRA_DATA_EXPORT StreamedVolume {
  public:
    // The brick budget where none is given: a quarter of physical memory.
    static std::size_t defaultBudget();

    StreamedVolume(std::shared_ptr<const VolumeStore> store, std::size_t budgetBytes);
    ~StreamedVolume();

    const VolumeStore& store() const { return *store_; }
    const BrickCache& cache() const { return *cache_; }
    std::size_t budget() const { return cache_->budget(); }
    // The store's coarsest level, in memory while this volume lives (the slice views' previews).
    const Volume& coarsestLevel() const { return coarsestLevel_; }

    // The volume as the scene holds it: format, dims, placement and identity; no voxels.
    render::VolumeView view(float verticalScale) const;
    // The bricks resident now, held until the snapshot is dropped.
    std::shared_ptr<const render::BrickedVolume> snapshot(bool levelOfDetail = true) const;

    struct Loaded {
        std::size_t bricks = 0, bytes = 0;
        std::size_t skipped = 0;  // missing bricks left out because the budget is full
    };
    // Loads the bricks a frame found missing, coarser levels first, after marking the bricks it
    // used as the most recent (so that the cache evicts others first). Stops where the used and
    // the loaded bricks would exceed the budget: more would evict what the view needs.
    Loaded load(const render::BrickUse& use);

  private:
    std::shared_ptr<const VolumeStore> store_;
    std::unique_ptr<BrickCache> cache_;
    Volume coarsestLevel_;
    std::vector<std::shared_ptr<const Brick>> coarsest_;  // its bricks, pinned
    uint64_t identity_;
};

// A frame of a streamed volume rendered to convergence: rendered, its missing bricks loaded, and
// rendered again, until nothing is missing or the budget stops the loading.
struct PENUMBRA_DATA_EXPORT StreamedRenderReport {
    render::RenderStats first;  // the frame from what was resident at the start
    render::RenderStats last;   // the converged frame
    int frames = 0;
    std::size_t bricksLoaded = 0, bytesLoaded = 0, bricksSkipped = 0;
    std::size_t deviceUploads = 0;  // bricks the renderer copied into its device pool
    double loadMilliseconds = 0.0;
};
PENUMBRA_DATA_EXPORT StreamedRenderReport
renderStreamed(render::Renderer& renderer, render::Scene& scene, StreamedVolume& volume,
               render::Image& image, bool levelOfDetail = true, int maxFrames = 32);

}  // namespace penumbra
