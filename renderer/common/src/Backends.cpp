#include "penumbra/render/Backends.h"

#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/SelfCheck.h"
#if PENUMBRA_HAVE_CUDA
#include "penumbra/render/CudaRenderer.h"
#endif

namespace penumbra::render {

Backend parseBackend(const std::string& name) {
    if (name == "cpu") return Backend::Cpu;
    if (name == "cuda") return Backend::Cuda;
    if (name == "auto") return Backend::Auto;
    throw RenderError("unknown backend '" + name + "' (cpu, cuda or auto)");
}

bool cudaBackendAvailable(std::string* detail) {
#if PENUMBRA_HAVE_CUDA
    return cudaDeviceUsable(detail);
#else
    if (detail) *detail = "built without CUDA";
    return false;
#endif
}

std::string cudaVersions() {
#if PENUMBRA_HAVE_CUDA
    return cudaRuntimeDescription();
#else
    return "built without CUDA";
#endif
}

namespace {

std::unique_ptr<Renderer> cpuRenderer(int threads, const std::string& why, std::string* chosen) {
    auto cpu = std::make_unique<CpuRenderer>(threads);
    if (chosen)
        *chosen = "cpu (" + std::to_string(cpu->threads()) + " threads" +
                  (why.empty() ? std::string() : "; " + why) + ")";
    return cpu;
}

}  // namespace

std::unique_ptr<Renderer> adoptCheckedRenderer(Backend requested, std::unique_ptr<Renderer> device,
                                               const std::string& deviceDetail, std::string* chosen,
                                               int cpuThreads) {
    const SelfCheckResult check = checkAgainstCpu(*device);
    if (check.passed || requested == Backend::Cuda) {
        if (chosen)
            *chosen = device->name() + " (" + deviceDetail + "; " +
                      (check.passed ? "self-check passed: " : "WARNING, self-check failed: ") +
                      check.summary + ")";
        return device;
    }
    return cpuRenderer(cpuThreads,
                       device->name() + " on " + deviceDetail +
                           " failed its self-check, so it is not used: " + check.summary,
                       chosen);
}

const DeviceBackend& cudaDeviceBackend() {
    static const DeviceBackend cuda{
        [](std::string* detail) { return cudaBackendAvailable(detail); },
        []() -> std::unique_ptr<Renderer> {
#if PENUMBRA_HAVE_CUDA
            return createCudaRenderer();
#else
            throw RenderError("built without CUDA");
#endif
        }};
    return cuda;
}

std::unique_ptr<Renderer> createRenderer(Backend backend, std::string* chosen, int cpuThreads,
                                         const DeviceBackend& device) {
    if (backend == Backend::Cpu) return cpuRenderer(cpuThreads, {}, chosen);
    std::string detail;
    const bool usable = device.usable(&detail);
    if (backend == Backend::Cuda && !usable)
        throw RenderError("the CUDA backend is not available: " + detail);
    if (!usable) return cpuRenderer(cpuThreads, "CUDA: " + detail, chosen);
    std::unique_ptr<Renderer> renderer;
    try {
        renderer = device.create();
    } catch (const RenderError& e) {
        if (backend == Backend::Cuda) throw;
        return cpuRenderer(cpuThreads, "CUDA on " + detail + ": " + e.what(), chosen);
    }
    return adoptCheckedRenderer(backend, std::move(renderer), detail, chosen, cpuThreads);
}

}  // namespace penumbra::render
