// GPU parity: the CUDA backend against the CPU oracle on the same scenes (EA and DO, uint8 and
// float32, several cameras and occlusion intervals). Prints max and mean absolute difference per
// channel and fails outside the tolerance.
//
// Where the difference comes from: CUDA's texture units compute trilinear weights in 9-bit fixed
// point with 8 fractional bits (CUDA C++ Programming Guide, "Texture Fetching: Linear Filtering"),
// the CPU in float. A weight is then off by up to 1/512, so an interpolated sample moves by at
// most 3 · (1/512) of the largest step between neighbouring voxels along the three axes — here
// up to ~0.6 % of the amplitude range (1.5 uint8 codes). Through the transfer function's steepest
// slope (opacity 0.25 over 0.7 of the half-range, colour 0.8 over the half-range) that is at most
// 0.004 of opacity and 0.01 of colour per sample. A pixel is a convex combination of its
// samples' colours (weights sum to its α ≤ 1), so its colour moves by about the per-sample bound,
// plus what the changed opacities do to the weights and, for DO, to V. Hence the tolerance: max
// 0.03 per channel and mean 0.002. The same CPU renderer with weights quantised the way the
// hardware does (Fixed8Round / Fixed8Truncate) is reported alongside, to show that the
// remaining difference is those weights.
//
// The view with a horizon surface is judged differently: where a ray grazes the surface or the
// rim of a hole in it, nvcc's fused multiply-adds can move the crossing by a rounding error and
// flip a pixel between "hits the surface" and "passes", a difference of a whole colour in that
// pixel. There the mean tolerance holds and at most 0.2 % of the pixels may exceed 0.03.
//
// The product renderer (CudaRenderer, graph schedule) is the reference for the schedule peers of
// SchedulePeers.h, which must give its image bit for bit. At the end, the self-check the
// application runs before it uses a CUDA renderer (SelfCheck.h) must pass with the product and
// every peer, and --backend auto must choose CUDA.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "DeviceToRun.h"
#include "Fixed8Renderer.h"
#include "GpuScenes.h"
#include "SchedulePeers.h"
#include "penumbra/render/Backends.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/CudaRenderer.h"
#include "penumbra/render/SelfCheck.h"

using namespace penumbra::render;
using namespace penumbra::render::gpu;

