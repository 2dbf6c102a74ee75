#include "penumbra/render/CpuRenderer.h"

#include <algorithm>
#include <atomic>
#include <barrier>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <thread>

#include "penumbra/render/RayMath.h"

namespace penumbra::render {
namespace {

// Trilinear interpolation with clamp-to-edge addressing, voxel centres at integer coordinates:
// what a CUDA 3D texture with linear filtering computes, in full float precision. uint8 codes are
// read as normalised values code / 255, like cudaReadModeNormalizedFloat.
template <typename Voxel, CpuRenderer::Weights Mode>
struct VolumeSampler {
    const Voxel* voxels;
    int nx, ny, nz;
    std::ptrdiff_t strideY, strideZ;

    static float load(const Voxel* p) {
        if constexpr (std::is_same_v<Voxel, uint8_t>)
            return static_cast<float>(*p) * (1.0f / 255.0f);
        else
            return *p;
    }

    static float weight(float f) {
        if constexpr (Mode == CpuRenderer::Weights::Fixed8Truncate) return std::floor(f * 256.0f) / 256.0f;
        if constexpr (Mode == CpuRenderer::Weights::Fixed8Round) return std::round(f * 256.0f) / 256.0f;
        return f;
    }

    float operator()(Float3 u) const {
        const float x = clampf(u.x, 0.0f, static_cast<float>(nx - 1));
        const float y = clampf(u.y, 0.0f, static_cast<float>(ny - 1));
        const float z = clampf(u.z, 0.0f, static_cast<float>(nz - 1));
        const int x0 = static_cast<int>(x), y0 = static_cast<int>(y), z0 = static_cast<int>(z);
        const std::ptrdiff_t dx = x0 + 1 < nx ? 1 : 0;
        const std::ptrdiff_t dy = y0 + 1 < ny ? strideY : 0;
        const std::ptrdiff_t dz = z0 + 1 < nz ? strideZ : 0;
        const float fx = weight(x - static_cast<float>(x0)), fy = weight(y - static_cast<float>(y0)),
                    fz = weight(z - static_cast<float>(z0));
        const Voxel* p = voxels + x0 + y0 * strideY + z0 * strideZ;
        const float c00 = lerp(load(p), load(p + dx), fx);
        const float c10 = lerp(load(p + dy), load(p + dy + dx), fx);
        const float c01 = lerp(load(p + dz), load(p + dz + dx), fx);
        const float c11 = lerp(load(p + dz + dy), load(p + dz + dy + dx), fx);
        return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
    }
};

struct Ray {
    RaySetup setup;
    RayAccumulator acc;
};

template <typename Voxel, CpuRenderer::Weights Mode>
class FrameRenderer {
public:
    FrameRenderer(const PreparedFrame& prepared, const VolumeView& volume, int threads, Image& image,
                  std::vector<float>& a, std::vector<float>& b)
        : f_(prepared.constants), table_(prepared.table), image_(image), threads_(threads), current_(&a), next_(&b) {
        sampler_ = {static_cast<const Voxel*>(volume.voxels), volume.dims.x, volume.dims.y, volume.dims.z,
                    volume.dims.x, static_cast<std::ptrdiff_t>(volume.dims.x) * volume.dims.y};
    }

    uint64_t run() {
        const int w = f_.width, h = f_.height;
        rays_.resize(static_cast<std::size_t>(w) * h);
        samples_.assign(static_cast<std::size_t>(threads_), 0);
        if (f_.directionalOcclusion)
            runDirectionalOcclusion();
        else
            runEmissionAbsorption();
        uint64_t total = 0;
        for (uint64_t s : samples_) total += s;
        return total;
    }

    std::vector<float>* finalBuffer() const { return current_; }
    int intervalsRun() const { return intervalsRun_; }

private:
    float tableCoordinate(float sample) const { return sample * f_.tfScale + f_.tfOffset; }

    void writePixel(int px, int py, const RayAccumulator& acc) {
        image_.at(px, py) = glm::vec4(acc.r, acc.g, acc.b, acc.a);
    }

    // Runs body(worker) on every worker thread and waits.
    template <typename Body>
    void onWorkers(Body&& body) {
        std::vector<std::thread> pool;
        for (int t = 1; t < threads_; ++t) pool.emplace_back([&, t] { body(t); });
        body(0);
        for (auto& t : pool) t.join();
    }

