#include "models/ProjectController.h"

#include <QDateTime>
#include <QFileInfo>
#include <QStandardPaths>
#include <QStringList>

#include <algorithm>

#include "penumbra/core/Error.h"
#include "penumbra/ui/ProjectBridge.h"

namespace penumbra::ui {
namespace fs = std::filesystem;

ProjectController::ProjectController(ProjectWorkspace& workspace, QObject* parent)
    : QObject(parent), workspace_(workspace) {
    restartAutosaveClock();
}

ProjectController::~ProjectController() = default;

fs::path ProjectController::untitledRecoveryManifest() {
    const QString base = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation);
    return fs::path(base.toStdString()) / "recovery" / "untitled.penumbra";
}

fs::path ProjectController::recoveryManifest() const {
    return manifest_.empty() ? untitledRecoveryManifest() : manifest_;
}

ProjectState ProjectController::capture() const {
    SurveySession* session = workspace_.session();
    if (!session) return {};
    return captureProject(baseline_, manifest_, *session, workspace_.layoutGeometry(),
                          workspace_.layoutState());
}

bool ProjectController::modified() const {
    return workspace_.session() && interpretationDiffers(capture(), baseline_);
}

void ProjectController::release() {
    lock_.release();
    manifest_.clear();
    readOnly_ = false;
    baseline_ = {};
}

void ProjectController::close() {
    release();
    emit projectChanged();
}

bool ProjectController::openDataset(const fs::path& path) {
    if (!maybeSave()) return false;
    try {
        auto session = std::make_unique<SurveySession>(penumbra::openDataset(path, storeAccess_));
        release();
        workspace_.openSession(std::move(session));
    } catch (const Error& e) {
        workspace_.showError(tr("Cannot open"), QString::fromStdString(e.what()));
        return false;
    }
    baseline_ = capture();  // an untitled workspace starts unmodified
    restartAutosaveClock();
    emit projectChanged();
    emit fileUsed(QFileInfo(QString::fromStdString(path.string())).absoluteFilePath());
    return true;
}

bool ProjectController::openLoadedState(const LoadedProject& loaded, const fs::path& pathsFrom) {
    ProjectState state = loaded.state;
    if (state.volumes.empty()) {
        workspace_.showError(
            tr("Cannot open project"),
            tr("%1: the project has no volume").arg(QString::fromStdString(pathsFrom.string())));
        return false;
    }
    const auto active = static_cast<std::size_t>(state.activeVolume);
    fs::path volume = resolveVolumePath(pathsFrom, state.volumes[active]);
    if (active < loaded.volumeMissing.size() && loaded.volumeMissing[active]) {
        const QString missing = QString::fromStdString(volume.string());
        QString reason = missing;
        for (const ProjectWarning& w : loaded.warnings)
            if (w.kind == ProjectWarning::Kind::MissingVolume && w.index == int(active))
                reason = QString::fromStdString(w.message);
        if (workspace_.ask(
                ProjectPrompt::MissingVolume,
                tr("The project's volume cannot be opened:\n%1\n\nLocate it?").arg(reason),
                {ProjectAnswer::Yes, ProjectAnswer::Cancel}) != ProjectAnswer::Yes)
            return false;
        const QString chosen = workspace_.locateVolume(missing);
        if (chosen.isEmpty()) return false;
        volume = chosen.toStdString();
    }
    Dataset dataset;
    try {
        dataset = penumbra::openDataset(volume, storeAccess_);
    } catch (const Error& e) {
        workspace_.showError(tr("Cannot open project"), QString::fromStdString(e.what()));
        return false;
    }
    const VolumeShape shape = dataset.info.shape;
    if (shape.inlines != state.survey.inlines.count() ||
        shape.crosslines != state.survey.crosslines.count() ||
        shape.samples != state.survey.z.count) {
        workspace_.showError(
            tr("Cannot open project"),
            tr("%1: the volume (%2 × %3 × %4) does not match the project's survey (%5 × %6 × %7)")
                .arg(QString::fromStdString(volume.string()))
                .arg(shape.inlines)
                .arg(shape.crosslines)
                .arg(shape.samples)
                .arg(state.survey.inlines.count())
                .arg(state.survey.crosslines.count())
                .arg(state.survey.z.count));
        return false;
    }
    dataset.survey = state.survey;  // the project's definition is authoritative
    auto session = std::make_unique<SurveySession>(std::move(dataset));
    try {
        applyProject(state, *session);
    } catch (const Error& e) {
        workspace_.showError(tr("Cannot open project"), QString::fromStdString(e.what()));
        return false;
    }
    workspace_.openSession(std::move(session));
    workspace_.restoreLayout(
        QByteArray::fromBase64(QByteArray::fromStdString(state.view.windowGeometry)),
        QByteArray::fromBase64(QByteArray::fromStdString(state.view.dockState)));
    QStringList problems;
    for (const ProjectWarning& w : loaded.warnings)
        if (w.kind != ProjectWarning::Kind::MissingVolume)
            problems << QString::fromStdString(w.message);
    if (!problems.isEmpty())
        workspace_.ask(
            ProjectPrompt::Warnings,
            tr("The project opened, but:\n\n%1").arg(problems.join(QStringLiteral("\n"))),
            {ProjectAnswer::Ok});
    return true;
}

