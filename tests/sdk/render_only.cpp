// A host linking Penumbra::Render alone renders a frame: a volume of its own in memory, seen by a
// camera of its own, in emission-absorption and in directional occlusion on the CPU renderer.
// It checks what any renderer of the published API must give, and that no Qt library came with it.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "penumbra/render/Backends.h"
#include "penumbra/render/Camera.h"
#include "penumbra/render/Renderer.h"
#include "penumbra/render/Scene.h"

using namespace penumbra::render;

namespace {

int failures = 0;
void check(bool ok, const std::string& what) {
    std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
    failures += ok ? 0 : 1;
}

}  // namespace

int main() {
    // A 48³ uint8 volume: horizontal layers of alternating code, denser with depth.
    const int n = 48;
    std::vector<uint8_t> voxels(static_cast<std::size_t>(n) * n * n);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                voxels[(static_cast<std::size_t>(z) * n + y) * n + x] =
                    static_cast<uint8_t>((x / 6) % 2 ? 200 : 40);
    Scene scene;
    scene.volume.voxels = voxels.data();
    scene.volume.format = VoxelFormat::UInt8;
    scene.volume.dims = {n, n, n};
    scene.volume.voxelToWorld = centredVoxelToWorld(scene.volume.dims, glm::vec3(1.0f));
    scene.volume.revision = 1;
    scene.transfer.entries.resize(256);
    for (int i = 0; i < 256; ++i) {
        const float v = i / 255.0f;
        scene.transfer.entries[static_cast<std::size_t>(i)] = {v, 0.6f * v, 1.0f - v, 0.08f * v};
    }
    scene.camera.frame(glm::vec3(0.0f), 0.5f * std::sqrt(3.0f) * n);
    scene.camera.azimuthDegrees = 35.0f;
    scene.camera.elevationDegrees = 20.0f;

    auto renderer = createRenderer(Backend::Cpu);
    check(renderer != nullptr, "createRenderer(Cpu) gives a renderer (" +
                                   (renderer ? renderer->name() : std::string("none")) + ")");
    Image ea, occluded;
    ea.resize(96, 72);
    occluded.resize(96, 72);
    scene.params.shading = Shading::EmissionAbsorption;
    const RenderStats eaStats = renderer->render(scene, ea);
    scene.params.shading = Shading::DirectionalOcclusion;
    renderer->render(scene, occluded);
    check(eaStats.samples > 0, "samples were taken: " + std::to_string(eaStats.samples));

    // The volume covers the image's centre and not its corner.
    const auto alpha = [](const Image& image, int x, int y) {
        return image.pixels[static_cast<std::size_t>(y * image.width + x)][3];
    };
    check(alpha(ea, 48, 36) > 0.5f,
          "the centre is covered (alpha " + std::to_string(alpha(ea, 48, 36)) + ")");
    check(alpha(ea, 0, 0) == 0.0f, "the corner is background");
    // Occlusion only darkens: no channel of the DO image exceeds EA's (premultiplied colours;
    // the two composite the same samples, 1e-5 for rounding).
    int brighter = 0;
    for (std::size_t i = 0; i < ea.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) brighter += occluded.pixels[i][c] > ea.pixels[i][c] + 1e-5f;
    check(brighter == 0, "DO never brightens a pixel over EA (" + std::to_string(brighter) + ")");
    int darker = 0;
    for (std::size_t i = 0; i < ea.pixels.size(); ++i)
        darker += occluded.pixels[i][0] < ea.pixels[i][0] - 0.01f;
    check(darker > 100, "DO darkens the layers (" + std::to_string(darker) + " pixels)");

    // No Qt in this process: Penumbra::Render brings none.
    std::ifstream maps("/proc/self/maps");
    std::string line;
    bool qt = false;
    while (std::getline(maps, line)) qt = qt || line.find("libQt") != std::string::npos;
    check(!qt, "no Qt library is loaded");
    return failures == 0 ? 0 : 1;
}
