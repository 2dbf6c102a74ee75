#pragma once

#include <filesystem>
#include <optional>

#include "penumbra/seismic/Dataset.h"
#include "penumbra/seismic/Segy.h"

namespace penumbra {

struct ImportOptions {
    SegyReadOptions read;
    VoxelType output = VoxelType::Float32;  // float32 as stored, or quantised to uint8
    QuantizeOptions quantize;               // for uint8 output
    std::optional<int> epsg;                // CRS of the CDP coordinates
};

struct ImportResult {
    SegyInfo info;
    std::filesystem::path volumePath;
    std::filesystem::path surveyPath;
    VolumeStatistics statistics;
};

// Imports a SEG-Y file into a dataset folder (created if needed). Progress runs 0 → 1 over the
// header scan, the trace read and the statistics; returning false cancels, and a cancelled or
// failed import leaves no volume or survey file behind.
ImportResult importSegy(const std::filesystem::path& segyPath,
                        const std::filesystem::path& outputFolder,
                        const ImportOptions& options = {}, const ProgressCallback& progress = {});

}  // namespace penumbra
