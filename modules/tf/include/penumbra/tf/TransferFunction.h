#pragma once

#include "penumbra/data/Export.h"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace penumbra {

using Rgba = std::array<float, 4>;  // non-premultiplied, each in [0, 1]

struct PENUMBRA_DATA_EXPORT ColorPoint {
    double position = 0.0;  // in [0, 1] across the value range
    float r = 0, g = 0, b = 0;
    bool operator==(const ColorPoint&) const = default;
};

struct PENUMBRA_DATA_EXPORT OpacityPoint {
    double position = 0.0;  // in [0, 1] across the value range
    float opacity = 0.0f;
    bool operator==(const OpacityPoint&) const = default;
};

// A transfer function: colour control points and a separate opacity curve, both piecewise
// linear over [valueMin, valueMax] (amplitudes). Outside the range the end values hold.
// For uint8 volumes it is baked into the renderer's 256 RGBA entries (one per code); for float32
// volumes into a finer table over the same range, interpolated at float precision.
class PENUMBRA_DATA_EXPORT TransferFunction {
  public:
    std::string name = "custom";
    double valueMin = -1.0;
    double valueMax = 1.0;
    std::vector<ColorPoint> colors;     // sorted by position, at least one
    std::vector<OpacityPoint> opacity;  // sorted by position, at least one

    Rgba evaluate(double value) const;
    // Colour only (for slice colormaps), as 8-bit RGB.
    std::array<uint8_t, 3> color8(double value) const;
    // `entries` RGBA samples at valueMin + i/(entries − 1) · (valueMax − valueMin).
    std::vector<Rgba> table(int entries) const;
    // One RGBA per uint8 code, for a volume whose code c means amplitude offset + scale · c.
    std::vector<Rgba> tableForCodes(double offset, double scale) const;

    void sortPoints();
    bool operator==(const TransferFunction&) const = default;

    // Presets. The value range is a symmetric ±clip for seismic amplitudes.
    static TransferFunction gray(double clip);
    static TransferFunction seismic(double clip);          // red-white-blue, opaque ramp
    static TransferFunction seismicHideZero(double clip);  // red-white-blue, near-zero transparent
    static TransferFunction preset(const std::string& name, double clip);  // throws on unknown
    static std::vector<std::string> presetNames();
};

PENUMBRA_DATA_EXPORT nlohmann::json toJson(const TransferFunction& tf);
// Throws penumbra::Error naming `source` on malformed input.
PENUMBRA_DATA_EXPORT TransferFunction transferFunctionFromJson(
    const nlohmann::json& json, const std::string& source = "transfer function");
PENUMBRA_DATA_EXPORT void saveTransferFunction(const std::filesystem::path& path,
                                               const TransferFunction& tf);
PENUMBRA_DATA_EXPORT TransferFunction loadTransferFunction(const std::filesystem::path& path);

}  // namespace penumbra
