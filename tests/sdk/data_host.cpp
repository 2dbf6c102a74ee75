// A host of the data library (Penumbra::Data with Penumbra::Render, no widgets): it opens a
// dataset and a project that the installed penumbra-cli made, builds the project's scene with the
// one scene builder and renders it on the CPU. Its image equals `penumbra-cli render --project`'s
// of the same project byte for byte: the SDK gives a host the product's own frame.
//   data_host <project .penumbra> <penumbra-cli's PNG of it> <width> <height>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "penumbra/core/Error.h"
#include "penumbra/render/Backends.h"
#include "penumbra/scene/ImageFiles.h"
#include "penumbra/scene/SceneBuilder.h"

using namespace penumbra;

int main(int argc, char** argv) {
    if (argc != 5) {
        std::fprintf(stderr, "usage: data_host PROJECT PNG WIDTH HEIGHT\n");
        return 2;
    }
    try {
        const ProjectSceneSource opened = openProjectScene(argv[1], StoreAccess::InMemory);
        std::printf("ok: opened %s (%lld × %lld × %lld, %zu horizons)\n", argv[1],
                    static_cast<long long>(opened.dataset.info.shape.inlines),
                    static_cast<long long>(opened.dataset.info.shape.crosslines),
                    static_cast<long long>(opened.dataset.info.shape.samples),
                    opened.project.state.horizons.size());
        const render::Scene scene = buildScene(opened.source(), opened.project.state.view);
        const int width = std::atoi(argv[3]), height = std::atoi(argv[4]);
        auto renderer = render::createRenderer(render::Backend::Cpu);
        render::Image image;
        image.resize(width, height);
        renderer->render(scene, image);
        const std::vector<uint8_t> mine = image.toRgba8(scene.params.background);
        int w = 0, h = 0;
        const std::vector<uint8_t> cli = readImageRgba8(argv[2], w, h);
        if (w != width || h != height) {
            std::printf("FAILED: the CLI's image is %d × %d\n", w, h);
            return 1;
        }
        std::size_t differing = 0;
        for (std::size_t i = 0; i < mine.size(); i += 4)
            differing += mine[i] != cli[i] || mine[i + 1] != cli[i + 1] ||
                         mine[i + 2] != cli[i + 2] || mine[i + 3] != cli[i + 3];
        std::printf("%s: %zu of %d pixels differ from penumbra-cli render --project\n",
                    differing == 0 ? "ok" : "FAILED", differing, width * height);
        return differing == 0 ? 0 : 1;
    } catch (const Error& e) {
        std::printf("FAILED: %s\n", e.what());
        return 1;
    }
}
