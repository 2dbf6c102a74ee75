#pragma once

// The start of every GPU test: whether there is a device to run on (the benchmark of the CPU's
// occlusion work shares GpuScenes.h without CUDA, so this lives apart).
#include <cstdio>
#include <string>

#include "penumbra/render/CudaRenderer.h"

namespace penumbra::render::gpu {

// ctest's SKIP_RETURN_CODE for the gpu tests (tests/gpu/CMakeLists.txt).
inline constexpr int kSkipped = 77;

// Whether a CUDA device can run the test; prints "device: …", or "SKIP: …" with the reason
// (also left in `description` if given).
inline bool deviceToRun(std::string* description = nullptr) {
    std::string device;
    const bool usable = cudaDeviceUsable(&device);
    std::printf("%s: %s\n", usable ? "device" : "SKIP", device.c_str());
    if (description) *description = device;
    return usable;
}

}  // namespace penumbra::render::gpu
