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

std::unique_ptr<Renderer> createRenderer(Backend backend, std::string* chosen, int cpuThreads) {
    std::string detail;
    const bool cuda = backend != Backend::Cpu && cudaBackendAvailable(&detail);
    if (backend == Backend::Cuda && !cuda)
        throw RenderError("the CUDA backend is not available: " + detail);
#if PENUMBRA_HAVE_CUDA
    if (cuda) {
        std::unique_ptr<Renderer> device;
        try {
            device = createCudaRenderer();
        } catch (const RenderError& e) {
            if (backend == Backend::Cuda) throw;
            return cpuRenderer(cpuThreads, "CUDA on " + detail + ": " + e.what(), chosen);
        }
        return adoptCheckedRenderer(backend, std::move(device), detail, chosen, cpuThreads);
    }
#endif
    return cpuRenderer(cpuThreads, backend == Backend::Auto ? "CUDA: " + detail : std::string(),
                       chosen);
}

}  // namespace penumbra::render
