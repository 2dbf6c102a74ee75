#pragma once

// A project state in which every field differs from its default, for round-trip tests.
#include <cmath>
#include <filesystem>

#include "penumbra/project/Project.h"
#include "penumbra/synthetic/Synthetic.h"
#include "penumbra/volume/VolumeFile.h"

namespace penumbra::test {

inline void writeSmallVolume(const std::filesystem::path& path, VolumeShape shape) {
    std::filesystem::create_directories(path.parent_path());
    VolumeFileWriter writer(path, shape, VoxelType::UInt8, ValueMapping{-1.0, 2.0 / 255.0});
    writer.commit();
}

// `variant` changes every value so that two states differ everywhere; `edge` sets the survey's
// IL × XL size (the horizon grids' size).
inline ProjectState richProjectState(const std::filesystem::path& manifest, int variant,
                                     int64_t edge = 48) {
    const double v = variant;
    SyntheticSpec spec;
    spec.shape = {edge, edge + 7, 64};
    spec.seed = static_cast<uint64_t>(variant);
    ProjectState s;
    s.name = "Project " + std::to_string(variant);
    s.survey = SyntheticModel(spec).survey();
    const auto folder = projectFolder(manifest);
    writeSmallVolume(folder / "volumes" / "seismic.pvol", spec.shape);
    const auto outside = folder.parent_path() / ("outside-" + std::to_string(variant) + ".pvol");
    writeSmallVolume(outside, spec.shape);
    s.volumes = {
        {"seismic", "volumes/seismic.pvol", "/data/survey-" + std::to_string(variant) + ".sgy"},
        {"attribute", std::filesystem::absolute(outside), ""}};
    s.activeVolume = 1;
    TransferFunction seismic = TransferFunction::seismic(1000.0 + v);
    seismic.opacity[0].opacity = 0.125f + 0.01f * static_cast<float>(variant);
    s.transferFunctions = {seismic, TransferFunction::gray(3.5 * v)};
    for (int k = 0; k < 2; ++k) {
        ProjectHorizon ph;
        Horizon& h = ph.horizon;
        h = makeHorizon(s.survey, "H" + std::to_string(k) + "-" + std::to_string(variant),
                        k ? HorizonEvent::ZeroCrossingDown : HorizonEvent::Trough);
        h.colour = horizonPalette(k + variant);
        for (int64_t il = 0; il < h.grid.inlines; ++il)
            for (int64_t xl = 0; xl < h.grid.crosslines; ++xl) {
                const float z = static_cast<float>(100.0 + v + 3.1 * il + 0.7 * xl + 10 * k +
                                                   std::sin(0.3 * xl));
                if ((il * 7 + xl * 3 + k) % 11 == 0) continue;  // holes
                h.grid.set(il, xl, z,
                           (il + xl) % 17 == 0 ? HorizonCell::Interpolated : HorizonCell::Tracked);
            }
        h.grid.set(3, 4, 123.25f, HorizonCell::Seed);
        h.seeds = {{s.survey.inlines.first + 3.0, s.survey.crosslines.first + 4.0, 123.25},
                   {s.survey.inlines.first + 10.0, s.survey.crosslines.first + 1.0, 140.5 + v}};
        ph.visible = k == 0;
        ph.line = {1.5 + k, k == 0 ? LineStyle::Dotted : LineStyle::Dashed};
        ph.tracker.searchWindow = 4 + k;
        ph.tracker.minCorrelation = 0.7 + 0.01 * v;
        ph.tracker.stages = 3;
        ph.tracker.diagonalNeighbours = true;
        s.horizons.push_back(ph);
    }
    const double il0 = s.survey.inlines.first, xl0 = s.survey.crosslines.first;
    s.lines = {{"A-" + std::to_string(variant), {{il0 + 1, xl0 + 2}, {il0 + 20.5, xl0 + 30 + v}}},
               {"B", {{il0, xl0}, {il0 + 5, xl0 + 9.25}, {il0 + 30, xl0 + 1}}}};
    ProjectView& view = s.view;
    view.slices = {static_cast<int>(edge / 2), 5 + variant % 3, 31};
    view.slicePlanesShown = false;
    view.sections = {SeismicColormap::CoolWarm,
                     ClipMode::Amplitude,
                     1.25 + 0.25 * variant,
                     4321.5 + v,
                     true,
                     SectionMode::WiggleDensity,
                     TimeSliceOrientation::Lines,
                     true,
                     true,
                     12.5,
                     250.0 + v};
    view.camera = {{0.125, -0.25, 0.5 + 0.001 * v}, 12.5 + v, -33.0, 4.75, 41.0, true, 1.75};
    view.render = {"ea", 0.75, 4, 22.5 + v, 1.8, 0.65, false, 0.375};
    view.verticalScale = 0.25 + 0.125 * variant;
    view.activeTransferFunction = 1;
    view.light = {LightFrame::Survey, 135.0 + v, 35.0};
    view.activeHorizon = 1;
    view.activeLine = 1;
    view.windowGeometry = "AdnQywADAAAAAAAAAAAAAAAAB38AAAQ3AAAAAAAAAAA=" + std::to_string(variant);
    view.dockState =
        "AAAA/wAAAAD9AAAAAgAAAAAAAAEqAAAC3/wCAAAAAvsAAAAUAGkAbgBsAGkAbgBlAEQAbwBjAGsBAAAAFQ==" +
        std::to_string(variant);
    return s;
}

}  // namespace penumbra::test
