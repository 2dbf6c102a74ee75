#pragma once

// A volume's level-of-detail pyramid cut into bricks, as a store holds it, and residency
// snapshots of it (Scene::bricks): what the streamed-renderer tests render.
#include <cstdint>
#include <functional>
#include <memory>
#include <type_traits>
#include <vector>

#include "SceneBuilders.h"
#include "penumbra/render/BrickedVolume.h"

namespace penumbra::render::test {

// Each coarser voxel is the mean of the (up to) 2 × 2 × 2 voxels it covers.
template <typename Voxel>
struct BrickPyramid {
    BrickedVolume layout;
    std::vector<std::vector<std::vector<Voxel>>> bricks;  // [level][brick]

    BrickPyramid(const std::vector<Voxel>& voxels, glm::ivec3 dims, int brickSize)
        : layout(BrickedVolume::layout(dims, brickSize, 16)) {
        std::vector<Voxel> level = voxels;
        for (std::size_t k = 0; k < layout.levels.size(); ++k) {
            const auto& L = layout.levels[k];
            if (k > 0) level = halve(level, layout.levels[k - 1].dims, L.dims);
            auto& out = bricks.emplace_back(L.pages.size());
            for (int bz = 0; bz < L.bricks.z; ++bz)
                for (int by = 0; by < L.bricks.y; ++by)
                    for (int bx = 0; bx < L.bricks.x; ++bx) {
                        const glm::ivec3 o = glm::ivec3(bx, by, bz) * brickSize;
                        const glm::ivec3 e = glm::min(glm::ivec3(brickSize), L.dims - o);
                        auto& brick =
                            out[static_cast<std::size_t>((bz * L.bricks.y + by) * L.bricks.x + bx)];
                        for (int z = 0; z < e.z; ++z)
                            for (int y = 0; y < e.y; ++y)
                                for (int x = 0; x < e.x; ++x)
                                    brick.push_back(level[index(L.dims, o + glm::ivec3(x, y, z))]);
                    }
        }
    }

    static std::size_t index(glm::ivec3 d, glm::ivec3 p) {
        return (static_cast<std::size_t>(p.z) * d.y + p.y) * d.x + p.x;
    }
    static std::vector<Voxel> halve(const std::vector<Voxel>& fine, glm::ivec3 fd, glm::ivec3 cd) {
        std::vector<Voxel> coarse(static_cast<std::size_t>(cd.x) * cd.y * cd.z);
        for (int z = 0; z < cd.z; ++z)
            for (int y = 0; y < cd.y; ++y)
                for (int x = 0; x < cd.x; ++x) {
                    double sum = 0;
                    int n = 0;
                    for (int c = 0; c < 8; ++c) {
                        const glm::ivec3 p(2 * x + (c & 1), 2 * y + (c >> 1 & 1), 2 * z + (c >> 2));
                        if (p.x < fd.x && p.y < fd.y && p.z < fd.z) sum += fine[index(fd, p)], ++n;
                    }
                    if constexpr (std::is_same_v<Voxel, uint8_t>)
                        coarse[index(cd, {x, y, z})] = static_cast<uint8_t>(sum / n + 0.5);
                    else
                        coarse[index(cd, {x, y, z})] = static_cast<float>(sum / n);
                }
        return coarse;
    }

    // A residency snapshot: the bricks for which resident(id) holds, and the coarsest level.
    std::shared_ptr<BrickedVolume> snapshot(const std::function<bool(const BrickId&)>& resident,
                                            bool levelOfDetail = false) const {
        auto v = std::make_shared<BrickedVolume>(layout);
        v->levelOfDetail = levelOfDetail;
        v->source = reinterpret_cast<uintptr_t>(this);
        const int coarsest = static_cast<int>(v->levels.size()) - 1;
        for (int k = 0; k <= coarsest; ++k) {
            auto& L = v->levels[static_cast<std::size_t>(k)];
            for (int bz = 0, i = 0; bz < L.bricks.z; ++bz)
                for (int by = 0; by < L.bricks.y; ++by)
                    for (int bx = 0; bx < L.bricks.x; ++bx, ++i)
                        if (k == coarsest || resident({k, {bx, by, bz}}))
                            L.pages[static_cast<std::size_t>(i)] =
                                bricks[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)]
                                    .data();
        }
        return v;
    }
};

// The occlusion fixture with slice planes, as uint8 codes or as floats (code − 127.5) / 127.5.
struct StreamedFixture {
    OcclusionFixture base;
    std::vector<float> floats;
    StreamedFixture(bool asFloats, Shading shading) {
        base.view(35.0f, 25.0f, false);
        base.scene.params.shading = shading;
        base.scene.planes = {{0, 20.5f}, {1, 13.25f}};
        if (asFloats) {
            for (uint8_t v : base.voxels) floats.push_back((v - 127.5f) / 127.5f);
            base.scene.volume.voxels = floats.data();
            base.scene.volume.format = VoxelFormat::Float32;
            base.scene.transfer.valueMin = -1.0f;
            base.scene.transfer.valueMax = 1.0f;
        }
    }
    Scene& scene() { return base.scene; }
};

// The fixture's volume as a pyramid of bricks of brickSize.
template <typename Voxel>
BrickPyramid<Voxel> pyramidOf(StreamedFixture& f, int brickSize) {
    if constexpr (std::is_same_v<Voxel, float>)
        return BrickPyramid<float>(f.floats, f.base.dims, brickSize);
    else
        return BrickPyramid<uint8_t>(f.base.voxels, f.base.dims, brickSize);
}

// The streamed scene of an in-core one: its voxels replaced by the snapshot.
inline Scene streamedScene(const Scene& inCore, std::shared_ptr<const BrickedVolume> bricks) {
    Scene s = inCore;
    s.volume.voxels = nullptr;
    s.bricks = std::move(bricks);
    return s;
}

}  // namespace penumbra::render::test
