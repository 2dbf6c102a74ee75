#pragma once

#include <vector>

#include <glm/glm.hpp>

namespace penumbra::render {

// Absolute differences per channel (r, g, b, α) between two images of the same size: the
// parity measure of the GPU tests and of the backend self-check.
struct ChannelDifference {
    double max[4] = {0, 0, 0, 0};
    double mean[4] = {0, 0, 0, 0};
    double outlierFraction = 0.0;  // pixels with any channel off by more than the threshold
};

ChannelDifference compareImages(const std::vector<glm::vec4>& a, const std::vector<glm::vec4>& b,
                                double outlierThreshold = 0.03);

// How far a CUDA image may be from the CPU oracle's, per channel. tests/gpu/gpu_parity.cpp
// derives it from the texture units' 8-bit fixed-point trilinear weights; the largest difference
// measured on an H100 was 0.0021 (docs/gpu.md).
inline constexpr double kParityMaxDifference = 0.03;
inline constexpr double kParityMeanDifference = 0.002;

// Every channel within kParityMaxDifference, and the mean of the colour channels' mean differences
// within kParityMeanDifference.
bool withinParityTolerance(const ChannelDifference& d);

}  // namespace penumbra::render
