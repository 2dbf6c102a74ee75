#pragma once

#include <QMainWindow>
#include <QMessageBox>
#include <QStringList>

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

#include "penumbra/render/Backends.h"
#include "workspace/Workspace.h"

namespace penumbra::ui {

// The `penumbra` application's window: a thin host of the workspace (Workspace.h), which adds
// the 3D view, docks, menus, toolbar and readouts to it, as the suite module (SuiteModule.h) adds
// them to another application's window. The host gives it the first-run size and shows the
// workspace's title; the rest is the workspace's, reached through workspace() or the shortcuts
// below.
class MainWindow : public QMainWindow {
    Q_OBJECT
  public:
    explicit MainWindow(render::Backend backend = render::Backend::Auto, QWidget* parent = nullptr);
    MainWindow(render::Backend backend, const render::DeviceBackend& device,
               QWidget* parent = nullptr);
    ~MainWindow() override;

    Workspace& workspace() const { return *workspace_; }

    using Actions = Workspace::Actions;
    using Prompt = Workspace::Prompt;
    using PromptHandler = Workspace::PromptHandler;

    void openSession(std::unique_ptr<SurveySession> session) {
        workspace_->openSession(std::move(session));
    }
    bool openPath(const QString& path) { return workspace_->openPath(path); }
    void importSegy(const QString& path = {}) { workspace_->importSegy(path); }
    SurveySession* session() const { return workspace_->session(); }
    SliceDock* sliceDock(SliceAxis axis) const { return workspace_->sliceDock(axis); }
    View3D* view3D() const { return workspace_->view3D(); }
    TransferFunctionDock* transferFunctionDock() const {
        return workspace_->transferFunctionDock();
    }
    RenderParamsDock* renderParamsDock() const { return workspace_->renderParamsDock(); }
    BaseMapDock* baseMapDock() const { return workspace_->baseMapDock(); }
    SurveyInfoDock* surveyInfoDock() const { return workspace_->surveyInfoDock(); }
    HorizonsDock* horizonsDock() const { return workspace_->horizonsDock(); }
    SectionDisplayDock* sectionDisplayDock() const { return workspace_->sectionDisplayDock(); }
    QUndoStack* undoStack() const { return workspace_->undoStack(); }
    RenderService* renderService() const { return workspace_->renderService(); }
    const Actions& actions() const { return workspace_->actions(); }
    ProjectController* projectController() const { return workspace_->projectController(); }
    QLabel* cursorReadout() const { return workspace_->cursorReadout(); }
    QStringList recentFiles() const { return workspace_->recentFiles(); }
    void setPromptHandler(PromptHandler handler) {
        workspace_->setPromptHandler(std::move(handler));
    }
    void setLocateVolumeHandler(std::function<QString(const QString& missing)> handler) {
        workspace_->setLocateVolumeHandler(std::move(handler));
    }
    bool openProject(const QString& manifest) { return workspace_->openProject(manifest); }
    bool newProjectFromSegy(const QString& segy, const QString& manifest = {},
                            bool interactive = true) {
        return workspace_->newProjectFromSegy(segy, manifest, interactive);
    }
    bool saveProjectAs(const QString& manifest) { return workspace_->saveProjectAs(manifest); }
    bool saveProject() { return workspace_->saveProject(); }
    bool maybeSave() { return workspace_->maybeSave(); }
    void autosaveNow() { workspace_->autosaveNow(); }
    bool offerUntitledRecovery() { return workspace_->offerUntitledRecovery(); }
    bool isProjectModified() const { return workspace_->isProjectModified(); }
    QString projectPath() const { return workspace_->projectPath(); }
    bool isReadOnly() const { return workspace_->isReadOnly(); }
    static std::filesystem::path untitledRecoveryManifest() {
        return Workspace::untitledRecoveryManifest();
    }
    bool exportView(const QString& view, const QString& path, int width = 0, int height = 0,
                    const std::optional<QString>& title = std::nullopt) {
        return workspace_->exportView(view, path, width, height, title);
    }
    QString exportTitle(const QString& view) const { return workspace_->exportTitle(view); }

  private:
    Workspace* workspace_;  // a child; deleted first in the destructor (uninstall)
};

}  // namespace penumbra::ui