int main() {
    if (!deviceToRun()) return kSkipped;
    const glm::ivec3 dims{96, 80, 72};
    const auto u8 = volumeU8(dims);
    const auto f32 = volumeF32(dims);
    CudaRenderer cuda;  // the product (graph schedule): the reference for the peers
    PeerRenderer persistent(PeerRenderer::Scheme::Persistent);
    PeerRenderer resident(PeerRenderer::Scheme::Resident);
    PeerRenderer batched(PeerRenderer::Scheme::Batched);
    // Graph with every ray set up again in every interval: the rays' summaries change no bit.
    PeerRenderer unsummarised(PeerRenderer::Scheme::Graph);
    unsummarised.setRaySummaries(false);
    struct OtherScheme {
        const char* name;
        Renderer* renderer;
    };
    const OtherScheme otherSchemes[] = {{"persistent", &persistent},
                                        {"resident", &resident},
                                        {"batched", &batched},
                                        {"graph without ray summaries", &unsummarised}};
    // Graph with the occlusion taps read one by one instead of as the 3×3 stencil (RayMath.h):
    // the same values up to rounding. Each is within 1.5e-6 of the exact mean
    // (renderer/cpu/tests/test_stencil.cpp), so they differ by at most 3e-6 per update, which a
    // mean times a transmittance ≤ 1 carries on undiminished at worst and the intervals add up.
    PeerRenderer eightTaps(PeerRenderer::Scheme::Graph);
    eightTaps.setOcclusionStencil(false);
    int stencilMismatches = 0, stencilChecks = 0;
    double worstStencil = 0.0;
    int batchedRuns = 0;
    int schemeMismatches = 0, schemeChecks = 0;
    CpuRenderer exact(0);
    test::Fixed8Renderer rounded(CpuRenderer::Weights::Fixed8Round),
        truncated(CpuRenderer::Weights::Fixed8Truncate);
    const double maxTolerance = kParityMaxDifference, meanTolerance = kParityMeanDifference;
    int failures = 0, cases = 0;
    double worstMax = 0.0, worstMean = 0.0;
    // The other barrier schemes must give the graph scheme's image bit for bit: the per-pixel
    // code is the same.
    auto compareSchemes = [&](const Scene& scene, const Image& graph, const char* format,
                              int interval, const char* view) {
        for (const OtherScheme& o : otherSchemes) {
            Image other;
            other.resize(graph.width, graph.height);
            try {
                o.renderer->render(scene, other);
            } catch (const RenderError& e) {
                std::printf("%s scheme failed: %s\n", o.name, e.what());
            }
            ++schemeChecks;
            batchedRuns +=
                o.renderer == &batched && batched.lastScheme() == PeerRenderer::Scheme::Batched;
            if (other.pixels != graph.pixels) {
                ++schemeMismatches;
                std::printf("%s scheme differs from graph: %s db=%d %s\n", o.name, format, interval,
                            view);
            }
        }
    };
    std::printf("%-7s %-3s %-2s %-22s | %-36s | %-10s | %s\n", "volume", "sh", "db", "camera",
                "max |cuda-cpu| r g b a", "mean(rgb)", "vs fixed8 round/trunc (max rgb)");
    struct View {
        const char* name;
        float az, el;
        bool ortho;
    };
    const View views[] = {{"persp az30 el20", 30, 20, false},
                          {"persp az200 el-30", 200, -30, false},
                          {"ortho az90 el60", 90, 60, true},
                          {"persp az60 el35 horizon", 60, 35, false},
                          {"persp az30 el20 curtain", 30, 20, false}};
    const TestSurface surface = testSurface(dims);
    for (int format = 0; format < 2; ++format) {
        Scene scene = format == 0 ? seismicTestScene(dims, VoxelFormat::UInt8, u8.data())
                                  : seismicTestScene(dims, VoxelFormat::Float32, f32.data());
        for (const View& v : views) {
            scene.camera = viewing(dims, v.az, v.el, v.ortho);
            // The orthographic view also has the 3D view's three slice planes (rays stop there).
            scene.planes.clear();
            if (v.ortho) scene.planes = {{0, 40.5f}, {1, 33.0f}, {2, 30.25f}};
            // An arbitrary line's curtain of two walls (rays stop at it like at a plane).
            scene.curtain.clear();
            if (std::string(v.name).find("curtain") != std::string::npos)
                scene.curtain = {{5.5f, 8.25f, 60.0f, 50.5f}, {60.0f, 50.5f, 70.0f, 10.0f}};
            const bool withSurface = std::string(v.name).find("horizon") != std::string::npos;
            scene.surfaces.clear();
            if (withSurface) scene.surfaces = {surface.view()};
            for (Shading shading : {Shading::EmissionAbsorption, Shading::DirectionalOcclusion}) {
                for (int interval : {1, 2, 4}) {
                    if (shading == Shading::EmissionAbsorption && interval > 1) continue;
                    scene.params.shading = shading;
                    scene.params.occlusionInterval = interval;
                    Image gpu, cpu, cpuRound, cpuTrunc;
                    for (Image* im : {&gpu, &cpu, &cpuRound, &cpuTrunc}) im->resize(192, 144);
                    const RenderStats graphStats = cuda.render(scene, gpu);
                    if (shading == Shading::DirectionalOcclusion) {
                        Image taps;
                        taps.resize(192, 144);
                        eightTaps.render(scene, taps);
                        double largest = 0.0;
                        for (std::size_t i = 0; i < taps.pixels.size(); ++i)
                            for (int c = 0; c < 4; ++c)
                                largest = std::max<double>(
                                    largest, std::fabs(taps.pixels[i][c] - gpu.pixels[i][c]));
                        worstStencil = std::max(worstStencil, largest);
                        ++stencilChecks;
                        if (largest > 3e-6 * graphStats.intervals) {
                            ++stencilMismatches;
                            std::printf("8 taps differ from the stencil by %.3g: %s db=%d %s\n",
                                        largest, format == 0 ? "uint8" : "float32", interval,
                                        v.name);
                        }
                        compareSchemes(scene, gpu, format == 0 ? "uint8" : "float32", interval,
                                       v.name);
                    }
                    exact.render(scene, cpu);
                    rounded.render(scene, cpuRound);
                    truncated.render(scene, cpuTrunc);
                    const ChannelDifference d = compareImages(gpu.pixels, cpu.pixels);
                    const ChannelDifference dr = compareImages(gpu.pixels, cpuRound.pixels);
                    const ChannelDifference dt = compareImages(gpu.pixels, cpuTrunc.pixels);
                    // (The final occlusion buffers are not compared: both backends leave entries
                    // that nobody reads again stale, in different places.)
                    const double maxRgb = std::max({d.max[0], d.max[1], d.max[2], d.max[3]});
                    const double meanRgb = (d.mean[0] + d.mean[1] + d.mean[2]) / 3.0;
                    const bool ok = withSurface
                                        ? meanRgb <= meanTolerance && d.outlierFraction <= 0.002
                                        : withinParityTolerance(d);
                    failures += !ok;
                    ++cases;
                    if (!withSurface) worstMax = std::max(worstMax, maxRgb);
                    worstMean = std::max(worstMean, meanRgb);
                    std::printf(
                        "%-7s %-3s %-2d %-22s | %.5f %.5f %.5f %.5f | %.6f   | %.5f / %.5f %s\n",
                        format == 0 ? "uint8" : "float32", toString(shading), interval, v.name,
                        d.max[0], d.max[1], d.max[2], d.max[3], meanRgb,
                        std::max({dr.max[0], dr.max[1], dr.max[2]}),
                        std::max({dt.max[0], dt.max[1], dt.max[2]}), ok ? "" : "  <-- FAIL");
                    if (withSurface)
                        std::printf("        pixels off by > 0.03: %.4f %%\n",
                                    100.0 * d.outlierFraction);
                }
            }
        }
        // Issue "Light from any direction": three tilted lights (upper left at 35°, right at 30°,
        // and one behind the volume that both backends must tilt to the same limit), DO at
        // Δb = 1 and 4, against the CPU and, bit for bit, across the schedules.
        const struct {
            const char* name;
            glm::vec3 light;
        } lights[] = {{"light upper-left 35", {-0.4056f, 0.4056f, 0.8192f}},
                      {"light right 30", {0.5f, 0.0f, 0.8660f}},
                      {"light behind", {0.6f, -0.3f, -0.74f}}};
        scene.camera = viewing(dims, 30, 20, false);
        scene.planes.clear();
        scene.curtain.clear();
        scene.surfaces.clear();
        scene.params.shading = Shading::DirectionalOcclusion;
        for (const auto& l : lights)
            for (int interval : {1, 4}) {
                scene.params.light = l.light;
                scene.params.occlusionInterval = interval;
                Image gpu, cpu;
                gpu.resize(192, 144);
                cpu.resize(192, 144);
                cuda.render(scene, gpu);
                exact.render(scene, cpu);
                compareSchemes(scene, gpu, format == 0 ? "uint8" : "float32", interval, l.name);
                const ChannelDifference d = compareImages(gpu.pixels, cpu.pixels);
                const bool ok = withinParityTolerance(d);
                failures += !ok;
                ++cases;
                worstMax = std::max({worstMax, d.max[0], d.max[1], d.max[2], d.max[3]});
                const double meanRgb = (d.mean[0] + d.mean[1] + d.mean[2]) / 3.0;
                worstMean = std::max(worstMean, meanRgb);
                std::printf("%-7s %-3s %-2d %-22s | %.5f %.5f %.5f %.5f | %.6f   |%s\n",
                            format == 0 ? "uint8" : "float32", "do", interval, l.name, d.max[0],
                            d.max[1], d.max[2], d.max[3], meanRgb, ok ? "" : "  <-- FAIL");
            }
        scene.params.light = glm::vec3(0.0f, 0.0f, 1.0f);
    }
    std::printf(
        "%d cases, %d outside tolerance (max %.3f, mean %.4f); worst max %.5f, worst mean %.6f\n",
        cases, failures, maxTolerance, meanTolerance, worstMax, worstMean);
    // At 1920×1080 a resident block owns more pixels than its shared memory holds, so the
    // accumulators that spill to global memory are exercised too.
    {
        Scene scene = seismicTestScene(dims, VoxelFormat::UInt8, u8.data());
        scene.params.occlusionInterval = 1;
        Image graphImage, residentImage, batchedImage;
        for (Image* im : {&graphImage, &residentImage, &batchedImage}) im->resize(1920, 1080);
        cuda.render(scene, graphImage);
        resident.render(scene, residentImage);
        batched.render(scene, batchedImage);
        batchedRuns += batched.lastScheme() == PeerRenderer::Scheme::Batched;
        schemeChecks += 2;
        if (residentImage.pixels != graphImage.pixels) {
            ++schemeMismatches;
            std::printf("resident scheme differs from graph at 1920x1080\n");
        }
        if (batchedImage.pixels != graphImage.pixels) {
            ++schemeMismatches;
            std::printf("batched scheme differs from graph at 1920x1080\n");
        }
    }
    // Where the batched scheme fell back to graph (taps reaching too far), it proved nothing.
    std::printf("batched scheme ran batched in %d of its renders\n", batchedRuns);
    std::printf(
        "persistent, resident, batched and unsummarised graph vs graph scheme: %d of %d images "
        "differ\n",
        schemeMismatches, schemeChecks);
    std::printf(
        "8 taps against the stencil: %d of %d DO cases beyond the rounding bound; largest "
        "difference %.3g\n",
        stencilMismatches, stencilChecks, worstStencil);
    // The self-check the application runs before it takes a CUDA renderer into use must pass
    // with every scheme, and --backend auto must then choose CUDA.
    int selfCheckFailures = 0;
    const OtherScheme checked[] = {{"graph", &cuda},
                                   {"persistent", &persistent},
                                   {"resident", &resident},
                                   {"batched", &batched}};
    for (const OtherScheme& o : checked) {
        const SelfCheckResult check = checkAgainstCpu(*o.renderer);
        selfCheckFailures += !check.passed;
        std::printf("self-check, %s: %s%s\n", o.name,
                    check.passed ? "" : "FAILED: ", check.summary.c_str());
    }
    std::string chosen;
    const bool autoChoseCuda = createRenderer(Backend::Auto, &chosen)->name() == "cuda";
    std::printf("--backend auto: %s\n", chosen.c_str());
    return failures == 0 && schemeMismatches == 0 && stencilMismatches == 0 && batchedRuns > 0 &&
                   selfCheckFailures == 0 && autoChoseCuda
               ? 0
               : 1;
}
