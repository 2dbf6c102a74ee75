#include "penumbra/render/Scene.h"

#include <algorithm>

namespace penumbra::render {

const char* toString(Shading shading) {
    return shading == Shading::DirectionalOcclusion ? "do" : "ea";
}

glm::mat4 centredVoxelToWorld(glm::ivec3 dims, glm::vec3 spacing, glm::mat3 axes) {
    // world = axes · (spacing ⊙ (i − (dims − 1)/2)): voxel centres symmetric about the origin.
    const glm::vec3 centre = (glm::vec3(dims) - 1.0f) * 0.5f;
    glm::mat4 scale(1.0f);
    scale[0][0] = spacing.x;
    scale[1][1] = spacing.y;
    scale[2][2] = spacing.z;
    glm::mat4 shift(1.0f);
    shift[3] = glm::vec4(-centre, 1.0f);
    return glm::mat4(axes) * scale * shift;
}

RenderParams RenderParams::atQuality(Quality q) const {
    RenderParams p = *this;
    p.quality = q;
    if (q == Quality::Interactive) {
        p.step = step * 2.0f;
        p.occlusionInterval = std::max(1, occlusionInterval * 2);
    }
    return p;
}

}  // namespace penumbra::render
