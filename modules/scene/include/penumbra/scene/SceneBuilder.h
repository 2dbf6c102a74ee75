#pragma once

#include "penumbra/data/Export.h"

// The one scene builder: what a frame of the 3D view shows, from a survey's data and a view
// state. The workspace's 3D view, `penumbra render` (of a dataset, or of a project's saved view
// with --project) and a host's DoView all render what buildScene makes, so that the same view
// state gives the same frame everywhere. No Qt.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "penumbra/horizons/Horizon.h"
#include "penumbra/project/Project.h"
#include "penumbra/render/Scene.h"
#include "penumbra/seismic/Dataset.h"
#include "penumbra/tf/TransferFunction.h"

namespace penumbra {

class StreamedVolume;

// A horizon as the renderer's height field (render::HeightFieldSurface points into it): each
// trace's Z in samples (NaN where undefined) and its colour, by Z or by the amplitude along it.
struct PENUMBRA_DATA_EXPORT HorizonSurface {
    std::vector<float> heights;    // inline-major, one per trace
    std::vector<uint8_t> colours;  // RGB per trace
    float minHeight = 0.0f, maxHeight = 0.0f;
    bool empty = true;  // no defined cell, or a grid of another survey's shape
    HorizonColouring colouring = HorizonColouring::ZValue;
    uint64_t key = 0;  // what it was made from, for the caller's cache and the renderer's copies
};

// A streamed survey's horizons are coloured by Z whatever is asked: their amplitudes would read
// bricks all over it.
PENUMBRA_DATA_EXPORT std::shared_ptr<HorizonSurface> makeHorizonSurface(
    const HorizonGrid& grid, const Dataset& dataset, bool streamed, HorizonColouring colouring,
    const TransferFunction& transfer, uint64_t key);

// Everything a frame shows besides the view state. Nothing is owned; all must outlive the call
// (the scene keeps the horizon surfaces alive itself).
// The walls of a line's curtain in the volume's voxel coordinates (crossline, inline indices):
// one a segment, the first render::kMaxCurtainWalls; none for a repeated node.
PENUMBRA_DATA_EXPORT std::vector<render::CurtainWall> curtainWalls(const Survey& survey,
                                                                   const ArbitraryLine& line);

struct PENUMBRA_DATA_EXPORT SceneSource {
    const Dataset* dataset = nullptr;            // required
    const StreamedVolume* streamed = nullptr;    // the dataset's store, streamed; or in memory
    const TransferFunction* transfer = nullptr;  // required
    struct Horizon {
        const penumbra::Horizon* horizon = nullptr;
        bool visible = true;
    };
    std::vector<Horizon> horizons;  // in the project's order
    // The surface of horizon i (a cache of makeHorizonSurface); empty: made for each scene.
    std::function<std::shared_ptr<const HorizonSurface>(int)> surface;
    // The arbitrary line shown as a curtain with the slice planes (the view's active line), or
    // none. Its first render::kMaxCurtainWalls segments are drawn.
    const ArbitraryLine* line = nullptr;
};

// The Z scale a view state asks for: its own in [0.01, 100], or the survey's default for 0
// (and anything not a number).
PENUMBRA_DATA_EXPORT double resolvedVerticalScale(const VolumeShape& shape, double verticalScale);
// The sections' symmetric clip (and the 3D planes'): the amplitude chosen, or `percentileClip`,
// the statistics' clip at the display's percentile (symmetricClip; the workspace caches it).
PENUMBRA_DATA_EXPORT double sectionClip(const SectionDisplay& display, double percentileClip);
// The survey volume placed in the 3D world at a Z scale (in memory or streamed).
PENUMBRA_DATA_EXPORT render::VolumeView sceneVolume(const SceneSource& source,
                                                    double verticalScale);
// The eye-space direction towards the light (RenderParams::light) of a view state's light, for
// `camera` looking at `volume` of `survey`: a survey-fixed light is turned from map azimuth and
// elevation into the world through the survey's IL/XL ↔ X/Y transform and the volume's placement
// (so that azimuth 0 is grid north however the survey is rotated, elevation 90° straight up the
// time axis), then into eye space; a view light is the offset from the viewer's direction. The
// view's (0, 0) is exactly (0, 0, 1). Throws nothing (a degenerate survey transform: straight up).
PENUMBRA_DATA_EXPORT glm::vec3 lightDirection(const ProjectLight& light,
                                              const render::Camera& camera,
                                              const render::VolumeView& volume,
                                              const Survey& survey);
// The render parameters of a view state; `base` gives what the project does not store (quality,
// background).
PENUMBRA_DATA_EXPORT render::RenderParams sceneParams(const ViewState& view,
                                                      const render::RenderParams& base);

// The scene of a view state: the volume at its Z scale (the step scaled with it where it squeezes
// samples below a world unit), the transfer function, the slice planes in the sections' colours,
// the visible horizons as surfaces (the active one first, at most the renderer's four), the
// camera with its clip planes fitted around the volume, and the parameters at `quality`.
// Throws penumbra::Error where the source lacks its dataset or transfer function.
PENUMBRA_DATA_EXPORT render::Scene buildScene(const SceneSource& source, const ViewState& view,
                                              const render::RenderParams& base = {},
                                              render::Quality quality = render::Quality::Final);

}  // namespace penumbra

namespace penumbra {

// A project opened headless for its saved view: the active volume (checked against the project's
// survey, whose definition it takes), its transfer function and its horizons. What the workspace
// opens for the same project, without asking anything: a missing volume is an error.
struct PENUMBRA_DATA_EXPORT ProjectSceneSource {
    LoadedProject project;
    Dataset dataset;
    std::shared_ptr<StreamedVolume> streamed;  // when the dataset is streamed
    TransferFunction transfer;
    SceneSource source() const;
};
// Throws penumbra::Error naming the manifest or the volume and the problem.
PENUMBRA_DATA_EXPORT ProjectSceneSource openProjectScene(
    const std::filesystem::path& manifest, StoreAccess access = StoreAccess::Automatic);

}  // namespace penumbra
