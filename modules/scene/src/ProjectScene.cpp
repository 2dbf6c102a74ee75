#include "penumbra/scene/ProjectScene.h"

namespace penumbra {

render::Camera toCamera(const ProjectCamera& c, const render::Camera& base) {
    render::Camera camera = base;
    camera.target = glm::vec3(static_cast<float>(c.target[0]), static_cast<float>(c.target[1]),
                              static_cast<float>(c.target[2]));
    camera.azimuthDegrees = static_cast<float>(c.azimuthDegrees);
    camera.elevationDegrees = static_cast<float>(c.elevationDegrees);
    camera.distance = static_cast<float>(c.distance);
    camera.fieldOfViewDegrees = static_cast<float>(c.fieldOfViewDegrees);
    camera.orthographic = c.orthographic;
    camera.orthographicHeight = static_cast<float>(c.orthographicHeight);
    return camera;
}

ProjectCamera fromCamera(const render::Camera& c) {
    return {{c.target.x, c.target.y, c.target.z},
            c.azimuthDegrees,
            c.elevationDegrees,
            c.distance,
            c.fieldOfViewDegrees,
            c.orthographic,
            c.orthographicHeight};
}

render::RenderParams toRenderParams(const ProjectRender& p, const render::RenderParams& base) {
    render::RenderParams r = base;
    r.shading = p.shading == "ea" ? render::Shading::EmissionAbsorption
                                  : render::Shading::DirectionalOcclusion;
    r.step = static_cast<float>(p.step);
    r.occlusionInterval = p.occlusionInterval;
    r.coneAngleDegrees = static_cast<float>(p.coneAngleDegrees);
    r.absorption = static_cast<float>(p.absorption);
    r.ambient = static_cast<float>(p.ambient);
    r.earlyTermination = p.earlyTermination;
    r.surfaceReveal = static_cast<float>(p.horizonReveal);
    return r;
}

ProjectRender fromRenderParams(const render::RenderParams& p) {
    return {p.shading == render::Shading::EmissionAbsorption ? "ea" : "do",
            p.step,
            p.occlusionInterval,
            p.coneAngleDegrees,
            p.absorption,
            p.ambient,
            p.earlyTermination,
            p.surfaceReveal};
}

bool interpretationDiffers(const ProjectState& a, const ProjectState& b) {
    // How the data is displayed (the sections' colour map, clip and scale; the 3D render
    // parameters and the light) is an edit like the transfer function; where it is looked at from
    // (camera, slice positions, Z scale, window layout) is not (docs/projects.md).
    ProjectState x = a, y = b;
    x.view = {};
    y.view = {};
    return !(x == y) || !(a.view.sections == b.view.sections) ||
           !(a.view.render == b.view.render) || !(a.view.light == b.view.light);
}

}  // namespace penumbra
