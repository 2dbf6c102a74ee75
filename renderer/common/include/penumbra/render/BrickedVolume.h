#pragma once

#include <cstdint>
#include <memory>
#include <vector>
#include "penumbra/render/Export.h"

#include <glm/glm.hpp>

namespace penumbra::render {

// One brick of a streamed volume: its level of detail and its position in bricks along the
// renderer's storage axes 0, 1, 2.
struct PENUMBRA_RENDER_EXPORT BrickId {
    int level = 0;
    glm::ivec3 index{0};
    bool operator==(const BrickId& other) const {
        return level == other.level && index == other.index;
    }
};

// A volume held as bricks at several levels of detail, only some of them resident: what the
// streaming renderer samples instead of VolumeView::voxels (Scene::bricks). It is a snapshot of
// residency for one frame: the caller builds it from its brick cache, and keepAlive holds the
// bricks it points to until the frame ends.
//
// Level k has ⌈dims / 2^k⌉ voxels (levels[0].dims is the scene volume's dims) and its voxel i is
// centred on level-0 voxel coordinate 2^k · i + (2^k − 1) / 2: the mean of the 2^k-wide block it
// stands for. Brick b of a level holds the voxels [b · brickSize, min((b + 1) · brickSize, dims))
// along each axis, axis 0 fastest, in the scene volume's voxel format.
struct PENUMBRA_RENDER_EXPORT BrickedVolume {
    struct Level {
        glm::ivec3 dims{0};
        glm::ivec3 bricks{0};            // ⌈dims / brickSize⌉
        std::vector<const void*> pages;  // one per brick, axis 0 fastest; null: not resident
        const void* page(glm::ivec3 b) const {
            return pages[static_cast<std::size_t>((b.z * bricks.y + b.y) * bricks.x + b.x)];
        }
    };
    int brickSize = 64;
    std::vector<Level> levels;  // [0]: full resolution; the coarsest must be resident whole
    // Each sample reads the level its pixel footprint asks for (as mip-mapping picks a level: the
    // largest of its offsets to the neighbouring pixels' rays, in level-0 voxels, f ↦ ⌊log₂ f⌋).
    // Off: level 0 everywhere (where resident).
    bool levelOfDetail = true;
    // Which volume the bricks are of: snapshots of one volume share it, and a renderer that keeps
    // bricks between frames (a device pool) starts afresh when it changes. 0: not given (such a
    // renderer keeps nothing from the frame).
    uint64_t source = 0;
    std::vector<std::shared_ptr<const void>> keepAlive;

    // The levels' shapes for a volume of dims: ⌈dims / 2^k⌉ until no axis exceeds coarsestEdge,
    // as the store builds them, with every page null (not resident).
    static BrickedVolume layout(glm::ivec3 dims, int brickSize, int coarsestEdge = 128);
};

// Throws RenderError unless `bricks` is a consistent pyramid for a volume of `dims`: the level
// shapes above, a page per brick, and the coarsest level resident whole.
PENUMBRA_RENDER_EXPORT void validateBricks(const BrickedVolume& bricks, glm::ivec3 dims);

// What a frame of a streamed volume did with the bricks: those it wanted and found missing (it
// sampled a coarser level there instead) and the resident ones it read, each once, in level and
// index order.
struct PENUMBRA_RENDER_EXPORT BrickUse {
    std::vector<BrickId> missing;
    std::vector<BrickId> used;
    uint64_t coarserSamples = 0;  // samples taken from a coarser level than wanted
    // Bricks the host has that the renderer began copying into its device pool after the frame:
    // the next frame reads them (a renderer without a pool: none).
    std::size_t uploads = 0;
};

}  // namespace penumbra::render