bool ProjectController::openProject(const fs::path& path) {
    if (!maybeSave()) return false;
    const fs::path manifest = fs::absolute(path);
    LoadedProject loaded;
    try {
        loaded = loadProject(manifest);
    } catch (const Error& e) {
        workspace_.showError(tr("Cannot open project"), QString::fromStdString(e.what()));
        return false;
    }
    // The lock: a holder elsewhere gets a read-only offer. The OS releases the lock of a process
    // that died, so a crashed session's project opens normally.
    ProjectLock lock;
    bool readOnly = false;
    try {
        if (const auto holder = ProjectLock::acquire(manifest, lock)) {
            const auto answer =
                workspace_.ask(ProjectPrompt::LockedElsewhere,
                               tr("%1 is open in %2.\n\nOpen it read-only?")
                                   .arg(QString::fromStdString(manifest.filename().string()),
                                        QString::fromStdString(holder->describe())),
                               {ProjectAnswer::Open, ProjectAnswer::Cancel});
            if (answer == ProjectAnswer::Cancel) return false;
            readOnly = true;
        }
    } catch (const Error& e) {
        readOnly = true;  // a folder we cannot write to: read-only, said in the status bar
        workspace_.showStatus(QString::fromStdString(e.what()), 8000);
    }
    // Unsaved work of a session that ended without saving (ours only when we hold the lock).
    bool recovered = false;
    LoadedProject toOpen = loaded;
    if (!readOnly && hasRecovery(manifest)) {
        const QDateTime when =
            QFileInfo(QString::fromStdString(recoveryPath(manifest).string())).lastModified();
        const auto answer = workspace_.ask(
            ProjectPrompt::Recover,
            tr("Penumbra did not close %1 cleanly. Recover the unsaved work autosaved at %2?")
                .arg(QString::fromStdString(manifest.filename().string()),
                     when.toString(Qt::ISODate)),
            {ProjectAnswer::Yes, ProjectAnswer::Discard, ProjectAnswer::Later,
             ProjectAnswer::Cancel});
        if (answer == ProjectAnswer::Cancel) return false;
        if (answer == ProjectAnswer::Yes) {
            try {
                toOpen = loadRecovery(manifest);
                recovered = true;
            } catch (const Error& e) {
                workspace_.showError(tr("Cannot recover"), QString::fromStdString(e.what()));
                keepRecovery(manifest);  // unreadable now, but it is the user's only copy
            }
        } else if (answer == ProjectAnswer::Discard) {
            removeRecovery(manifest);
        } else {
            keepRecovery(manifest);  // only an explicit Discard removes unsaved work
        }
    }
    if (!openLoadedState(toOpen, manifest)) return false;
    lock_ = std::move(lock);
    manifest_ = manifest;
    readOnly_ = readOnly;
    baseline_ = loaded.state;  // recovered work and a relocated volume count as unsaved changes
    if (!recovered && toOpen.state.volumes != loaded.state.volumes)
        baseline_.volumes = toOpen.state.volumes;
    restartAutosaveClock();
    emit projectChanged();
    emit fileUsed(QString::fromStdString(manifest.string()));
    workspace_.showStatus(
        tr("Opened %1%2%3")
            .arg(QString::fromStdString(manifest.string()),
                 readOnly_ ? tr(" read-only") : QString(),
                 recovered ? tr(" with recovered work (not saved yet)") : QString()),
        8000);
    return true;
}

