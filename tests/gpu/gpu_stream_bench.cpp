// Benchmark: the CUDA backend on a streamed survey larger than memory, against the in-core
// renderer on a 1024³ survey in the same run (issue "Surveys larger than memory": the interactive
// DO frame within 1.5× of the in-core one, a 40 GB float32 survey under an 8 GB brick budget).
//
// The 40 GB survey (2000 samples × 2000 crosslines × 2500 inlines, float32, bricks of 64³) is the
// procedural scene of SeismicScene.h, made brick by brick on the host when a frame reports it
// missing, as a store would read it: a level-k voxel is the field at the centre of the 2^k-wide
// block it stands for (a point sample, not the store's mean: this measures speed). Each view runs
// rounds of frames until one asks for nothing more (the host "loads" between frames, timed on
// their own), then times the converged frame; the in-core peer renders the same views of a
// 1024³ float32 volume held in a texture, and the streamed 1024³ (the same voxels through the
// pool) shows the pool's own cost.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "DeviceToRun.h"
#include "GpuScenes.h"
#include "penumbra/render/BrickPool.h"
#include "penumbra/render/CudaRenderer.h"

using namespace penumbra::render;
using namespace penumbra::render::gpu;

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

double since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The bricks of a procedural survey, made when first asked for. `exact`: a level-0-backed
// pyramid of a volume in memory (the 1024³ peer's voxels, levels by point sampling as well).
class ProceduralBricks {
  public:
    ProceduralBricks(glm::ivec3 dims, int brickSize, uint64_t source)
        : layout_(BrickedVolume::layout(dims, brickSize, 128)), dims_(dims) {
        layout_.source = source;
        for (std::size_t k = 0; k < layout_.levels.size(); ++k)
            bricks_.emplace_back(layout_.levels[k].pages.size());
        std::vector<BrickId> coarsest;
        const auto& last = layout_.levels.back();
        for (int z = 0; z < last.bricks.z; ++z)
            for (int y = 0; y < last.bricks.y; ++y)
                for (int x = 0; x < last.bricks.x; ++x)
                    coarsest.push_back({static_cast<int>(layout_.levels.size()) - 1, {x, y, z}});
        make(coarsest);
    }

    std::shared_ptr<const BrickedVolume> snapshot() const {
        auto v = std::make_shared<BrickedVolume>(layout_);
        for (std::size_t k = 0; k < layout_.levels.size(); ++k)
            for (std::size_t i = 0; i < bricks_[k].size(); ++i)
                v->levels[k].pages[i] = bricks_[k][i].empty() ? nullptr : bricks_[k][i].data();
        return v;
    }

    // Makes the bricks (on every hardware thread); returns how many bytes.
    std::size_t make(const std::vector<BrickId>& ids) {
        std::vector<BrickId> todo;
        for (const BrickId& id : ids)
            if (brick(id).empty()) todo.push_back(id);
        std::atomic<std::size_t> next{0};
        std::vector<std::thread> pool;
        const int threads = std::max(1u, std::thread::hardware_concurrency());
        for (int t = 0; t < threads; ++t)
            pool.emplace_back([&] {
                for (std::size_t i; (i = next.fetch_add(1)) < todo.size();) fill(todo[i]);
            });
        for (auto& t : pool) t.join();
        std::size_t bytes = 0;
        for (const BrickId& id : todo) bytes += brick(id).size() * sizeof(float);
        made_ += bytes;
        return bytes;
    }
    std::size_t bytesMade() const { return made_; }

  private:
    std::vector<float>& brick(const BrickId& id) {
        const auto& L = layout_.levels[static_cast<std::size_t>(id.level)];
        return bricks_[static_cast<std::size_t>(id.level)][static_cast<std::size_t>(
            (id.index.z * L.bricks.y + id.index.y) * L.bricks.x + id.index.x)];
    }
    void fill(const BrickId& id) {
        const auto& L = layout_.levels[static_cast<std::size_t>(id.level)];
        const int n = layout_.brickSize, scale = 1 << id.level;
        const glm::ivec3 o = id.index * n, e = glm::min(glm::ivec3(n), L.dims - o);
        std::vector<float> v(static_cast<std::size_t>(e.x) * e.y * e.z);
        for (int z = 0; z < e.z; ++z)
            for (int y = 0; y < e.y; ++y)
                for (int x = 0; x < e.x; ++x) {
                    auto centre = [&](int i, int limit) {
                        return std::min(scale * i + (scale - 1) / 2, limit - 1);
                    };
                    v[(static_cast<std::size_t>(z) * e.y + y) * e.x + x] =
                        amplitudeAt(centre(o.x + x, dims_.x), centre(o.y + y, dims_.y),
                                    centre(o.z + z, dims_.z), dims_);
                }
        brick(id) = std::move(v);
    }

    BrickedVolume layout_;
    glm::ivec3 dims_;
    std::vector<std::vector<std::vector<float>>> bricks_;  // [level][brick]
    std::size_t made_ = 0;
};

struct View {
    const char* name;
    Quality quality;
    int interval;
};

Scene sceneOf(glm::ivec3 dims, const View& v) {
    Scene scene = seismicTestScene(dims, VoxelFormat::Float32);
    scene.params.quality = v.quality;
    scene.params.occlusionInterval = v.interval;
    return scene;
}

struct Result {
    double firstMs = 0, convergedGpuMs = 0, convergedWallMs = 0, hostMakeMs = 0;
    int frames = 0, stepLevel = 0;
    std::size_t uploads = 0, missing = 0, used = 0;
};

