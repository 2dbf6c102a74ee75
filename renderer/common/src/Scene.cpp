#include "penumbra/render/Scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "penumbra/render/Renderer.h"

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

float maxLightTiltDegrees(float coneAngleDegrees) {
    return std::max(0.0f, 85.0f - coneAngleDegrees);
}

EffectiveLight effectiveLight(const glm::vec3& light, float coneAngleDegrees) {
    const double x = light.x, y = light.y, z = light.z;
    if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z)))
        throw RenderError("render: the light direction is not finite");
    const double length = std::sqrt(x * x + y * y + z * z);
    if (!(length > 0.0)) throw RenderError("render: the light direction is zero");
    constexpr double kDegrees = 180.0 / std::numbers::pi;
    const double lateral = std::hypot(x, y);
    EffectiveLight e;
    e.requestedTiltDegrees = static_cast<float>(std::atan2(lateral, z) * kDegrees);
    const double maxTilt = maxLightTiltDegrees(coneAngleDegrees);
    if (lateral == 0.0 && z > 0.0) return e;  // the headlight, exactly (0, 0, 1)
    if (e.requestedTiltDegrees <= maxTilt) {
        e.direction = glm::vec3(static_cast<float>(x / length), static_cast<float>(y / length),
                                static_cast<float>(z / length));
        e.tiltDegrees = e.requestedTiltDegrees;
        return e;
    }
    // The nearest allowed direction: the same azimuth about the view axis, at the greatest tilt.
    const double ux = lateral > 0.0 ? x / lateral : 0.0, uy = lateral > 0.0 ? y / lateral : 1.0;
    const double tilt = maxTilt / kDegrees;
    e.direction =
        glm::vec3(static_cast<float>(ux * std::sin(tilt)), static_cast<float>(uy * std::sin(tilt)),
                  static_cast<float>(std::cos(tilt)));
    if (maxTilt == 0.0) e.direction = glm::vec3(0.0f, 0.0f, 1.0f);
    e.tiltDegrees = static_cast<float>(maxTilt);
    e.limited = true;
    return e;
}

}  // namespace penumbra::render
