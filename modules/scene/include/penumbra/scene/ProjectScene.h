#pragma once

// Between a project's stored view and the renderer's terms: the camera and the render parameters
// (the project module does not see the renderer), and what counts as an interpretation change.
#include "penumbra/project/Project.h"
#include "penumbra/render/Camera.h"
#include "penumbra/render/Scene.h"

namespace penumbra {

render::Camera toCamera(const ProjectCamera& c, const render::Camera& base);
ProjectCamera fromCamera(const render::Camera& c);
render::RenderParams toRenderParams(const ProjectRender& p, const render::RenderParams& base);
ProjectRender fromRenderParams(const render::RenderParams& p);

// Whether two states differ in interpretation (everything but the view), or in the view only.
bool interpretationDiffers(const ProjectState& a, const ProjectState& b);

}  // namespace penumbra
