#pragma once

#include "penumbra/data/Export.h"

// Between a project's stored view and the renderer's terms: the camera and the render parameters
// (the project module does not see the renderer), and what counts as an interpretation change.
#include "penumbra/project/Project.h"
#include "penumbra/render/Camera.h"
#include "penumbra/render/Scene.h"

namespace penumbra {

PENUMBRA_DATA_EXPORT render::Camera toCamera(const ProjectCamera& c, const render::Camera& base);
PENUMBRA_DATA_EXPORT ProjectCamera fromCamera(const render::Camera& c);
PENUMBRA_DATA_EXPORT render::RenderParams toRenderParams(const ProjectRender& p,
                                                         const render::RenderParams& base);
PENUMBRA_DATA_EXPORT ProjectRender fromRenderParams(const render::RenderParams& p);

// Whether two states differ in what a save must keep and a close asks about: the
// interpretation, and how the data is displayed (section display, render parameters). The rest
// of the view (camera, slices, Z scale, layout) is kept on close without asking.
PENUMBRA_DATA_EXPORT bool interpretationDiffers(const ProjectState& a, const ProjectState& b);

}  // namespace penumbra
