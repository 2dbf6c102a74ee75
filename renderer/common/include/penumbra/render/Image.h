#pragma once

#include <cstdint>
#include <vector>
#include "penumbra/render/Export.h"

#include <glm/glm.hpp>

namespace penumbra::render {

// The renderer's output: accumulated colour (premultiplied) and alpha per pixel, float, row 0 at
// the top. toRgba8 composites it over a background. Nothing here throws (but std::bad_alloc).
struct PENUMBRA_RENDER_EXPORT Image {
    int width = 0;
    int height = 0;
    std::vector<glm::vec4> pixels;

    void resize(int w, int h) {
        width = w;
        height = h;
        pixels.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), glm::vec4(0.0f));
    }
    glm::vec4& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
    const glm::vec4& at(int x, int y) const {
        return pixels[static_cast<std::size_t>(y) * width + x];
    }

    // 8-bit RGBA, colour over `background`, alpha 255.
    std::vector<uint8_t> toRgba8(glm::vec3 background) const;
};

// One 8-bit channel value as every backend writes it: round(clamp(v, 0, 1) · 255).
PENUMBRA_RENDER_EXPORT uint8_t toByte(float v);

}  // namespace penumbra::render