Result runStreamed(CudaRenderer& cuda, ProceduralBricks& bricks, glm::ivec3 dims, const View& v,
                   int width, int height) {
    Scene scene = sceneOf(dims, v);
    const int w = static_cast<int>(width * scene.params.resolutionScale()),
              h = static_cast<int>(height * scene.params.resolutionScale());
    std::vector<uint8_t> rgba;
    Result r;
    for (;;) {
        scene.bricks = bricks.snapshot();
        const RenderStats stats = cuda.renderRgba8(scene, w, h, rgba);
        if (r.frames++ == 0) r.firstMs = cuda.lastGpuMilliseconds();
        r.uploads += stats.bricks.uploads;
        r.missing = stats.bricks.missing.size();
        r.used = stats.bricks.used.size();
        if ((stats.bricks.uploads == 0 && stats.bricks.missing.empty()) || r.frames >= 40) break;
        const auto t0 = std::chrono::steady_clock::now();
        bricks.make(stats.bricks.missing);
        r.hostMakeMs += since(t0);
    }
    std::vector<double> gpu, wall;
    scene.bricks = bricks.snapshot();
    for (int i = 0; i < 5; ++i) {
        const RenderStats stats = cuda.renderRgba8(scene, w, h, rgba);
        gpu.push_back(cuda.lastGpuMilliseconds());
        wall.push_back(stats.milliseconds);
    }
    r.convergedGpuMs = median(gpu);
    r.convergedWallMs = median(wall);
    r.stepLevel = prepareFrame(scene, w, h).constants.stepLevel;
    return r;
}

double runInCore(CudaRenderer& cuda, const std::vector<float>& voxels, glm::ivec3 dims,
                 const View& v, int width, int height) {
    Scene scene = sceneOf(dims, v);
    scene.volume.voxels = voxels.data();
    const int w = static_cast<int>(width * scene.params.resolutionScale()),
              h = static_cast<int>(height * scene.params.resolutionScale());
    std::vector<uint8_t> rgba;
    std::vector<double> gpu;
    for (int i = 0; i < 7; ++i) {
        cuda.renderRgba8(scene, w, h, rgba);
        if (i >= 2) gpu.push_back(cuda.lastGpuMilliseconds());
    }
    return median(gpu);
}

}  // namespace

int main(int argc, char** argv) {
    if (!deviceToRun()) return kSkipped;
    const bool quick = argc > 1 && !std::strcmp(argv[1], "--quick");
    const int width = 1920, height = 1080;
    const View views[] = {{"DO dragging: 960x540, 2dt, db=2", Quality::Interactive, 1},
                          {"DO db=1, 1920x1080", Quality::Final, 1}};
    const glm::ivec3 peerDims = quick ? glm::ivec3(256) : glm::ivec3(1024);
    const glm::ivec3 bigDims = quick ? glm::ivec3(500, 500, 625) : glm::ivec3(2000, 2000, 2500);
    const std::size_t budget = quick ? std::size_t(256) << 20 : std::size_t(8) << 30;

    auto t0 = std::chrono::steady_clock::now();
    const std::vector<float> peerVoxels = volumeF32(peerDims);
    std::printf("in-core peer %dx%dx%d float32 generated in %.1f s\n", peerDims.x, peerDims.y,
                peerDims.z, since(t0) / 1e3);
    CudaRenderer inCore;
    ProceduralBricks peerBricks(peerDims, 64, 1);
    ProceduralBricks big(bigDims, 64, 2);
    std::printf("%dx%dx%d float32 (%.1f GB) in bricks of 64^3, %zu levels; brick budget %zu MiB\n",
                bigDims.x, bigDims.y, bigDims.z,
                4.0 * bigDims.x * bigDims.y * static_cast<double>(bigDims.z) / 1e9,
                big.snapshot()->levels.size(), budget >> 20);
    std::printf(
        "| survey | view | step, x the view's | first frame (coarsest level) ms | frames to "
        "converge | uploads | bricks made on the host (ms) | converged frame, GPU ms | wall ms | "
        "in-core 1024^3 peer, GPU ms | streamed / in-core |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n");
    int failures = 0;
    for (const View& v : views) {
        const double peer = runInCore(inCore, peerVoxels, peerDims, v, width, height);
        struct Case {
            const char* name;
            ProceduralBricks* bricks;
            glm::ivec3 dims;
        };
        for (const Case& c : {Case{"streamed 1024^3 (whole pyramid fits)", &peerBricks, peerDims},
                              Case{"streamed 40 GB, 8 GB budget", &big, bigDims}}) {
            CudaRenderer cuda;
            cuda.setBrickBudget(budget);
            try {
                const Result r = runStreamed(cuda, *c.bricks, c.dims, v, width, height);
                std::printf(
                    "| %s | %s | %g | %.2f | %d | %zu | %.0f | %.3f | %.1f | %.3f | %.2f |\n",
                    c.name, v.name, std::ldexp(1.0, r.stepLevel), r.firstMs, r.frames, r.uploads,
                    r.hostMakeMs, r.convergedGpuMs, r.convergedWallMs, peer,
                    r.convergedGpuMs / peer);
                failures += r.frames >= 40;
            } catch (const RenderError& e) {
                std::printf("| %s | %s | FAILED: %s |\n", c.name, v.name, e.what());
                ++failures;
            }
            std::fflush(stdout);
        }
    }
    std::printf("host bricks made: %.2f GB of the 40 GB survey\n", big.bytesMade() / 1e9);
    return failures == 0 ? 0 : 1;
}
