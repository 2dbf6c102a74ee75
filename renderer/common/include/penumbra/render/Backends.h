#pragma once

#include <memory>
#include <string>

#include "penumbra/render/Renderer.h"

namespace penumbra::render {

enum class Backend { Cpu, Cuda, Auto };

// "cpu", "cuda" or "auto"; throws RenderError otherwise.
Backend parseBackend(const std::string& name);

// Whether the CUDA backend was built and a CUDA device is usable now. `detail` receives the
// device's name or why none is usable ("built without CUDA", "no CUDA device", the driver's
// message...). A missing device is not an error.
bool cudaBackendAvailable(std::string* detail = nullptr);

// "CUDA runtime 13.0, driver 13.0" or why there is none (for About boxes and logs).
std::string cudaVersions();

// Auto picks CUDA when a device is present and its renderer passes the self-check against the
// CPU renderer (SelfCheck.h), else the CPU. Asking for CUDA explicitly where there is none throws
// RenderError with the reason. `chosen` (if given) says which and why.
std::unique_ptr<Renderer> createRenderer(Backend backend, std::string* chosen = nullptr,
                                         int cpuThreads = 0);

// Takes a device renderer into use only after checkAgainstCpu. Auto keeps it if it passes and
// otherwise falls back to the CPU renderer, saying why in `chosen`; Cuda, asked for by name, keeps
// it either way, with a failure in `chosen` as a warning. createRenderer calls this with the CUDA
// renderer; the tests call it with deliberately wrong ones.
std::unique_ptr<Renderer> adoptCheckedRenderer(Backend requested, std::unique_ptr<Renderer> device,
                                               const std::string& deviceDetail, std::string* chosen,
                                               int cpuThreads = 0);

}  // namespace penumbra::render
