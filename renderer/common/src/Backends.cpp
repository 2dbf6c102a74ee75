#include "penumbra/render/Backends.h"

#include "penumbra/render/CpuRenderer.h"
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

std::unique_ptr<Renderer> createRenderer(Backend backend, std::string* chosen, int cpuThreads) {
    std::string detail;
    const bool cuda = backend != Backend::Cpu && cudaBackendAvailable(&detail);
    if (backend == Backend::Cuda && !cuda)
        throw RenderError("the CUDA backend is not available: " + detail);
#if PENUMBRA_HAVE_CUDA
    if (cuda) {
        if (chosen) *chosen = "cuda (" + detail + ")";
        return createCudaRenderer();
    }
#endif
    auto cpu = std::make_unique<CpuRenderer>(cpuThreads);
    if (chosen)
        *chosen = "cpu (" + std::to_string(cpu->threads()) + " threads" +
                  (backend == Backend::Auto ? "; CUDA: " + detail : std::string()) + ")";
    return cpu;
}

}  // namespace penumbra::render
