// The backend self-check (SelfCheck.h) and the backend choice that rests on it (Backends.h). It
// must accept what a correct device renders, including the texture units' 8-bit trilinear weights,
// and reject renderers that get the algorithm wrong in ways a GPU-only bug could: occlusion
// ignored, the interval or the cone angle mixed up, the light ignored or mirrored, slice planes
// dropped, a colour off, a failure.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

#include "Fixed8Renderer.h"
#include "penumbra/render/Backends.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/SelfCheck.h"

using namespace penumbra::render;

namespace {

// The CPU renderer with the scene or the image altered: a stand-in for a broken device backend.
class AlteredRenderer final : public Renderer {
  public:
    AlteredRenderer(std::function<void(Scene&)> alterScene,
                    std::function<void(Image&)> alterImage = {},
                    CpuRenderer::Weights weights = CpuRenderer::Weights::Exact)
        : alterScene_(std::move(alterScene)),
          alterImage_(std::move(alterImage)),
          cpu_(weights == CpuRenderer::Weights::Exact
                   ? std::make_unique<CpuRenderer>(1)
                   : std::make_unique<test::Fixed8Renderer>(weights, 1)) {}
    std::string name() const override { return "altered"; }
    RenderStats render(const Scene& scene, Image& image) override {
        Scene altered = scene;
        if (alterScene_) alterScene_(altered);
        RenderStats stats = cpu_->render(altered, image);
        if (alterImage_) alterImage_(image);
        return stats;
    }

  private:
    std::function<void(Scene&)> alterScene_;
    std::function<void(Image&)> alterImage_;
    std::unique_ptr<CpuRenderer> cpu_;
};

class FailingRenderer final : public Renderer {
  public:
    std::string name() const override { return "failing"; }
    RenderStats render(const Scene&, Image&) override {
        throw RenderError("out of memory on the device (cudaMalloc)");
    }
};

bool isDirectional(const Scene& s) {
    return s.params.shading == Shading::DirectionalOcclusion;
}

}  // namespace

TEST(SelfCheck, AcceptsTheCpuRendererWithOtherThreadsExactly) {
    CpuRenderer single(1);
    const SelfCheckResult r = checkAgainstCpu(single);
    EXPECT_TRUE(r.passed) << r.summary;
    EXPECT_NE(r.summary.find("5 scenes match"), std::string::npos) << r.summary;
    EXPECT_NE(r.summary.find("largest difference 0.0000"), std::string::npos) << r.summary;
}

// What the GPU's texture units legitimately change: weights with 8 fractional bits.
TEST(SelfCheck, AcceptsHardwareTrilinearWeights) {
    for (auto weights : {CpuRenderer::Weights::Fixed8Round, CpuRenderer::Weights::Fixed8Truncate}) {
        AlteredRenderer hardwareLike({}, {}, weights);
        const SelfCheckResult r = checkAgainstCpu(hardwareLike);
        EXPECT_TRUE(r.passed) << r.summary;
        EXPECT_EQ(r.summary.find("largest difference 0.0000"), std::string::npos)
            << "the quantised weights should change the image a little: " << r.summary;
    }
}

TEST(SelfCheck, RejectsOcclusionIgnored) {
    AlteredRenderer noOcclusion([](Scene& s) { s.params.shading = Shading::EmissionAbsorption; });
    const SelfCheckResult r = checkAgainstCpu(noOcclusion);
    EXPECT_FALSE(r.passed);
    EXPECT_NE(r.summary.find("directional occlusion, uint8, Δb = 1"), std::string::npos)
        << r.summary;
}

TEST(SelfCheck, RejectsTheWrongOcclusionInterval) {
    AlteredRenderer doubled([](Scene& s) {
        if (isDirectional(s)) s.params.occlusionInterval *= 2;
    });
    const SelfCheckResult r = checkAgainstCpu(doubled);
    EXPECT_FALSE(r.passed) << r.summary;
}

TEST(SelfCheck, RejectsTheWrongConeAngle) {
    AlteredRenderer wider([](Scene& s) { s.params.coneAngleDegrees += 15.0f; });
    const SelfCheckResult r = checkAgainstCpu(wider);
    EXPECT_FALSE(r.passed) << r.summary;
}

// A device backend that keeps the headlight whatever light the scene asks for, or mirrors it.
TEST(SelfCheck, RejectsTheLightIgnoredOrMirrored) {
    AlteredRenderer headlight([](Scene& s) { s.params.light = glm::vec3(0.0f, 0.0f, 1.0f); });
    SelfCheckResult r = checkAgainstCpu(headlight);
    EXPECT_FALSE(r.passed);
    EXPECT_NE(r.summary.find("tilted light"), std::string::npos) << r.summary;
    AlteredRenderer mirrored([](Scene& s) { s.params.light.x = -s.params.light.x; });
    r = checkAgainstCpu(mirrored);
    EXPECT_FALSE(r.passed);
    EXPECT_NE(r.summary.find("tilted light"), std::string::npos) << r.summary;
}