    // Emission-absorption: every ray is independent, so each marches to its end in one go.
    void runEmissionAbsorption() {
        std::atomic<int> nextRow{0};
        onWorkers([&](int worker) {
            uint64_t samples = 0;
            for (int y; (y = nextRow.fetch_add(1)) < f_.height;) {
                for (int x = 0; x < f_.width; ++x) {
                    const RaySetup ray = setupRay(f_, x, y);
                    RayAccumulator acc;
                    for (int k = ray.kBegin; k <= ray.kEnd && !acc.terminated; ++k) {
                        const Float4 s = classify(table_.data(), f_.tfCount, tableCoordinate(sampler_(samplePosition(ray, k))));
                        composite(acc, s, f_.ambient, 1.0f, f_.earlyTermination);
                        ++samples;
                    }
                    writePixel(x, y, acc);
                }
            }
            samples_[static_cast<std::size_t>(worker)] = samples;
        });
    }

    // Directional occlusion: all rays advance one occlusion interval (Δb steps) at a time. In
    // interval m a ray composites its samples with V = B_m(pixel); then
    // B_{m+1}(pixel) = mean of 8 taps of B_m · Π(1 − α) over the interval's samples.
    // A barrier between intervals makes B_m complete before anyone reads it.
    void runDirectionalOcclusion() {
        const int w = f_.width, h = f_.height;
        current_->assign(static_cast<std::size_t>(w) * h, 1.0f);
        next_->assign(static_cast<std::size_t>(w) * h, 1.0f);
        // Rows of the current buffer that are exactly 1 everywhere: a pixel with nothing in the
        // volume this interval whose taps only touch such rows stays exactly 1 (lerp(1, 1, t) = 1
        // and 8 · 1 / 8 = 1), so it can be written without reading the taps.
        rowAllOnes_.assign(static_cast<std::size_t>(h), 1);
        nextRowAllOnes_.assign(static_cast<std::size_t>(h), 1);
        // Smallest cosine between a ray and the view axis: bounds how near the taps' depth gets.
        float minStepZ = 0.0f;
        for (int i = 0; i < 4; ++i) {
            const RaySetup corner = setupRay(f_, (i & 1) ? w - 1 : 0, (i & 2) ? h - 1 : 0);
            minStepZ = i == 0 ? corner.zEyeStep : maxf(minStepZ, corner.zEyeStep);
        }
        zNear_ = setupRay(f_, 0, 0).zEye0;
        minStepZ_ = minStepZ;

        std::atomic<int> nextRow{0};
        int interval = -1;  // -1: the ray-setup pass before the first interval
        std::barrier sync(threads_, [&]() noexcept {
            if (interval >= 0) {
                std::swap(current_, next_);
                std::swap(rowAllOnes_, nextRowAllOnes_);
            }
            nextRow.store(0);
            ++interval;
        });
        onWorkers([&](int worker) {
            constexpr int kRowsPerClaim = 2;
            for (int y0; (y0 = nextRow.fetch_add(kRowsPerClaim)) < h;)
                for (int y = y0; y < std::min(h, y0 + kRowsPerClaim); ++y)
                    for (int x = 0; x < w; ++x) rays_[static_cast<std::size_t>(y) * w + x] = {setupRay(f_, x, y), {}};
            sync.arrive_and_wait();
            uint64_t samples = 0;
            while (interval < f_.intervals) {
                const int m = interval;
                const int reach = tapReachRows(m);
                for (int y0; (y0 = nextRow.fetch_add(kRowsPerClaim)) < h;)
                    for (int y = y0; y < std::min(h, y0 + kRowsPerClaim); ++y) samples += processRow(m, y, reach);
                sync.arrive_and_wait();
            }
            samples_[static_cast<std::size_t>(worker)] = samples;
        });
        intervalsRun_ = f_.intervals;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) writePixel(x, y, rays_[static_cast<std::size_t>(y) * w + x].acc);
    }

    // Upper bound, in rows, of how far interval m's taps reach (bilinear footprint included).
    int tapReachRows(int m) const {
        const int kA = f_.kFirst + m * f_.occlusionInterval;
        // Eye-space z of the nearest sample any ray takes in this interval.
        const float z = minf(zNear_ + minStepZ_ * static_cast<float>(kA), -1e-6f);
        float sx, sy;
        tapScale(f_, z, sx, sy);
        float reach = 0.0f;
        for (int j = 0; j < kOcclusionTaps; ++j) reach = maxf(reach, std::fabs(sy * f_.tapY[j]));
        return static_cast<int>(std::ceil(reach)) + 1;
    }

    bool neighbourhoodAllOnes(int y, int reach) const {
        const int lo = std::max(0, y - reach), hi = std::min(f_.height - 1, y + reach);
        for (int r = lo; r <= hi; ++r)
            if (!rowAllOnes_[static_cast<std::size_t>(r)]) return false;
        return true;
    }

