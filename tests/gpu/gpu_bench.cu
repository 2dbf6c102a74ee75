// GPU benchmark (label bench; run on the device machine). At 1920×1080 (and the product's DO
// Δb = 1 at 3840×2160), Δt = 1 voxel, a camera that sees the whole volume, on 512³ and 1024³
// uint8 and 512³ float32 volumes, and the product's rows alone on 1024³ float32 (4 GiB):
//   - the ceiling: hardware trilinear fetches per second along exactly the renderer's rays (one
//     fetch per step, nothing else), and device-to-device copy bandwidth;
//   - the product renderer (CudaRenderer): EA, and DO with Δb ∈ {1, 2, 4} (one launch per
//     interval in a CUDA graph): the rows marked (graph);
//   - peers from the same run (SchedulePeers.h): persistent, resident and batched schedules, the
//     same DO launched plainly, graph without ray summaries or the stencil, and the CPU renderer.
// Prints a Markdown table; the figures go to docs/performance.md with the card's name.
#include <cuda_runtime.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "DeviceToRun.h"
#include "GpuScenes.h"
#include "SchedulePeers.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/CudaRenderer.h"
#include "penumbra/render/OcclusionBatch.h"
#include "penumbra/render/RayMath.h"

using namespace penumbra::render;
using namespace penumbra::render::gpu;

