#pragma once

// What lies under a pixel of a frame, for the 3D view's picking and cursor readout.
#include <optional>

#include <glm/glm.hpp>

#include "penumbra/render/Export.h"
#include "penumbra/render/Scene.h"

namespace penumbra::render {

// Where the ray through pixel (px, py) of a width × height view first becomes opaque: the first
// slice plane it meets, or the first point where its accumulated α (emission-absorption, exact
// trilinear sampling) reaches `alpha`. World coordinates; none if it never does. Throws nothing.
PENUMBRA_RENDER_EXPORT std::optional<glm::vec3> pickSurface(const Scene& scene, int width,
                                                            int height, int px, int py,
                                                            float alpha = 0.5f);

}  // namespace penumbra::render
