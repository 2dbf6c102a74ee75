#include "penumbra/render/BrickedVolume.h"

#include <algorithm>
#include <string>

#include "penumbra/render/Renderer.h"

namespace penumbra::render {

namespace {
glm::ivec3 bricksFor(glm::ivec3 dims, int brickSize) {
    return (dims + glm::ivec3(brickSize - 1)) / brickSize;
}
}  // namespace

BrickedVolume BrickedVolume::layout(glm::ivec3 dims, int brickSize, int coarsestEdge) {
    BrickedVolume v;
    v.brickSize = brickSize;
    for (glm::ivec3 d = dims;; d = (d + glm::ivec3(1)) / 2) {
        const glm::ivec3 b = bricksFor(d, brickSize);
        v.levels.push_back({d, b, std::vector<const void*>(std::size_t(b.x) * b.y * b.z)});
        if (std::max({d.x, d.y, d.z}) <= coarsestEdge) break;
    }
    return v;
}

void validateBricks(const BrickedVolume& bricks, glm::ivec3 dims) {
    if (bricks.brickSize < 2) throw RenderError("render: streamed bricks must be at least 2 wide");
    if (bricks.levels.empty()) throw RenderError("render: the streamed volume has no levels");
    glm::ivec3 expected = dims;
    for (std::size_t k = 0; k < bricks.levels.size(); ++k) {
        const BrickedVolume::Level& level = bricks.levels[k];
        if (level.dims != expected || level.bricks != bricksFor(expected, bricks.brickSize) ||
            level.pages.size() !=
                static_cast<std::size_t>(level.bricks.x) * level.bricks.y * level.bricks.z)
            throw RenderError("render: level " + std::to_string(k) +
                              " of the streamed volume does not match the volume's shape");
        expected = (expected + glm::ivec3(1)) / 2;
    }
    const auto& coarsest = bricks.levels.back().pages;
    if (std::find(coarsest.begin(), coarsest.end(), nullptr) != coarsest.end())
        throw RenderError("render: the coarsest level of the streamed volume is not resident");
}

}  // namespace penumbra::render
