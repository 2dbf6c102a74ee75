#pragma once

#include "penumbra/data/Export.h"

#include <cstdint>
#include <filesystem>
#include <vector>

#include <glm/glm.hpp>

namespace penumbra {

// Writes an image through OpenImageIO; the format follows the extension (.png, .tif/.tiff, .exr,
// and whatever else OpenImageIO knows). 8-bit RGBA data, row 0 at the top. Throws penumbra::Error
// naming the file and the problem.
PENUMBRA_DATA_EXPORT void writeImageRgba8(const std::filesystem::path& path, int width, int height,
                                          const std::vector<uint8_t>& rgba);
// Float RGBA (e.g. the renderer's premultiplied accumulation, for EXR).
PENUMBRA_DATA_EXPORT void writeImageFloat(const std::filesystem::path& path, int width, int height,
                                          const std::vector<glm::vec4>& rgba);
// Reads any image OpenImageIO reads as 8-bit RGBA.
PENUMBRA_DATA_EXPORT std::vector<uint8_t> readImageRgba8(const std::filesystem::path& path,
                                                         int& width, int& height);

}  // namespace penumbra
