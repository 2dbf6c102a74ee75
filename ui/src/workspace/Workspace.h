#pragma once

#include <QMainWindow>
#include <QMessageBox>
#include <QObject>
#include <QStringList>
#include <QTimer>

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>

#include <vector>

#include "models/ProjectController.h"
#include "penumbra/project/Project.h"
#include "penumbra/render/Backends.h"
#include "penumbra/ui/SurveySession.h"

class QDialog;
class QDockWidget;
class QLabel;
class QMenu;
class QToolBar;
class QUndoStack;

namespace penumbra::ui {

class BaseMapDock;
class LineDock;
class HorizonsDock;
class RenderParamsDock;
class RenderService;
class SectionDisplayDock;
class SessionDock;
class SliceDock;
class SurveyInfoDock;
class TransferFunctionDock;
class View3D;

// The interpretation workspace, installed into a host window (the `penumbra` app's MainWindow,
// or any QMainWindow through the suite module, SuiteModule.h): the 3D view in the centre, the
// inline, crossline and time-slice docks, the transfer-function editor, render parameters,
// horizons, base map and survey readout around it, its menus, toolbar and status-bar readouts.
// Actions are created once and shared by menus and the toolbar; the View menu toggles every dock;
// an undo stack covers transfer-function and parameter edits and every horizon edit; recent files
// persist in QSettings. Destroying it removes all it added from the host (uninstall).
//
// Projects (docs/projects.md): the lifecycle (open, save, recover, lock, autosave) is the
// ProjectController's, which asks the workspace only for what it shows (ProjectWorkspace).
class Workspace : public QObject, private ProjectWorkspace {
    Q_OBJECT
  public:
    // Adds itself to `host`, which must outlive it; the device backend is the one the renderer
    // choice may use (the built-in CUDA one; tests pass their own).
    Workspace(QMainWindow& host, render::Backend backend, const render::DeviceBackend& device);
    ~Workspace() override;
    QMainWindow& host() const { return host_; }

    // Takes ownership of the session and builds the views for it.
    void openSession(std::unique_ptr<SurveySession> session) override;
    // Opens a dataset folder or .pvol file; shows a message and returns false if it cannot.
    bool openPath(const QString& path);
    // Starts the SEG-Y import wizard (optionally on a file) and opens what it imports.
    void importSegy(const QString& path = {});
    // Analysis ▸ Compute Attribute: the dialog on the open survey's dataset, then the offer to
    // open the new dataset (after the usual question about unsaved work).
    void computeAttribute();

    SurveySession* session() const override;
    SliceDock* sliceDock(SliceAxis axis) const;
    View3D* view3D() const { return view3D_; }
    TransferFunctionDock* transferFunctionDock() const { return tfDock_; }
    RenderParamsDock* renderParamsDock() const { return paramsDock_; }
    BaseMapDock* baseMapDock() const { return baseMapDock_; }
    LineDock* lineDock() const { return lineDock_; }
    SurveyInfoDock* surveyInfoDock() const { return infoDock_; }
    QUndoStack* undoStack() const { return undo_; }
    RenderService* renderService() const { return service_.get(); }
    // Every action, made once and shared by menus and toolbar.
    struct Actions {
        QAction *newProject = nullptr, *openProject = nullptr, *openDataset = nullptr,
                *save = nullptr, *saveAs = nullptr, *importSegy = nullptr, *export3d = nullptr,
                *autosaveInterval = nullptr, *quit = nullptr, *undo = nullptr, *redo = nullptr,
                *directionalOcclusion = nullptr, *resetCamera = nullptr, *viewInline = nullptr,
                *viewCrossline = nullptr, *viewTop = nullptr, *newHorizon = nullptr,
                *pickMode = nullptr, *track = nullptr, *fillHoles = nullptr,
                *computeAttribute = nullptr, *keyboardShortcuts = nullptr, *about = nullptr;
        std::vector<QAction*> exportViews;  // 3D, inline, crossline, time slice, base map
    };
    const Actions& actions() const { return actions_; }
    ProjectController* projectController() const { return controller_; }
    QLabel* cursorReadout() const { return cursorLabel_; }
    QStringList recentFiles() const;

    // --- Projects ----------------------------------------------------------------------------
    enum class Prompt {
        Recover,
        LockedElsewhere,
        UnsavedChanges,
        MissingVolume,
        Warnings,
        Error,
        OpenComputed
    };
    // Answers questions the window would ask with a message box (tests install their own).
    using PromptHandler =
        std::function<QMessageBox::StandardButton(Prompt prompt, const QString& text)>;
    void setPromptHandler(PromptHandler handler) { prompt_ = std::move(handler); }
    // Picks the volume file to use when a project's is missing (tests install their own).
    void setLocateVolumeHandler(std::function<QString(const QString& missing)> handler) {
        locate_ = std::move(handler);
    }

