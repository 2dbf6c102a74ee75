#pragma once

// Between the workspace (session, window layout) and the project file's state.
#include <QByteArray>

#include <filesystem>

#include "penumbra/project/Project.h"
#include "penumbra/scene/ProjectScene.h"
#include "penumbra/ui/SurveySession.h"

namespace penumbra::ui {

// The project state of what is on screen: `base` (the state last loaded or saved) with the
// session's survey, volume, transfer function, horizons and view, and the window's layout, laid
// over it. Fields the workspace does not show (other volumes and TFs, horizons that could not be
// loaded) stay as they were in `base`.
ProjectState captureProject(const ProjectState& base, const std::filesystem::path& manifest,
                            const SurveySession& session, const QByteArray& geometry,
                            const QByteArray& dockState);

// Puts a loaded project's horizons, transfer function, render parameters, camera and slice
// positions into a fresh session (the volume is already the project's).
void applyProject(const ProjectState& state, SurveySession& session);

}  // namespace penumbra::ui
