#include "penumbra/render/Image.h"

#include <algorithm>
#include <cmath>

namespace penumbra::render {

uint8_t toByte(float v) {
    return static_cast<uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
}

std::vector<uint8_t> Image::toRgba8(glm::vec3 background) const {
    std::vector<uint8_t> out(pixels.size() * 4);
    for (std::size_t i = 0; i < pixels.size(); ++i) {
        const glm::vec4 p = pixels[i];
        const float rest = 1.0f - p.a;
        out[4 * i + 0] = toByte(p.r + rest * background.r);
        out[4 * i + 1] = toByte(p.g + rest * background.g);
        out[4 * i + 2] = toByte(p.b + rest * background.b);
        out[4 * i + 3] = 255;
    }
    return out;
}

}  // namespace penumbra::render
