#include "penumbra/scene/SceneBuilder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "penumbra/core/Error.h"
#include "penumbra/scene/ProjectScene.h"
#include "penumbra/scene/RenderScene.h"
#include "penumbra/scene/StreamedVolume.h"

namespace penumbra {

std::shared_ptr<HorizonSurface> makeHorizonSurface(const HorizonGrid& g, const Dataset& dataset,
                                                   bool streamed, HorizonColouring colouring,
                                                   const TransferFunction& transfer, uint64_t key) {
    auto data = std::make_shared<HorizonSurface>();
    data->key = key;
    const Volume& volume = dataset.volume;
    const VolumeShape shape = dataset.info.shape;
    if (streamed) colouring = HorizonColouring::ZValue;
    data->colouring = colouring;
    if (g.inlines != shape.inlines || g.crosslines != shape.crosslines) return data;
    data->heights.assign(static_cast<std::size_t>(g.size()),
                         std::numeric_limits<float>::quiet_NaN());
    data->colours.assign(static_cast<std::size_t>(g.size()) * 3, 0);
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (std::size_t t = 0; t < data->heights.size(); ++t) {
        if (g.cells[t] == HorizonCell::Undefined) continue;
        const auto z = static_cast<float>(dataset.survey.z.indexOf(g.z[t]));
        data->heights[t] = z;
        lo = std::min(lo, z);
        hi = std::max(hi, z);
    }
    data->empty = !(lo <= hi);
    data->minHeight = data->empty ? 0.0f : lo;
    data->maxHeight = data->empty ? 0.0f : hi;
    for (std::size_t t = 0; t < data->heights.size(); ++t) {
        const float z = data->heights[t];
        if (std::isnan(z)) continue;
        std::array<uint8_t, 3> c;
        if (colouring == HorizonColouring::ZValue) {
            c = depthColour(hi > lo ? (z - lo) / (hi - lo) : 0.5);
        } else {
            // The amplitude along the horizon, interpolated between the two nearest samples.
            const int64_t il = static_cast<int64_t>(t) / shape.crosslines,
                          xl = static_cast<int64_t>(t) % shape.crosslines;
            const int64_t k =
                std::clamp<int64_t>(static_cast<int64_t>(std::floor(z)), 0, shape.samples - 1);
            const int64_t k1 = std::min(k + 1, shape.samples - 1);
            const double f = std::clamp(static_cast<double>(z) - static_cast<double>(k), 0.0, 1.0);
            const double a =
                volume.amplitude(il, xl, k) * (1.0 - f) + volume.amplitude(il, xl, k1) * f;
            c = transfer.color8(a);
        }
        std::copy(c.begin(), c.end(), data->colours.begin() + static_cast<std::ptrdiff_t>(3 * t));
    }
    return data;
}

double resolvedVerticalScale(const VolumeShape& shape, double verticalScale) {
    if (!std::isfinite(verticalScale) || verticalScale <= 0.0)
        verticalScale = defaultVerticalScale(shape);
    return std::clamp(verticalScale, 0.01, 100.0);
}

double sectionClip(const SectionDisplay& display, double percentileClip) {
    if (display.clipMode == ClipMode::Amplitude && display.clipAmplitude > 0.0)
        return display.clipAmplitude;
    return std::max(percentileClip, 1e-12);
}

render::VolumeView sceneVolume(const SceneSource& source, double verticalScale) {
    if (!source.dataset) throw Error("a scene needs a dataset");
    const auto scale = static_cast<float>(verticalScale);
    return source.streamed ? source.streamed->view(scale)
                           : volumeView(source.dataset->volume, scale);
}

glm::vec3 lightDirection(const ProjectLight& light, const render::Camera& camera,
                         const render::VolumeView& volume, const Survey& survey) {
    if (light.headlight()) return glm::vec3(0.0f, 0.0f, 1.0f);
    const double a = light.azimuthDegrees * std::numbers::pi / 180.0;
    const double e = light.elevationDegrees * std::numbers::pi / 180.0;
    if (light.frame == LightFrame::View)
        return glm::vec3(static_cast<float>(std::sin(a) * std::cos(e)),
                         static_cast<float>(std::sin(e)),
                         static_cast<float>(std::cos(a) * std::cos(e)));
    // Storage axes: 0 the sample (down), 1 the crossline, 2 the inline.
    const glm::dmat3 toWorld(glm::mat3(volume.voxelToWorld));
    const glm::dvec3 up = glm::normalize(-toWorld[0]);
    glm::dvec3 ahead = up;  // a degenerate transform: a light from straight up
    const AffineTransform& t = survey.transform;
    const double det = t.determinant();
    if (det != 0.0 && survey.inlines.step != 0 && survey.crosslines.step != 0) {
        // The map direction (sin a, cos a) (east, north) in inline and crossline numbers, J⁻¹·d.
        const double dx = std::sin(a), dy = std::cos(a);
        const double dil = (t.yPerCrossline * dx - t.xPerCrossline * dy) / det;
        const double dxl = (-t.yPerInline * dx + t.xPerInline * dy) / det;
        glm::dvec3 horizontal =
            toWorld * glm::dvec3(0.0, dxl / static_cast<double>(survey.crosslines.step),
                                 dil / static_cast<double>(survey.inlines.step));
        horizontal -= glm::dot(horizontal, up) * up;
        if (glm::length(horizontal) > 0.0)
            ahead = std::cos(e) * glm::normalize(horizontal) + std::sin(e) * up;
    }
    const glm::dvec3 eye = glm::dmat3(glm::mat3(camera.view())) * ahead;
    return glm::vec3(glm::normalize(eye));
}

render::RenderParams sceneParams(const ViewState& view, const render::RenderParams& base) {
    return toRenderParams(view.render, base);
}

std::vector<render::CurtainWall> curtainWalls(const Survey& survey, const ArbitraryLine& line) {
    std::vector<render::CurtainWall> walls;
    for (std::size_t i = 1; i < line.nodes.size(); ++i) {
        const LineNode &a = line.nodes[i - 1], &b = line.nodes[i];
        if (a == b) continue;
        if (walls.size() == static_cast<std::size_t>(render::kMaxCurtainWalls)) break;
        walls.push_back({static_cast<float>(survey.crosslines.indexOf(a.crosslineNumber)),
                         static_cast<float>(survey.inlines.indexOf(a.inlineNumber)),
                         static_cast<float>(survey.crosslines.indexOf(b.crosslineNumber)),
                         static_cast<float>(survey.inlines.indexOf(b.inlineNumber))});
    }
    return walls;
}

render::Scene buildScene(const SceneSource& source, const ViewState& view,
                         const render::RenderParams& base, render::Quality quality) {
    if (!source.dataset || !source.transfer)
        throw Error("a scene needs a dataset and a transfer function");
    const Dataset& dataset = *source.dataset;
    const VolumeShape shape = dataset.info.shape;
    const double verticalScale = resolvedVerticalScale(shape, view.verticalScale);
    render::Scene scene;
    scene.volume = sceneVolume(source, verticalScale);
    scene.transfer = transferTable(*source.transfer, dataset.info.type, dataset.info.mapping);
    if (source.streamed) scene.bricks = source.streamed->snapshot();
    scene.camera = toCamera(view.camera, framingCamera(scene.volume, 120.0f, 40.0f));
    scene.params = sceneParams(view, base);
    scene.params.quality = quality;
    scene.params.light = lightDirection(view.light, scene.camera, scene.volume, dataset.survey);
    // One step per sample at most, wherever the Z scale squeezes the samples below a world unit.
    const auto stepScale = static_cast<float>(std::min(1.0, verticalScale));
    scene.params.step *= stepScale;
    scene.params.referenceStep *= stepScale;
    if (view.slicePlanesShown) {
        // Storage axis 0 is the sample, 1 the crossline, 2 the inline.
        const auto at = [&](int axis, int64_t count) {
            return static_cast<float>(
                std::clamp<int64_t>(view.slices[static_cast<std::size_t>(axis)], 0, count - 1));
        };
        scene.planes = {render::SlicePlane{2, at(0, shape.inlines)},
                        render::SlicePlane{1, at(1, shape.crosslines)},
                        render::SlicePlane{0, at(2, shape.samples)}};
        if (source.line) scene.curtain = curtainWalls(dataset.survey, *source.line);
        const SectionDisplay& d = view.sections;
        scene.planeColours = planeColourTable(
            scene.transfer, dataset.info.type, dataset.info.mapping, d.colormap,
            sectionClip(d, symmetricClip(dataset.info.statistics, d.clipPercentile)),
            d.polarityReversed);
    }
    // Visible horizons as surfaces, the active one first.
    const int count = static_cast<int>(source.horizons.size());
    std::vector<int> order;
    if (view.activeHorizon >= 0 && view.activeHorizon < count) order.push_back(view.activeHorizon);
    for (int i = 0; i < count; ++i)
        if (i != view.activeHorizon) order.push_back(i);
    for (int i : order) {
        const SceneSource::Horizon& h = source.horizons[static_cast<std::size_t>(i)];
        if (!h.visible || !h.horizon ||
            scene.surfaces.size() >= static_cast<std::size_t>(render::kMaxSurfaces))
            continue;
        const std::shared_ptr<const HorizonSurface> data =
            source.surface ? source.surface(i)
                           : makeHorizonSurface(h.horizon->grid, dataset,
                                                source.streamed != nullptr, view.horizonColouring,
                                                *source.transfer, static_cast<uint64_t>(i) + 1);
        if (!data || data->empty) continue;
        scene.surfaces.push_back({data->heights.data(), data->colours.data(), data->minHeight,
                                  data->maxHeight, data->key});
        scene.keepAlive.push_back(data);
    }
    // The volume is centred on the world origin (centredVoxelToWorld): near and far tight
    // around it.
    glm::vec3 extent(0.0f);
    for (int a = 0; a < 3; ++a)
        extent += glm::abs(glm::vec3(scene.volume.voxelToWorld[a])) *
                  static_cast<float>(scene.volume.dims[a]);
    scene.camera.fitClipPlanes(glm::vec3(0.0f), 0.5f * glm::length(extent));
    return scene;
}

}  // namespace penumbra