    bool openProject(const QString& manifest);
    // New project from a SEG-Y file: imported into <folder>/volumes/<name>, then saved at the
    // project file chosen on the wizard's last page (`manifest` fills it in; the default is in
    // the projects folder). With `interactive`, the wizard is shown; otherwise it runs with its
    // defaults.
    bool newProjectFromSegy(const QString& segy, const QString& manifest = {},
                            bool interactive = true);
    // Saves the current workspace as a project at `manifest` (also for a dataset or the demo).
    bool saveProjectAs(const QString& manifest);
    bool saveProject();  // Save As when there is no project yet (or it is read-only)
    // Asks about unsaved changes; false when the user cancels.
    bool maybeSave();
    // Writes the recovery file now if anything changed since the last save (the timer calls it).
    void autosaveNow();
    // Offers the autosaved work of an untitled session that did not end cleanly.
    bool offerUntitledRecovery();
    bool isProjectModified() const;
    QString projectPath() const;
    bool isReadOnly() const;
    HorizonsDock* horizonsDock() const { return horizonsDock_; }
    SectionDisplayDock* sectionDisplayDock() const { return sectionDock_; }
    static std::filesystem::path untitledRecoveryManifest();

    // Writes a view as an image through OpenImageIO (.png, .tif, .exr): `view` is one of
    // "3d", "inline", "crossline", "time", "basemap". The 3D view may be rendered at any size
    // (final quality); 0 keeps its on-screen size.
    // A 2D view is painted again at `width` (or `height`) pixels, its aspect kept, under
    // `title` (none: exportTitle; empty: no title band).
    bool exportView(const QString& view, const QString& path, int width = 0, int height = 0,
                    const std::optional<QString>& title = std::nullopt);
    // What a 2D view's export is titled by default: the survey and the line, slice or map.
    QString exportTitle(const QString& view) const;

  signals:
    // The host's title for the workspace (with Qt's [*] placeholder) and whether it is modified.
    void titleChanged(const QString& title, bool modified);

  protected:
    // The host's show, close and drop events.
    bool eventFilter(QObject* watched, QEvent* event) override;

  private:
    void showEvent(QShowEvent* event);
    void closeEvent(QCloseEvent* event);
    void dragEnterEvent(QDragEnterEvent* event);
    void dropEvent(QDropEvent* event);
    void createActions();
    void createDocks();
    std::vector<QDockWidget*> docks() const;
    // Gives every view and dock `session` (null: none, before a session goes).
    void handViewsTo(SurveySession* session);
    QMessageBox::StandardButton ask(Prompt prompt, const QString& text,
                                    QMessageBox::StandardButtons buttons,
                                    QMessageBox::StandardButton fallback);
    void showError(const QString& title, const QString& text) override;
    void updateTitle();
    void updateRecentMenu();
    // ProjectWorkspace: what the project controller asks of the window.
    QByteArray layoutGeometry() const override;
    QByteArray layoutState() const override;
    void restoreLayout(const QByteArray& geometry, const QByteArray& state) override;
    ProjectAnswer ask(ProjectPrompt prompt, const QString& text,
                      const std::vector<ProjectAnswer>& answers) override;
    QString locateVolume(const QString& missing) override;
    QString chooseProjectFile() override;
    void showStatus(const QString& text, int milliseconds) override;
    void rememberRecent(const QString& path);
    void showAbout();
    void showKeyboardShortcuts();
    void exportDialog(const QString& view);
    void applyDefaultDockSizes();

    QMainWindow& host_;
    render::Backend backend_;
    std::vector<QMenu*> menus_;  // added to the host's menu bar
    std::unique_ptr<RenderService> service_;
    std::unique_ptr<SurveySession> session_;
    QUndoStack* undo_;
    View3D* view3D_ = nullptr;
    SliceDock* sliceDocks_[3] = {nullptr, nullptr, nullptr};
    std::vector<SessionDock*> docks_;  // all of them, in the order createDocks places them
    TransferFunctionDock* tfDock_ = nullptr;
    RenderParamsDock* paramsDock_ = nullptr;
    BaseMapDock* baseMapDock_ = nullptr;
    LineDock* lineDock_ = nullptr;
    SurveyInfoDock* infoDock_ = nullptr;
    Actions actions_;
    QMenu* viewMenu_ = nullptr;
    QMenu* recentMenu_ = nullptr;
    QToolBar* toolBar_ = nullptr;
    // The dock layout to restore once the window is shown (empty: the first-run sizes), and the
    // default layout a saved one that cannot be restored falls back to.
    std::optional<QByteArray> pendingDockState_;
    bool waitingForSize_ = false;  // the pending layout waits for the window to be maximised
    bool windowAtItsSize() const;
    QByteArray defaultDockState_;
    void applyPendingDockState();
    QDialog* shortcutsDialog_ = nullptr;  // made on first use, then shown again
    QDockWidget* view3dDock_ = nullptr;   // the 3D view's dock in a host with its own centre
    QLabel* cursorLabel_ = nullptr;
    QLabel* frameLabel_ = nullptr;
    HorizonsDock* horizonsDock_ = nullptr;
    SectionDisplayDock* sectionDock_ = nullptr;

    ProjectController* controller_ = nullptr;
    QTimer autosave_;
    PromptHandler prompt_;
    std::function<QString(const QString&)> locate_;
};

}  // namespace penumbra::ui
