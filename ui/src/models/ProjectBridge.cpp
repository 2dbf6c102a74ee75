#include "penumbra/ui/ProjectBridge.h"

namespace penumbra::ui {

ProjectState captureProject(const ProjectState& base, const std::filesystem::path& manifest,
                            const SurveySession& session, const QByteArray& geometry,
                            const QByteArray& dockState) {
    ProjectState s = base;
    if (s.name.empty())
        s.name = manifest.empty() ? session.survey().name : manifest.stem().string();
    s.survey = session.survey();
    const std::filesystem::path volume = session.dataset().volumePath;
    const std::filesystem::path stored =
        manifest.empty() ? std::filesystem::absolute(volume) : manifestVolumePath(manifest, volume);
    if (s.volumes.empty()) s.volumes.push_back({"seismic", stored, ""});
    s.activeVolume = std::clamp(s.activeVolume, 0, static_cast<int>(s.volumes.size()) - 1);
    s.volumes[static_cast<std::size_t>(s.activeVolume)].path = stored;
    if (s.transferFunctions.empty()) s.transferFunctions.push_back(session.transferFunction());
    s.view.activeTransferFunction = std::clamp(s.view.activeTransferFunction, 0,
                                               static_cast<int>(s.transferFunctions.size()) - 1);
    s.transferFunctions[static_cast<std::size_t>(s.view.activeTransferFunction)] =
        session.transferFunction();
    s.horizons.clear();
    for (int i = 0; i < session.horizonCount(); ++i) {
        const auto& e = session.horizonEntry(i);
        s.horizons.push_back({e.horizon, e.visible, e.tracker, e.line});
    }
    s.lines.clear();
    for (int i = 0; i < session.lineCount(); ++i) s.lines.push_back(session.line(i));
    s.view.activeLine = session.activeLine();
    s.view.slices = {session.index(SliceAxis::Inline), session.index(SliceAxis::Crossline),
                     session.index(SliceAxis::Time)};
    s.view.slicePlanesShown = session.slicePlanesShown();
    s.view.verticalScale = session.verticalScale();
    s.view.sections = session.sectionDisplay();
    s.view.camera = fromCamera(session.camera());
    s.view.render = fromRenderParams(session.renderParams());
    s.view.activeHorizon = session.activeHorizon();
    s.view.horizonColouring = session.horizonColouring();
    s.view.light = session.light();
    s.view.windowGeometry = geometry.toBase64().toStdString();
    s.view.dockState = dockState.toBase64().toStdString();
    return s;
}

void applyProject(const ProjectState& state, SurveySession& session) {
    if (!state.transferFunctions.empty()) {
        const auto i = static_cast<std::size_t>(
            std::clamp(state.view.activeTransferFunction, 0,
                       static_cast<int>(state.transferFunctions.size()) - 1));
        session.setTransferFunction(state.transferFunctions[i]);
    }
    session.setRenderParams(toRenderParams(state.view.render, session.renderParams()));
    session.setVerticalScale(state.view.verticalScale);  // before the camera, which it moves
    session.setCamera(toCamera(state.view.camera, session.camera()));
    session.setIndex(SliceAxis::Inline, state.view.slices[0]);
    session.setIndex(SliceAxis::Crossline, state.view.slices[1]);
    session.setIndex(SliceAxis::Time, state.view.slices[2]);
    session.setSlicePlanesShown(state.view.slicePlanesShown);
    session.setSectionDisplay(state.view.sections);
    session.setLight(state.view.light);
    for (const ProjectHorizon& h : state.horizons) {
        SurveySession::HorizonEntry entry;
        entry.horizon = h.horizon;
        entry.visible = h.visible;
        entry.tracker = h.tracker;
        entry.line = h.line;
        session.insertHorizon(std::move(entry));
    }
    session.setActiveHorizon(state.view.activeHorizon);
    for (const ArbitraryLine& line : state.lines) session.insertLine(line);
    session.setActiveLine(state.view.activeLine);
    session.setHorizonColouring(state.view.horizonColouring);
}

std::unique_ptr<SurveySession> openProjectSession(const std::filesystem::path& manifest,
                                                  StoreAccess access) {
    ProjectSceneSource opened = openProjectScene(manifest, access);
    auto session = std::make_unique<SurveySession>(std::move(opened.dataset));
    applyProject(opened.project.state, *session);
    return session;
}

std::unique_ptr<SurveySession> openDatasetSession(const std::filesystem::path& path,
                                                  StoreAccess access) {
    return std::make_unique<SurveySession>(openDataset(path, access));
}

}  // namespace penumbra::ui
