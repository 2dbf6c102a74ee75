#pragma once

#include <functional>
#include <memory>
#include <string>
#include "penumbra/render/Export.h"

#include "penumbra/render/Renderer.h"

namespace penumbra::render {

enum class Backend { Cpu, Cuda, Auto };

// "cpu", "cuda" or "auto"; throws RenderError otherwise.
PENUMBRA_RENDER_EXPORT Backend parseBackend(const std::string& name);

// Whether the CUDA backend was built and a CUDA device is usable now. `detail` receives the
// device's name or why none is usable ("built without CUDA", "no CUDA device", the driver's
// message...). A missing device is not an error.
// Throws nothing.
PENUMBRA_RENDER_EXPORT bool cudaBackendAvailable(std::string* detail = nullptr);

// "CUDA runtime 13.0, driver 13.0" or why there is none (for About boxes and logs). Throws
// nothing.
PENUMBRA_RENDER_EXPORT std::string cudaVersions();

// A device backend that createRenderer may use: whether it is usable now, and how to make its
// renderer. The built-in one is CUDA's (or says "built without CUDA"); tests pass their own,
// which count their calls or make deliberately wrong renderers.
struct PENUMBRA_RENDER_EXPORT DeviceBackend {
    std::function<bool(std::string* detail)> usable;
    std::function<std::unique_ptr<Renderer>()> create;
};
PENUMBRA_RENDER_EXPORT const DeviceBackend& cudaDeviceBackend();

// Auto picks the device backend when it is usable and its renderer passes the self-check against
// the CPU renderer (SelfCheck.h), else the CPU. Asking for CUDA explicitly where there is none
// throws RenderError with the reason. Cpu never asks the device backend anything, so no device
// context is created. `chosen` (if given) says which and why.
PENUMBRA_RENDER_EXPORT std::unique_ptr<Renderer> createRenderer(
    Backend backend, std::string* chosen = nullptr, int cpuThreads = 0,
    const DeviceBackend& device = cudaDeviceBackend());

// Takes a device renderer into use only after checkAgainstCpu. Auto keeps it if it passes and
// otherwise falls back to the CPU renderer, saying why in `chosen`; Cuda, asked for by name, keeps
// it either way, with a failure in `chosen` as a warning. createRenderer calls this with the CUDA
// renderer; the tests call it with deliberately wrong ones. Throws nothing (a failing device
// renderer is reported in `chosen`).
PENUMBRA_RENDER_EXPORT std::unique_ptr<Renderer> adoptCheckedRenderer(
    Backend requested, std::unique_ptr<Renderer> device, const std::string& deviceDetail,
    std::string* chosen, int cpuThreads = 0);

}  // namespace penumbra::render