namespace {

void check(cudaError_t status, const char* what) {
    if (status != cudaSuccess) {
        std::printf("CUDA error %s in %s\n", cudaGetErrorString(status), what);
        std::exit(1);
    }
}

__constant__ FrameConstants c_ceilingFrame;

// The renderer's rays with only the fetch: the fetch-rate ceiling at its access pattern.
__global__ void fetchOnlyKernel(cudaTextureObject_t volume, float* out,
                                unsigned long long* fetches) {
    const FrameConstants& f = c_ceilingFrame;
    const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
    if (x >= f.width || y >= f.height) return;
    const RaySetup ray = setupRay(f, x, y);
    float sum = 0.0f;
    for (int k = ray.kBegin; k <= ray.kEnd; ++k) {
        const Float3 u = samplePosition(ray, k);
        sum += tex3D<float>(volume, u.x + 0.5f, u.y + 0.5f, u.z + 0.5f);
    }
    out[y * f.width + x] = sum;
    if (x == 0 && y == 0) *fetches = 0;  // counted on the host
}

struct Texture {
    cudaArray_t array = nullptr;
    cudaTextureObject_t texture = 0;
    ~Texture() {
        if (texture) cudaDestroyTextureObject(texture);
        if (array) cudaFreeArray(array);
    }
};

void makeTexture(Texture& t, const void* voxels, glm::ivec3 dims, bool u8) {
    const cudaChannelFormatDesc desc =
        u8 ? cudaCreateChannelDesc<unsigned char>() : cudaCreateChannelDesc<float>();
    const cudaExtent extent = make_cudaExtent(dims.x, dims.y, dims.z);
    check(cudaMalloc3DArray(&t.array, &desc, extent), "cudaMalloc3DArray");
    cudaMemcpy3DParms copy{};
    copy.srcPtr =
        make_cudaPitchedPtr(const_cast<void*>(voxels), dims.x * (u8 ? 1 : 4), dims.x, dims.y);
    copy.dstArray = t.array;
    copy.extent = extent;
    copy.kind = cudaMemcpyHostToDevice;
    check(cudaMemcpy3D(&copy), "cudaMemcpy3D");
    cudaResourceDesc resource{};
    resource.resType = cudaResourceTypeArray;
    resource.res.array.array = t.array;
    cudaTextureDesc texture{};
    texture.addressMode[0] = texture.addressMode[1] = texture.addressMode[2] = cudaAddressModeClamp;
    texture.filterMode = cudaFilterModeLinear;
    texture.readMode = u8 ? cudaReadModeNormalizedFloat : cudaReadModeElementType;
    check(cudaCreateTextureObject(&t.texture, &resource, &texture, nullptr),
          "cudaCreateTextureObject");
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

double copyBandwidthGBs() {
    const std::size_t bytes = std::size_t{2} << 30;
    void *a = nullptr, *b = nullptr;
    check(cudaMalloc(&a, bytes), "cudaMalloc");
    check(cudaMalloc(&b, bytes), "cudaMalloc");
    check(cudaMemset(a, 1, bytes), "cudaMemset");
    check(cudaMemcpy(b, a, bytes, cudaMemcpyDeviceToDevice), "warm-up copy");
    cudaEvent_t e0, e1;
    cudaEventCreate(&e0);
    cudaEventCreate(&e1);
    std::vector<double> ms;
    for (int i = 0; i < 5; ++i) {
        cudaEventRecord(e0);
        cudaMemcpy(b, a, bytes, cudaMemcpyDeviceToDevice);
        cudaEventRecord(e1);
        cudaEventSynchronize(e1);
        float t = 0;
        cudaEventElapsedTime(&t, e0, e1);
        ms.push_back(t);
    }
    cudaFree(a);
    cudaFree(b);
    return 2.0 * bytes / (median(ms) / 1e3) / 1e9;  // read + write
}

// The floor that the definition itself sets for DO: the occlusion update of every pixel in every
// interval (8 taps), with no ray marching at all (every ray empty, its eye depth that of the
// image centre's ray). Once with one launch per interval from global memory (the Graph scheme's
// structure), once batched in shared memory (the Batched scheme's, same tiles).
struct OcclusionOnlyOps {
    float zEye0, zEyeStep;
    __device__ RaySetup ray(int, int) const {
        RaySetup r{};
        r.kBegin = 1;
        r.kEnd = 0;
        r.kHit = kNoHit;
        r.zEye0 = zEye0;
        r.zEyeStep = zEyeStep;
        return r;
    }
    // No summary: the floor is the update itself, with the ray's depth already at hand.
    __device__ bool summary(int, int, RaySummary&) const { return false; }
    __device__ Float4 sample(const RaySetup&, int) const { return {0.0f, 0.0f, 0.0f, 0.0f}; }
    __device__ float hit(RayAccumulator&, const RaySetup&, int, int, float) const { return 0.0f; }
};

__global__ void occlusionOnlyIntervalKernel(int m, OcclusionOnlyOps ops,
                                            const float* __restrict__ current,
                                            float* __restrict__ next) {
    const FrameConstants& f = c_ceilingFrame;
    const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
    if (x >= f.width || y >= f.height) return;
    next[y * f.width + x] = occlusionIntervalPixel(f, ops, m, x, y, ImageBuffer{current, f.width},
                                                   static_cast<Float4*>(nullptr));
}

__global__ void __launch_bounds__(BatchTiling::threads, 2)
    occlusionOnlyBatchKernel(int batch, int levels, TapReach sides, int reach, OcclusionOnlyOps ops,
                             const float* __restrict__ from, float* __restrict__ to,
                             Float4* unusedAccumulators) {
    extern __shared__ float s_window[];
    const FrameConstants& f = c_ceilingFrame;
    const int m0 = batch * levels;
    if (m0 >= f.intervals) return;
    const int x0 = blockIdx.x * BatchTiling::tileX, y0 = blockIdx.y * BatchTiling::tileY;
    const PixelRect tile{x0, y0, min(x0 + BatchTiling::tileX, f.width),
                         min(y0 + BatchTiling::tileY, f.height)};
    // Never "quiet": the floor is the work of every pixel in every interval.
    occlusionBatch(f, BlockTeam{}, ops, tile, m0, min(levels, f.intervals - m0), sides, reach,
                   false, from, to, s_window, s_window + BatchTiling::windowPixels,
                   unusedAccumulators);
}

// ms per frame of the occlusion updates alone, for the frame `f` (copied to c_ceilingFrame).
struct OcclusionFloor {
    double perIntervalMs, batchedMs;
};

OcclusionFloor occlusionFloor(const FrameConstants& f) {
    check(cudaMemcpyToSymbol(c_ceilingFrame, &f, sizeof(FrameConstants)), "constants");
    const RaySetup centre = setupRay(f, f.width / 2, f.height / 2);
    const OcclusionOnlyOps ops{centre.zEye0, centre.zEyeStep};
    const std::size_t pixels = static_cast<std::size_t>(f.width) * f.height;
    float *a = nullptr, *b = nullptr;
    Float4* unused = nullptr;
    check(cudaMalloc(&a, pixels * sizeof(float)), "cudaMalloc");
    check(cudaMalloc(&b, pixels * sizeof(float)), "cudaMalloc");
    check(cudaMalloc(&unused, BatchTiling::tileX * BatchTiling::tileY * sizeof(Float4)),
          "cudaMalloc");
    check(cudaMemset(a, 0, pixels * sizeof(float)), "cudaMemset");
    cudaStream_t stream;
    check(cudaStreamCreateWithFlags(&stream, cudaStreamNonBlocking), "stream");
    const std::size_t shared = 2 * sizeof(float) * BatchTiling::windowPixels;
    check(
        cudaFuncSetAttribute(occlusionOnlyBatchKernel, cudaFuncAttributeMaxDynamicSharedMemorySize,
                             static_cast<int>(shared)),
        "shared memory");
    auto timeGraph = [&](auto launchAll) {
        cudaGraph_t graph;
        cudaGraphExec_t exec;
        check(cudaStreamBeginCapture(stream, cudaStreamCaptureModeThreadLocal), "capture");
        launchAll();
        check(cudaStreamEndCapture(stream, &graph), "capture");
        check(cudaGraphInstantiate(&exec, graph, 0), "instantiate");
        cudaEvent_t e0, e1;
        cudaEventCreate(&e0);
        cudaEventCreate(&e1);
        std::vector<double> ms;
        for (int i = 0; i < 7; ++i) {
            cudaEventRecord(e0, stream);
            cudaGraphLaunch(exec, stream);
            cudaEventRecord(e1, stream);
            check(cudaEventSynchronize(e1), "occlusion floor");
            float t = 0;
            cudaEventElapsedTime(&t, e0, e1);
            if (i >= 2) ms.push_back(t);
        }
        cudaGraphExecDestroy(exec);
        cudaGraphDestroy(graph);
        return median(ms);
    };
    OcclusionFloor out{};
    const dim3 block(16, 8), grid((f.width + 15) / 16, (f.height + 7) / 8);
    out.perIntervalMs = timeGraph([&] {
        for (int m = 0; m < f.intervals; ++m)
            occlusionOnlyIntervalKernel<<<grid, block, 0, stream>>>(m, ops, m % 2 ? b : a,
                                                                    m % 2 ? a : b);
    });
    const int reach = tapReachPixels(f);
    const TapReach sides = tapReachPerSide(f);
    const int levels = batchLevels(sides, BatchTiling::maxMargin, BatchTiling::maxLevels);
    const dim3 tiles((f.width + BatchTiling::tileX - 1) / BatchTiling::tileX,
                     (f.height + BatchTiling::tileY - 1) / BatchTiling::tileY);
    out.batchedMs = !batchFits(sides, BatchTiling::maxMargin) ? -1.0 : timeGraph([&] {
        const int batches = (f.intervals + levels - 1) / levels;
        for (int batch = 0; batch < batches; ++batch)
            occlusionOnlyBatchKernel<<<tiles, BatchTiling::threads, shared, stream>>>(
                batch, levels, sides, reach, ops, batch % 2 ? b : a, batch % 2 ? a : b, unused);
    });
    cudaStreamDestroy(stream);
    cudaFree(a);
    cudaFree(b);
    cudaFree(unused);
    return out;
}

constexpr int width = 1920, height = 1080;

struct Row {
    std::string volume, variant;
    double ms, samplesPerSecond, fractionOfCeiling;
};

}  // namespace

int main(int argc, char** argv) {
    // Line by line into the log, so that a run cut short still leaves the rows it timed.
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    std::string device;
    if (!deviceToRun(&device)) return kSkipped;
    const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
    // --profile: one DO Δb = 1 frame of the 512³ uint8 case with the graph scheme, then one with
    // the batched scheme, and nothing else: a short program for Nsight Compute to profile one
    // kernel of each (run-on-device.sh --profile).
    if (argc > 1 && std::string(argv[1]) == "--profile") {
        const glm::ivec3 dims{512, 512, 512};
        const std::vector<uint8_t> voxels = volumeU8(dims);
        Scene scene = seismicTestScene(dims, VoxelFormat::UInt8, voxels.data());
        scene.params.step = 1.0f;
        std::vector<uint8_t> rgba;
        CudaRenderer product;
        RenderStats stats = product.renderRgba8(scene, 1920, 1080, rgba);
        std::printf("graph (product): %.3f ms, %d intervals\n", product.lastGpuMilliseconds(),
                    stats.intervals);
        PeerRenderer batched(PeerRenderer::Scheme::Batched);
        stats = batched.renderRgba8(scene, 1920, 1080, rgba);
        std::printf("batched: %.3f ms, %d intervals\n", batched.lastGpuMilliseconds(),
                    stats.intervals);
        // The occlusion updates alone on the same frame: the floor kernel that Nsight compares
        // with the product's interval kernel.
        scene.params.shading = Shading::DirectionalOcclusion;
        scene.params.occlusionInterval = 1;
        const FrameConstants f = prepareFrame(scene, 1920, 1080).constants;
        const OcclusionFloor floor = occlusionFloor(f);
        std::printf("occlusion floor: %.3f ms with a launch per interval\n", floor.perIntervalMs);
        return 0;
    }
    const double bandwidth = copyBandwidthGBs();
    std::printf("device-to-device copy: %.0f GB/s (read + write)\n", bandwidth);
    int failedVariants = 0;
    struct VolumeCase {
        const char* name;
        glm::ivec3 dims;
        bool u8;
        bool productOnly = false;  // the product's rows only (no peers, no CPU frame)
    };
    std::vector<VolumeCase> cases = {{"512^3 uint8", {512, 512, 512}, true},
                                     {"1024^3 uint8", {1024, 1024, 1024}, true},
                                     {"512^3 float32", {512, 512, 512}, false},
                                     {"1024^3 float32", {1024, 1024, 1024}, false, true}};
    if (quick) cases = {{"256^3 uint8", {256, 256, 256}, true}};
    // --case NAME[,NAME…]: only the volume cases of those names (e.g. "1024^3 uint8"), for short
    // runs.
    if (argc > 2 && std::string(argv[1]) == "--case") {
        const std::string wanted = std::string(",") + argv[2] + ",";
        cases.erase(std::remove_if(cases.begin(), cases.end(),
                                   [&](const VolumeCase& c) {
                                       return wanted.find(std::string(",") + c.name + ",") ==
                                              std::string::npos;
                                   }),
                    cases.end());
    }
    std::vector<Row> rows;
    CudaRenderer cuda;   // the product: graph rows with the product's settings
    PeerRenderer peers;  // every other row (SchedulePeers.h)
    for (const VolumeCase& vc : cases) {
        std::vector<uint8_t> u8;
        std::vector<float> f32;
        const auto t0 = std::chrono::steady_clock::now();
        if (vc.u8)
            u8 = volumeU8(vc.dims);
        else
            f32 = volumeF32(vc.dims);
        std::printf("\n%s: generated in %.1f s\n", vc.name,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        Scene scene = vc.u8 ? seismicTestScene(vc.dims, VoxelFormat::UInt8, u8.data())
                            : seismicTestScene(vc.dims, VoxelFormat::Float32, f32.data());
        scene.params.step = 1.0f;

        // Ceiling at the renderer's access pattern.
        const PreparedFrame prepared = prepareFrame(scene, width, height);
        Texture texture;
        makeTexture(texture, scene.volume.voxels, vc.dims, vc.u8);
        check(cudaMemcpyToSymbol(c_ceilingFrame, &prepared.constants, sizeof(FrameConstants)),
              "constants");
        float* out = nullptr;
        unsigned long long* counter = nullptr;
        check(cudaMalloc(&out, sizeof(float) * width * height), "cudaMalloc");
        check(cudaMalloc(&counter, sizeof(unsigned long long)), "cudaMalloc");
        const dim3 block(16, 8), grid((width + 15) / 16, (height + 7) / 8);
        cudaEvent_t e0, e1;
        cudaEventCreate(&e0);
        cudaEventCreate(&e1);
        std::vector<double> ceilingMs;
        for (int i = 0; i < 7; ++i) {
            cudaEventRecord(e0);
            fetchOnlyKernel<<<grid, block>>>(texture.texture, out, counter);
            cudaEventRecord(e1);
            check(cudaEventSynchronize(e1), "fetch-only kernel");
            float t = 0;
            cudaEventElapsedTime(&t, e0, e1);
            if (i >= 2) ceilingMs.push_back(t);
        }
        cudaFree(out);
        cudaFree(counter);
        // Fetches: every in-box step of every ray (the renderer's DO sample count).
        scene.params.shading = Shading::DirectionalOcclusion;
        Image probeImage;
        probeImage.resize(width, height);
        const RenderStats probe = cuda.render(scene, probeImage);
        const double fetchRate = probe.samples / (median(ceilingMs) / 1e3);
        std::printf(
            "ceiling: %.3f ms per frame of %llu fetches along the renderer's rays = %.1f G "
            "fetches/s\n",
            median(ceilingMs), static_cast<unsigned long long>(probe.samples), fetchRate / 1e9);
        rows.push_back({vc.name, "ceiling: fetch only", median(ceilingMs), fetchRate, 1.0});

        // The occlusion updates alone for DO Δb = 1 on this frame: the definition's own floor.
        {
            Scene doScene = scene;
            doScene.params.shading = Shading::DirectionalOcclusion;
            doScene.params.occlusionInterval = 1;
            FrameConstants f = prepareFrame(doScene, width, height).constants;
            // With the 3×3 stencil (the default) and with the 8 bilinear taps it replaces.
            for (int stencil : {1, 0}) {
                f.occlusionStencil = stencil;
                const OcclusionFloor floor = occlusionFloor(f);
                const std::string taps = stencil ? "" : ", 8 taps";
                std::printf(
                    "floor, occlusion updates only (DO db=1, %d intervals, reach %d px%s): %.3f "
                    "ms with a launch per interval, %.3f ms batched\n",
                    f.intervals, tapReachPixels(f), taps.c_str(), floor.perIntervalMs,
                    floor.batchedMs);
                rows.push_back({vc.name,
                                "floor: occlusion updates only, launch per interval" + taps,
                                floor.perIntervalMs, 0.0, 0.0});
                rows.push_back({vc.name, "floor: occlusion updates only, batched" + taps,
                                floor.batchedMs, 0.0, 0.0});
            }
        }
        std::map<std::string, std::vector<uint8_t>> lastImages;  // variant → its last frame
        bool peerSwitchesOff = false;  // ray summaries or the stencil off (peers only)
        auto timeCuda = [&](const char* variant, Shading shading, int interval,
                            PeerRenderer::Scheme scheme, int repeats,
                            Quality quality = Quality::Final, int atWidth = ::width,
                            int atHeight = ::height) {
            scene.params.quality = quality;
            // The 3D view renders at resolutionScale() of its size while the user drags.
            const int width = static_cast<int>(atWidth * scene.params.resolutionScale()),
                      height = static_cast<int>(atHeight * scene.params.resolutionScale());
            scene.params.shading = shading;
            scene.params.occlusionInterval = interval;
            // The product renderer has the graph schedule with ray summaries and the stencil on;
            // anything else is a peer.
            const bool product = scheme == PeerRenderer::Scheme::Graph && !peerSwitchesOff;
            peers.setScheme(scheme);
            std::vector<uint8_t> rgba;
            std::vector<double> ms;
            RenderStats stats;
            try {
                for (int i = 0; i < repeats + 2; ++i) {
                    stats = product ? cuda.renderRgba8(scene, width, height, rgba)
                                    : peers.renderRgba8(scene, width, height, rgba);
                    if (i >= 2)
                        ms.push_back(product ? cuda.lastGpuMilliseconds()
                                             : peers.lastGpuMilliseconds());
                }
            } catch (const RenderError& e) {
                // One scheme failing must not cost the run its other rows and peers.
                std::printf("%-34s FAILED: %s\n", variant, e.what());
                failedVariants += 1;
                return;
            }
            lastImages[variant] = rgba;
            const double t = median(ms);
            const double rate = stats.samples / (t / 1e3);
            rows.push_back({vc.name, variant, t, rate, rate / fetchRate});
            scene.params.quality = Quality::Final;
            std::printf(
                "%-34s %8.3f ms  %6.1f fps  %7.1f G samples/s  %5.1f %% of ceiling  (%d "
                "intervals)\n",
                variant, t, 1e3 / t, rate / 1e9, 100.0 * rate / fetchRate, stats.intervals);
        };
        timeCuda("EA", Shading::EmissionAbsorption, 1, PeerRenderer::Scheme::Graph, 7);
        for (int interval : {1, 2, 4}) {
            const std::string name = "DO db=" + std::to_string(interval) + " (graph)";
            timeCuda(name.c_str(), Shading::DirectionalOcclusion, interval,
                     PeerRenderer::Scheme::Graph, 7);
        }
        // A 4K monitor's frame (issue 45: ≤ 40 ms at Δb = 1 on an H100).
        timeCuda("DO db=1 (graph, 3840x2160)", Shading::DirectionalOcclusion, 1,
                 PeerRenderer::Scheme::Graph, 5, Quality::Final, 3840, 2160);
        if (vc.productOnly) {
            timeCuda("DO dragging: 960x540, 2dt, db=2 (graph)", Shading::DirectionalOcclusion, 1,
                     PeerRenderer::Scheme::Graph, 7, Quality::Interactive);
            continue;
        }
        for (int interval : {1, 2, 4}) {
            const std::string name = "DO db=" + std::to_string(interval) + " (persistent)";
            timeCuda(name.c_str(), Shading::DirectionalOcclusion, interval,
                     PeerRenderer::Scheme::Persistent, 7);
        }
        for (int interval : {1, 2, 4}) {
            const std::string name = "DO db=" + std::to_string(interval) + " (resident)";
            timeCuda(name.c_str(), Shading::DirectionalOcclusion, interval,
                     PeerRenderer::Scheme::Resident, 7);
        }
        for (int interval : {1, 2, 4}) {
            const std::string name = "DO db=" + std::to_string(interval) + " (batched)";
            timeCuda(name.c_str(), Shading::DirectionalOcclusion, interval,
                     PeerRenderer::Scheme::Batched, 7);
            if (peers.lastScheme() != PeerRenderer::Scheme::Batched)
                std::printf("  (fell back to graph: the taps reach too far)\n");
        }
        // DO Δb = 1 with Graph and with Batched, rows "DO db=1 (graph, <what>)" and "(batched, …)".
        auto timeGraphAndBatched = [&](const std::string& what) {
            for (auto [name, scheme] : {std::pair{"graph", PeerRenderer::Scheme::Graph},
                                        std::pair{"batched", PeerRenderer::Scheme::Batched}}) {
                const std::string variant = std::string("DO db=1 (") + name + ", " + what + ")";
                timeCuda(variant.c_str(), Shading::DirectionalOcclusion, 1, scheme, 7);
            }
        };
        // What the rays' summaries save: the set-up of every ray in every interval instead.
        peers.setRaySummaries(false);
        peerSwitchesOff = true;
        timeGraphAndBatched("no ray summaries");
        peers.setRaySummaries(true);
        // What the 3×3 stencil saves: the 8 bilinear taps it replaces (the same value up to float
        // rounding, so the 8-bit image may differ by one step in a few bytes).
        peers.setOcclusionStencil(false);
        timeGraphAndBatched("8 taps");
        peers.setOcclusionStencil(true);
        peerSwitchesOff = false;
        for (const char* scheme : {"graph", "batched"}) {
            const auto& reference = lastImages[std::string("DO db=1 (") + scheme + ")"];
            const auto& taps = lastImages[std::string("DO db=1 (") + scheme + ", 8 taps)"];
            int largest = taps.size() == reference.size() ? 0 : 256;
            std::size_t differing = 0;
            for (std::size_t i = 0; i < std::min(taps.size(), reference.size()); ++i) {
                const int d = std::abs(int(taps[i]) - int(reference[i]));
                differing += d != 0;
                largest = std::max(largest, d);
            }
            std::printf("DO db=1 (%s, 8 taps) vs stencil: %zu of %zu bytes differ, by at most %d\n",
                        scheme, differing, reference.size(), largest);
            failedVariants += largest > 1;
        }
        // Every scheme must give the graph scheme's image: compare the frames just timed.
        for (int interval : {1, 2, 4}) {
            const std::string suffix = "DO db=" + std::to_string(interval);
            const auto& reference = lastImages[suffix + " (graph)"];
            std::vector<std::string> schemes = {"persistent", "resident", "batched"};
            if (interval == 1)
                schemes.insert(schemes.end(),
                               {"graph, no ray summaries", "batched, no ray summaries"});
            for (const std::string& scheme : schemes) {
                const auto& other = lastImages[suffix + " (" + scheme + ")"];
                std::size_t differing = other.size() == reference.size() ? 0 : reference.size();
                for (std::size_t i = 0; i < std::min(other.size(), reference.size()); ++i)
                    differing += other[i] != reference[i];
                std::printf("%s (%s) vs graph: %zu of %zu bytes differ\n", suffix.c_str(),
                            scheme.c_str(), differing, reference.size());
                failedVariants += differing != 0;
            }
        }
        // Issue "Light from any direction": the product under a light 35° off the view axis (the
        // ellipse's 8 taps), against the headlight rows above; goal ≤ 1.25× at Δb = 1 and 4.
        scene.params.light = glm::vec3(-0.4056f, 0.4056f, 0.8192f);
        for (int interval : {1, 4}) {
            const std::string name = "DO db=" + std::to_string(interval) + " (graph, tilted light)";
            timeCuda(name.c_str(), Shading::DirectionalOcclusion, interval,
                     PeerRenderer::Scheme::Graph, 7);
        }
        scene.params.light = glm::vec3(0.0f, 0.0f, 1.0f);
        // What the view shows while the user drags: half the size, 2Δt, 2Δb.
        timeCuda("DO dragging: 960x540, 2dt, db=2 (graph)", Shading::DirectionalOcclusion, 1,
                 PeerRenderer::Scheme::Graph, 7, Quality::Interactive);
        timeCuda("DO dragging: 960x540, 2dt, db=2 (batched)", Shading::DirectionalOcclusion, 1,
                 PeerRenderer::Scheme::Batched, 7, Quality::Interactive);
        // Less shared memory for accumulators leaves more L1 for the texture and tap reads.
        peers.setResidentSharedLimit(96 * 1024);
        timeCuda("DO db=1 (resident, 96 KiB shared)", Shading::DirectionalOcclusion, 1,
                 PeerRenderer::Scheme::Resident, 7);
        peers.setResidentSharedLimit(0);
        timeCuda("DO db=1 (plain launches)", Shading::DirectionalOcclusion, 1,
                 PeerRenderer::Scheme::Plain, 5);
        // The interval's stages one by one (issue 45 §1), each with a launch per interval like
        // the row above: set-up, + sampling, + compositing; the full interval less the last is
        // the occlusion update.
        {
            const char* stageNames[] = {"set-up only", "set-up + sampling",
                                        "set-up + sampling + compositing"};
            double stageMs[4] = {0.0, 0.0, 0.0, 0.0};
            for (int stages = 1; stages <= 3; ++stages) {
                peers.setStagesOnly(stages);
                const std::string name =
                    std::string("DO db=1 (plain launches, ") + stageNames[stages - 1] + ")";
                timeCuda(name.c_str(), Shading::DirectionalOcclusion, 1,
                         PeerRenderer::Scheme::Plain, 5);
                if (!rows.empty() && rows.back().variant == name) stageMs[stages] = rows.back().ms;
            }
            peers.setStagesOnly(0);
            double fullMs = 0.0;
            for (const Row& r : rows)
                if (r.volume == vc.name && r.variant == "DO db=1 (plain launches)") fullMs = r.ms;
            scene.params.shading = Shading::DirectionalOcclusion;
            scene.params.occlusionInterval = 1;
            const int intervals = prepareFrame(scene, width, height).constants.intervals;
            const char* what[] = {"ray set-up", "sampling", "compositing", "occlusion update"};
            const double upTo[] = {stageMs[1], stageMs[2], stageMs[3], fullMs};
            for (int s = 0; s < 4; ++s) {
                const double ms = upTo[s] - (s == 0 ? 0.0 : upTo[s - 1]);
                std::printf("stage %-18s %8.3f ms per frame, %6.2f us per interval (%d)\n", what[s],
                            ms, 1e3 * ms / intervals, intervals);
            }
        }
        peers.setScheme(PeerRenderer::Scheme::Graph);

        // The CPU renderer on the same scene (all cores of this machine), one frame each.
        {
            CpuRenderer cpu(0);
            Image image;
            image.resize(width, height);
            for (Shading shading : {Shading::EmissionAbsorption, Shading::DirectionalOcclusion}) {
                scene.params.shading = shading;
                scene.params.occlusionInterval = 1;
                const RenderStats stats = cpu.render(scene, image);
                const double rate = stats.samples / (stats.milliseconds / 1e3);
                const std::string name =
                    std::string("CPU ") +
                    (shading == Shading::EmissionAbsorption ? "EA" : "DO db=1") + " (" +
                    std::to_string(cpu.threads()) + " threads)";
                rows.push_back({vc.name, name, stats.milliseconds, rate, rate / fetchRate});
                std::printf("%-34s %8.1f ms  %7.3f G samples/s\n", name.c_str(), stats.milliseconds,
                            rate / 1e9);
            }
        }
    }
    std::printf(
        "\n| volume | variant | ms/frame | fps | G samples/s | fraction of fetch ceiling "
        "|\n|---|---|---|---|---|---|\n");
    for (const Row& r : rows)
        std::printf("| %s | %s | %.3f | %.1f | %.2f | %.2f |\n", r.volume.c_str(),
                    r.variant.c_str(), r.ms, 1e3 / r.ms, r.samplesPerSecond / 1e9,
                    r.fractionOfCeiling);
    std::printf("\ncopy bandwidth: %.0f GB/s; device: %s\n", bandwidth, device.c_str());
    return failedVariants == 0 ? 0 : 1;
}