bool ProjectController::offerUntitledRecovery() {
    const fs::path manifest = untitledRecoveryManifest();
    if (!hasRecovery(manifest)) return false;
    const QDateTime when =
        QFileInfo(QString::fromStdString(recoveryPath(manifest).string())).lastModified();
    const auto answer = workspace_.ask(
        ProjectPrompt::Recover,
        tr("Penumbra did not close cleanly. Recover the unsaved work autosaved at %1?")
            .arg(when.toString(Qt::ISODate)),
        {ProjectAnswer::Yes, ProjectAnswer::Discard, ProjectAnswer::Later});
    if (answer == ProjectAnswer::Discard) removeRecovery(manifest);
    if (answer != ProjectAnswer::Yes) {
        if (answer != ProjectAnswer::Discard) keepRecovery(manifest);
        return false;
    }
    try {
        const LoadedProject loaded = loadRecovery(manifest);
        if (!openLoadedState(loaded, manifest)) return false;
        release();
        baseline_ = {};  // nothing of it is saved anywhere yet
        baseline_.volumes = loaded.state.volumes;
        restartAutosaveClock();
        emit projectChanged();
        return true;
    } catch (const Error& e) {
        workspace_.showError(tr("Cannot recover"), QString::fromStdString(e.what()));
        return false;
    }
}

bool ProjectController::startNewProject(std::unique_ptr<SurveySession> session,
                                        const fs::path& manifestPath,
                                        const std::string& sourceSegy) {
    const fs::path manifest = fs::absolute(manifestPath);
    const fs::path volume = session->dataset().volumePath;
    release();
    workspace_.openSession(std::move(session));
    baseline_ = {};
    baseline_.name = manifest.stem().string();
    baseline_.volumes = {{"seismic", manifestVolumePath(manifest, volume), sourceSegy}};
    return saveAs(manifest);
}

bool ProjectController::saveAs(fs::path manifest) {
    SurveySession* session = workspace_.session();
    if (!session) return false;
    manifest = fs::absolute(manifest);
    if (manifest.extension() != kProjectExtension) manifest += kProjectExtension;
    std::error_code folderError;
    fs::create_directories(projectFolder(manifest), folderError);
    if (folderError) {
        workspace_.showError(tr("Cannot save project"),
                             tr("%1: cannot create the project folder: %2")
                                 .arg(QString::fromStdString(projectFolder(manifest).string()),
                                      QString::fromStdString(folderError.message())));
        return false;
    }
    // Every writer of a project holds its lock.
    ProjectLock lock;
    if (manifest != manifest_ || readOnly_) {
        try {
            if (const auto holder = ProjectLock::acquire(manifest, lock)) {
                workspace_.showError(tr("Cannot save project"),
                                     tr("%1 is open in %2.")
                                         .arg(QString::fromStdString(manifest.string()),
                                              QString::fromStdString(holder->describe())));
                return false;
            }
        } catch (const Error& e) {
            workspace_.showError(tr("Cannot save project"), QString::fromStdString(e.what()));
            return false;
        }
    }
    ProjectState base = baseline_;
    if (base.name.empty() || manifest != manifest_) base.name = manifest.stem().string();
    const ProjectState state = captureProject(base, manifest, *session, workspace_.layoutGeometry(),
                                              workspace_.layoutState());
    try {
        saveProject(manifest, state);
    } catch (const Error& e) {
        workspace_.showError(tr("Cannot save project"), QString::fromStdString(e.what()));
        return false;
    }
    removeRecoveryUnlessKept(recoveryManifest());  // the untitled or the old project's file
    if (lock.held()) {
        lock_ = std::move(lock);
        readOnly_ = false;
    }
    manifest_ = manifest;
    baseline_ = state;
    restartAutosaveClock();
    emit projectChanged();
    emit fileUsed(QString::fromStdString(manifest.string()));
    workspace_.showStatus(tr("Saved %1").arg(QString::fromStdString(manifest.string())), 5000);
    return true;
}

