#pragma once

#include <QMainWindow>
#include <QStringList>

#include <map>
#include <memory>

#include "penumbra/render/Backends.h"
#include "penumbra/ui/SurveySession.h"

class QLabel;
class QMenu;
class QToolBar;
class QUndoStack;

namespace penumbra::ui {

class BaseMapDock;
class RenderParamsDock;
class RenderService;
class SliceDock;
class SurveyInfoDock;
class TransferFunctionDock;
class View3D;

// The interpretation workspace: the 3D view in the centre, the inline, crossline and time-slice
// docks, the transfer-function editor, render parameters, base map and survey readout around it.
// Actions are created once and shared by menus and the toolbar; the View menu toggles every
// dock; an undo stack covers slice moves, transfer-function edits and parameter changes; the
// window geometry, dock layout and recent files persist in QSettings.
class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(render::Backend backend = render::Backend::Auto, QWidget* parent = nullptr);
    ~MainWindow() override;

    // Takes ownership of the session and builds the views for it.
    void openSession(std::unique_ptr<SurveySession> session);
    // Opens a dataset folder or .pvol file; shows a message and returns false if it cannot.
    bool openPath(const QString& path);
    // Starts the SEG-Y import wizard (optionally on a file) and opens what it imports.
    void importSegy(const QString& path = {});

    SurveySession* session() const { return session_.get(); }
    SliceDock* sliceDock(SliceAxis axis) const;
    View3D* view3D() const { return view3D_; }
    TransferFunctionDock* transferFunctionDock() const { return tfDock_; }
    RenderParamsDock* renderParamsDock() const { return paramsDock_; }
    BaseMapDock* baseMapDock() const { return baseMapDock_; }
    SurveyInfoDock* surveyInfoDock() const { return infoDock_; }
    QUndoStack* undoStack() const { return undo_; }
    RenderService* renderService() const { return service_.get(); }
    QAction* action(const QString& name) const;
    QLabel* cursorReadout() const { return cursorLabel_; }
    QStringList recentFiles() const;

    // Writes a view as an image through OpenImageIO (.png, .tif, .exr): `view` is one of
    // "3d", "inline", "crossline", "time", "basemap". The 3D view may be rendered at any size
    // (final quality); 0 keeps its on-screen size.
    bool exportView(const QString& view, const QString& path, int width = 0, int height = 0);

protected:
    void closeEvent(QCloseEvent* event) override;
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dropEvent(QDropEvent* event) override;

private:
    void createActions();
    void updateRecentMenu();
    void rememberRecent(const QString& path);
    void showAbout();
    void exportDialog(const QString& view);

    render::Backend backend_;
    std::unique_ptr<RenderService> service_;
    std::unique_ptr<SurveySession> session_;
    QUndoStack* undo_;
    View3D* view3D_ = nullptr;
    SliceDock* sliceDocks_[3] = {nullptr, nullptr, nullptr};
    TransferFunctionDock* tfDock_ = nullptr;
    RenderParamsDock* paramsDock_ = nullptr;
    BaseMapDock* baseMapDock_ = nullptr;
    SurveyInfoDock* infoDock_ = nullptr;
    std::map<QString, QAction*> actions_;
    QMenu* viewMenu_ = nullptr;
    QMenu* recentMenu_ = nullptr;
    QToolBar* toolBar_ = nullptr;
    QLabel* cursorLabel_ = nullptr;
    QLabel* frameLabel_ = nullptr;
};

}  // namespace penumbra::ui