TEST(SelfCheck, RejectsSlicePlanesDropped) {
    AlteredRenderer noPlanes([](Scene& s) { s.planes.clear(); });
    const SelfCheckResult r = checkAgainstCpu(noPlanes);
    EXPECT_FALSE(r.passed);
    EXPECT_NE(r.summary.find("slice planes"), std::string::npos) << r.summary;
}

TEST(SelfCheck, RejectsAColourChannelOffAndNamesIt) {
    AlteredRenderer redder({}, [](Image& image) {
        for (auto& p : image.pixels) p.r += 0.05f * p.a;
    });
    const SelfCheckResult r = checkAgainstCpu(redder);
    EXPECT_FALSE(r.passed);
    EXPECT_NE(r.summary.find("emission-absorption"), std::string::npos) << r.summary;
    EXPECT_NE(r.summary.find("red differs"), std::string::npos) << r.summary;
}

TEST(SelfCheck, ReportsARenderFailure) {
    FailingRenderer failing;
    const SelfCheckResult r = checkAgainstCpu(failing);
    EXPECT_FALSE(r.passed);
    EXPECT_NE(r.summary.find("out of memory on the device"), std::string::npos) << r.summary;
}

TEST(BackendChoice, AutoFallsBackToTheCpuWhenTheDeviceFailsItsCheck) {
    std::string chosen;
    auto renderer = adoptCheckedRenderer(Backend::Auto, std::make_unique<FailingRenderer>(),
                                         "Test GPU", &chosen, 1);
    EXPECT_EQ(renderer->name(), "cpu");
    EXPECT_NE(chosen.find("failing on Test GPU failed its self-check"), std::string::npos)
        << chosen;
    EXPECT_NE(chosen.find("out of memory on the device"), std::string::npos) << chosen;
}

TEST(BackendChoice, AskedForByNameTheDeviceIsKeptWithAWarning) {
    std::string chosen;
    auto renderer = adoptCheckedRenderer(
        Backend::Cuda,
        std::make_unique<AlteredRenderer>([](Scene& s) { s.params.absorption *= 2.0f; }),
        "Test GPU", &chosen);
    EXPECT_EQ(renderer->name(), "altered");
    EXPECT_NE(chosen.find("WARNING, self-check failed"), std::string::npos) << chosen;
}

TEST(BackendChoice, AutoKeepsADeviceThatPasses) {
    std::string chosen;
    auto renderer = adoptCheckedRenderer(
        Backend::Auto, std::make_unique<AlteredRenderer>(std::function<void(Scene&)>{}), "Test GPU",
        &chosen);
    EXPECT_EQ(renderer->name(), "altered");
    EXPECT_NE(chosen.find("altered (Test GPU; self-check passed: 5 scenes match"),
              std::string::npos)
        << chosen;
}

namespace {

// A device backend that counts what createRenderer asks of it.
struct CountingBackend {
    int usableCalls = 0, createCalls = 0;
    bool deviceUsable = true;
    std::function<std::unique_ptr<Renderer>()> make = [] {
        return std::make_unique<CpuRenderer>(1);
    };
    DeviceBackend backend() {
        return {[this](std::string* detail) {
                    ++usableCalls;
                    if (detail) *detail = deviceUsable ? "test device" : "no test device";
                    return deviceUsable;
                },
                [this] {
                    ++createCalls;
                    return make();
                }};
    }
};

}  // namespace

// --backend cpu never touches the device backend: no query, no renderer, so no device context.
TEST(BackendChoice, CpuNeverAsksTheDeviceBackend) {
    CountingBackend counting;
    std::string chosen;
    const auto renderer = createRenderer(Backend::Cpu, &chosen, 1, counting.backend());
    EXPECT_EQ(renderer->name(), "cpu");
    EXPECT_EQ(counting.usableCalls, 0);
    EXPECT_EQ(counting.createCalls, 0);
    EXPECT_EQ(chosen.find("CUDA"), std::string::npos) << chosen;
}

// Auto takes the device backend's renderer once it passes the self-check, and the CPU's when the
// device is absent (then no renderer is made) or fails the check.
TEST(BackendChoice, AutoUsesTheDeviceBackendThroughTheSelfCheck) {
    CountingBackend counting;
    counting.make = [] { return std::make_unique<AlteredRenderer>(std::function<void(Scene&)>{}); };
    std::string chosen;
    EXPECT_EQ(createRenderer(Backend::Auto, &chosen, 1, counting.backend())->name(), "altered");
    EXPECT_EQ(counting.createCalls, 1);
    EXPECT_NE(chosen.find("self-check passed"), std::string::npos) << chosen;
    counting.deviceUsable = false;
    EXPECT_EQ(createRenderer(Backend::Auto, &chosen, 1, counting.backend())->name(), "cpu");
    EXPECT_EQ(counting.createCalls, 1);
    EXPECT_THROW(createRenderer(Backend::Cuda, &chosen, 1, counting.backend()), RenderError);
    counting.deviceUsable = true;
    counting.make = [] {
        return std::make_unique<AlteredRenderer>([](Scene& s) { s.params.occlusionInterval *= 2; });
    };
    EXPECT_EQ(createRenderer(Backend::Auto, &chosen, 1, counting.backend())->name(), "cpu");
    EXPECT_NE(chosen.find("failed its self-check"), std::string::npos) << chosen;
}