namespace penumbra {

SceneSource ProjectSceneSource::source() const {
    SceneSource s;
    s.dataset = &dataset;
    s.streamed = streamed.get();
    s.transfer = &transfer;
    for (const ProjectHorizon& h : project.state.horizons)
        s.horizons.push_back({&h.horizon, h.visible});
    const int line = project.state.view.activeLine;
    if (line >= 0 && line < static_cast<int>(project.state.lines.size()))
        s.line = &project.state.lines[static_cast<std::size_t>(line)];
    return s;
}

ProjectSceneSource openProjectScene(const std::filesystem::path& manifest, StoreAccess access) {
    ProjectSceneSource p;
    p.project = loadProject(manifest);
    const ProjectState& state = p.project.state;
    if (state.volumes.empty()) throw Error(manifest.string(), "the project names no volume");
    const auto active = static_cast<std::size_t>(
        std::clamp(state.activeVolume, 0, static_cast<int>(state.volumes.size()) - 1));
    const std::filesystem::path volume = resolveVolumePath(manifest, state.volumes[active]);
    if (active < p.project.volumeMissing.size() && p.project.volumeMissing[active]) {
        for (const ProjectWarning& w : p.project.warnings)
            if (w.kind == ProjectWarning::Kind::MissingVolume && w.index == int(active))
                throw Error(w.message);
        throw Error(volume.string(), "the project's volume cannot be opened");
    }
    p.dataset = openDataset(volume, access);
    const VolumeShape shape = p.dataset.info.shape;
    if (shape.inlines != state.survey.inlines.count() ||
        shape.crosslines != state.survey.crosslines.count() ||
        shape.samples != state.survey.z.count)
        throw Error(volume.string(), "the volume (" + std::to_string(shape.inlines) + " × " +
                                         std::to_string(shape.crosslines) + " × " +
                                         std::to_string(shape.samples) +
                                         ") does not match the project's survey (" +
                                         std::to_string(state.survey.inlines.count()) + " × " +
                                         std::to_string(state.survey.crosslines.count()) + " × " +
                                         std::to_string(state.survey.z.count) + ")");
    p.dataset.survey = state.survey;  // the project's definition is authoritative
    if (isStreamed(p.dataset))
        p.streamed =
            std::make_shared<StreamedVolume>(p.dataset.store, StreamedVolume::defaultBudget());
    if (state.transferFunctions.empty()) {
        p.transfer = defaultTransferFunction(p.dataset);
    } else {
        const auto i = static_cast<std::size_t>(
            std::clamp(state.view.activeTransferFunction, 0,
                       static_cast<int>(state.transferFunctions.size()) - 1));
        p.transfer = state.transferFunctions[i];
    }
    return p;
}

}  // namespace penumbra
