#pragma once

// Between the workspace (session, window layout) and the project file's state.
#include <QByteArray>

#include <filesystem>
#include <memory>

#include "penumbra/project/Project.h"
#include "penumbra/scene/ProjectScene.h"
#include "penumbra/ui/Export.h"
#include "penumbra/ui/SurveySession.h"

namespace penumbra::ui {

// The project state of what is on screen: `base` (the state last loaded or saved) with the
// session's survey, volume, transfer function, horizons and view, and the window's layout, laid
// over it. Fields the workspace does not show (other volumes and TFs, horizons that could not be
// loaded) stay as they were in `base`.
PENUMBRA_WIDGETS_EXPORT ProjectState captureProject(const ProjectState& base,
                                                    const std::filesystem::path& manifest,
                                                    const SurveySession& session,
                                                    const QByteArray& geometry,
                                                    const QByteArray& dockState);

// Puts a loaded project's horizons, transfer function, render parameters, camera and slice
// positions into a fresh session (the volume is already the project's).
PENUMBRA_WIDGETS_EXPORT void applyProject(const ProjectState& state, SurveySession& session);

/// The session a host shares between its Penumbra widgets, made from a project: its active volume
/// (read into memory, or streamed where `access` says or the volume is too large), transfer
/// function, horizons and saved view, as the workspace opens it. Throws penumbra::Error naming
/// the manifest or the volume and the problem (a missing, damaged or mismatched volume).
PENUMBRA_WIDGETS_EXPORT std::unique_ptr<SurveySession> openProjectSession(
    const std::filesystem::path& manifest, StoreAccess access = StoreAccess::Automatic);
/// The same from a dataset folder or a .pvol volume (penumbra::openDataset): the survey's middle
/// slices, the default transfer function. Throws penumbra::Error naming the path and the problem.
PENUMBRA_WIDGETS_EXPORT std::unique_ptr<SurveySession> openDatasetSession(
    const std::filesystem::path& path, StoreAccess access = StoreAccess::Automatic);

}  // namespace penumbra::ui