bool ProjectController::save() {
    if (!workspace_.session()) return false;
    if (manifest_.empty() || readOnly_) {
        const QString chosen = workspace_.chooseProjectFile();
        return !chosen.isEmpty() && saveAs(chosen.toStdString());
    }
    const ProjectState state = capture();
    try {
        saveProject(manifest_, state);
    } catch (const Error& e) {
        workspace_.showError(
            tr("Cannot save project"),
            tr("%1\n\nThe project on disk is unchanged.").arg(QString::fromStdString(e.what())));
        return false;
    }
    baseline_ = state;
    removeRecoveryUnlessKept(manifest_);
    restartAutosaveClock();
    emit projectChanged();
    workspace_.showStatus(tr("Saved %1").arg(QString::fromStdString(manifest_.string())), 5000);
    return true;
}

bool ProjectController::recoveryKept(const fs::path& manifest) const {
    return std::find(keptRecoveries_.begin(), keptRecoveries_.end(), manifest) !=
           keptRecoveries_.end();
}

void ProjectController::removeRecoveryUnlessKept(const fs::path& manifest) {
    if (!recoveryKept(manifest)) removeRecovery(manifest);
}

void ProjectController::keepRecovery(const fs::path& manifest) {
    if (!recoveryKept(manifest)) keptRecoveries_.push_back(manifest);
    workspace_.showStatus(
        tr("The unsaved work of the earlier session is kept in %1; autosave is off for this "
           "project until it is recovered or discarded")
            .arg(QString::fromStdString(recoveryPath(manifest).string())),
        10000);
}

void ProjectController::tick() {
    if (clock_() - lastAutosave_ < interval_) return;
    restartAutosaveClock();
    autosaveNow();
}

bool ProjectController::autosaveNow() {
    SurveySession* session = workspace_.session();
    if (!session || readOnly_ || recoveryKept(recoveryManifest())) return false;
    const ProjectState state = capture();
    if (!interpretationDiffers(state, baseline_) && state.view == baseline_.view) return false;
    try {
        const fs::path manifest = recoveryManifest();
        fs::create_directories(projectFolder(manifest));
        // Untitled work refers to its volume by absolute path (the recovery folder is elsewhere).
        const ProjectState toWrite =
            manifest_.empty() ? captureProject(baseline_, {}, *session, workspace_.layoutGeometry(),
                                               workspace_.layoutState())
                              : state;
        saveRecovery(manifest, toWrite);
        workspace_.showStatus(tr("Autosaved unsaved work"), 3000);
        return true;
    } catch (const std::exception& e) {
        workspace_.showStatus(tr("Autosave failed: %1").arg(QString::fromLocal8Bit(e.what())),
                              8000);
        return false;
    }
}

bool ProjectController::maybeSave() {
    if (!workspace_.session()) return true;
    if (modified()) {
        const QString name = manifest_.empty()
                                 ? tr("this survey")
                                 : QString::fromStdString(manifest_.filename().string());
        const auto answer =
            workspace_.ask(ProjectPrompt::UnsavedChanges, tr("Save the changes to %1?").arg(name),
                           {ProjectAnswer::Save, ProjectAnswer::Discard, ProjectAnswer::Cancel});
        if (answer == ProjectAnswer::Cancel) return false;
        if (answer == ProjectAnswer::Save && !save()) return false;
    } else if (!manifest_.empty() && !readOnly_ && !(capture().view == baseline_.view)) {
        // Only the view changed (camera, slices, layout): kept without asking.
        try {
            const ProjectState state = capture();
            saveProject(manifest_, state);
            baseline_ = state;
        } catch (const Error&) {
            // the interpretation is saved; a lost camera position is not worth a dialog here
        }
    }
    if (!readOnly_) removeRecoveryUnlessKept(recoveryManifest());
    return true;
}

}  // namespace penumbra::ui