    uint64_t processRow(int m, int y, int reach) {
        const int w = f_.width;
        const int kA = f_.kFirst + m * f_.occlusionInterval;
        const int kB = std::min(intervalLastStep(f_, m), f_.kLast);
        const float* current = current_->data();
        float* next = next_->data() + static_cast<std::size_t>(y) * w;
        const bool quiet = neighbourhoodAllOnes(y, reach);
        uint64_t samples = 0;
        bool allOnes = true;
        for (int x = 0; x < w; ++x) {
            Ray& ray = rays_[static_cast<std::size_t>(y) * w + x];
            const int first = std::max(kA, ray.setup.kBegin), last = std::min(kB, ray.setup.kEnd);
            float transmittance = 1.0f;
            if (first <= last) {
                const float visibility = current[static_cast<std::size_t>(y) * w + x];
                for (int k = first; k <= last; ++k) {
                    const Float4 s = classify(table_.data(), f_.tfCount, tableCoordinate(sampler_(samplePosition(ray.setup, k))));
                    composite(ray.acc, s, f_.ambient, visibility, f_.earlyTermination);
                    transmittance *= 1.0f - s.w;
                }
                samples += static_cast<uint64_t>(last - first + 1);
            }
            float value;
            if (quiet && first > last) {
                value = 1.0f;
            } else {
                const float zEye = ray.setup.zEye0 + ray.setup.zEyeStep * static_cast<float>(intervalLastStep(f_, m));
                value = occlusionUpdate(f_, current, x, y, zEye, transmittance);
            }
            next[x] = value;
            allOnes = allOnes && value == 1.0f;
        }
        nextRowAllOnes_[static_cast<std::size_t>(y)] = allOnes ? 1 : 0;
        return samples;
    }

    const FrameConstants& f_;
    const std::vector<Float4>& table_;
    Image& image_;
    int threads_;
    VolumeSampler<Voxel, Mode> sampler_{};
    std::vector<Ray> rays_;
    std::vector<uint64_t> samples_;
    std::vector<float>* current_;
    std::vector<float>* next_;
    std::vector<uint8_t> rowAllOnes_, nextRowAllOnes_;
    float zNear_ = -1.0f, minStepZ_ = -1.0f;
    int intervalsRun_ = 0;
};

}  // namespace

CpuRenderer::CpuRenderer(int threads, Weights weights)
    : threads_(threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency())), weights_(weights) {}

namespace {

template <typename Voxel, CpuRenderer::Weights Mode>
std::vector<float>* renderWith(const PreparedFrame& prepared, const Scene& scene, int threads, Image& image,
                               std::vector<float>& a, std::vector<float>& b, RenderStats& stats) {
    FrameRenderer<Voxel, Mode> frame(prepared, scene.volume, threads, image, a, b);
    stats.samples = frame.run();
    stats.intervals = frame.intervalsRun();
    return frame.finalBuffer();
}

template <typename Voxel>
std::vector<float>* renderWithWeights(CpuRenderer::Weights weights, const PreparedFrame& prepared, const Scene& scene,
                                      int threads, Image& image, std::vector<float>& a, std::vector<float>& b,
                                      RenderStats& stats) {
    switch (weights) {
        case CpuRenderer::Weights::Fixed8Truncate:
            return renderWith<Voxel, CpuRenderer::Weights::Fixed8Truncate>(prepared, scene, threads, image, a, b, stats);
        case CpuRenderer::Weights::Fixed8Round:
            return renderWith<Voxel, CpuRenderer::Weights::Fixed8Round>(prepared, scene, threads, image, a, b, stats);
        default: return renderWith<Voxel, CpuRenderer::Weights::Exact>(prepared, scene, threads, image, a, b, stats);
    }
}

}  // namespace

RenderStats CpuRenderer::render(const Scene& scene, Image& image) {
    const auto start = std::chrono::steady_clock::now();
    if (image.width <= 0 || image.height <= 0) throw RenderError("render: resize the image before rendering");
    const PreparedFrame prepared = prepareFrame(scene, image.width, image.height);
    RenderStats stats;
    stats.backend = name();
    stats.width = image.width;
    stats.height = image.height;
    if (scene.volume.format == VoxelFormat::UInt8)
        current_ = renderWithWeights<uint8_t>(weights_, prepared, scene, threads_, image, bufferA_, bufferB_, stats);
    else
        current_ = renderWithWeights<float>(weights_, prepared, scene, threads_, image, bufferA_, bufferB_, stats);
    stats.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

}  // namespace penumbra::render
