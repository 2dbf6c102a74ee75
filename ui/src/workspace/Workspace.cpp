#include "workspace/Workspace.h"

#include "workspace/MainWindow.h"

#include <QMainWindow>

#include <QAbstractButton>
#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPainter>
#include <QScreen>
#include <QSettings>
#include <QShowEvent>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QToolBar>
#include <QUndoStack>
#include <QVBoxLayout>

#include <utility>

#include <GeographicLib/Config.h>
#include <OpenImageIO/oiioversion.h>
#include <proj.h>
#include <vtkVersionMacros.h>

#include "dialogs/AttributeDialog.h"
#include "dialogs/ImportWizard.h"
#include "docks/DockWheelGuard.h"
#include "docks/Docks.h"
#include "docks/HorizonsDock.h"
#include "docks/LineDock.h"
#include "docks/SectionDisplayDock.h"
#include "docks/SliceDock.h"
#include "docks/TransferFunctionDock.h"
#include "models/AxisTicks.h"
#include "models/ProjectController.h"
#include "penumbra/core/Error.h"
#include "penumbra/scene/ImageFiles.h"
#include "penumbra/scene/RenderScene.h"
#include "penumbra/ui/ProjectBridge.h"
#include "views/View3D.h"
#include "workspace/RenderService.h"

namespace penumbra::ui {
namespace {

bool isSegy(const QString& path) {
    const QString suffix = QFileInfo(path).suffix().toLower();
    return suffix == QLatin1String("sgy") || suffix == QLatin1String("segy");
}

std::vector<uint8_t> rgbaOf(const QImage& image) {
    const QImage rgba = image.convertToFormat(QImage::Format_RGBA8888);
    std::vector<uint8_t> out(static_cast<std::size_t>(rgba.width()) * rgba.height() * 4);
    for (int y = 0; y < rgba.height(); ++y)
        std::memcpy(out.data() + static_cast<std::size_t>(y) * rgba.width() * 4,
                    rgba.constScanLine(y), static_cast<std::size_t>(rgba.width()) * 4);
    return out;
}

}  // namespace

Workspace::Workspace(QMainWindow& host, render::Backend backend,
                     const render::DeviceBackend& device)
    : QObject(&host), host_(host), backend_(backend) {
    host_.setDockNestingEnabled(true);
    host_.setAcceptDrops(true);
    host_.installEventFilter(this);
    undo_ = new QUndoStack(this);
    controller_ = new ProjectController(*this, this);
    std::string chosen;
    service_ = std::make_unique<RenderService>(render::createRenderer(backend_, &chosen, 0, device),
                                               chosen);
    cursorLabel_ = new QLabel(&host_);
    cursorLabel_->setObjectName(QStringLiteral("cursorReadout"));
    frameLabel_ = new QLabel(&host_);
    frameLabel_->setObjectName(QStringLiteral("frameTime"));
    host_.statusBar()->addWidget(cursorLabel_, 1);
    host_.statusBar()->addPermanentWidget(frameLabel_);
    createActions();
    createDocks();
    new DockWheelGuard(&host_);
    const int minutes =
        std::max(1, QSettings().value(QStringLiteral("autosaveMinutes"), 5).toInt());
    controller_->setAutosaveInterval(std::chrono::minutes(minutes));
    // The controller decides when an autosave is due; the timer only gives it the chance.
    autosave_.setInterval(10 * 1000);
    connect(&autosave_, &QTimer::timeout, controller_, &ProjectController::tick);
    autosave_.start();
    connect(controller_, &ProjectController::projectChanged, this, &Workspace::updateTitle);
    connect(controller_, &ProjectController::fileUsed, this, &Workspace::rememberRecent);
    connect(undo_, &QUndoStack::indexChanged, this, &Workspace::updateTitle);
}

Workspace::~Workspace() {
    autosave_.stop();
    host_.removeEventFilter(this);
    disconnect(undo_, nullptr, this,
               nullptr);  // its destruction clears the stack: no title updates
    // The views let go of the session and the render service stops before either goes.
    handViewsTo(nullptr);
    service_->cancelAndWait();
    // Everything it added to the host goes with it: docks, the 3D view, menus, the toolbar and
    // the status bar's labels (uninstall).
    for (SessionDock* dock : docks_) {
        host_.removeDockWidget(dock);
        delete dock;
    }
    if (host_.centralWidget() == view3D_) host_.takeCentralWidget();
    delete view3D_;
    if (view3dDock_) host_.removeDockWidget(view3dDock_);
    delete view3dDock_;
    for (QMenu* menu : menus_) delete menu;
    host_.removeToolBar(toolBar_);
    delete toolBar_;
    delete cursorLabel_;
    delete frameLabel_;
    delete shortcutsDialog_;
}

bool Workspace::eventFilter(QObject* watched, QEvent* event) {
    if (watched != &host_) return QObject::eventFilter(watched, event);
    switch (event->type()) {
        case QEvent::Show:
            showEvent(static_cast<QShowEvent*>(event));
            break;
        case QEvent::Resize:
            if (waitingForSize_ && windowAtItsSize()) {
                waitingForSize_ = false;
                // After the window's own layout has taken the new size.
                QTimer::singleShot(0, this, [this] {
                    if (host_.isVisible()) applyPendingDockState();
                });
            }
            break;
        case QEvent::Close:
            closeEvent(static_cast<QCloseEvent*>(event));
            return !event->isAccepted();  // an ignored close stays ignored
        case QEvent::DragEnter:
            dragEnterEvent(static_cast<QDragEnterEvent*>(event));
            return event->isAccepted();
        case QEvent::Drop:
            dropEvent(static_cast<QDropEvent*>(event));
            return event->isAccepted();
        default:
            break;
    }
    return QObject::eventFilter(watched, event);
}

void Workspace::createActions() {
    // Each action is made once, kept by member, and shared by the menus and the toolbar.
    auto make = [this](const QString& name, const QString& text, const QKeySequence& shortcut,
                       auto&& slot) {
        auto* a = new QAction(text, this);
        a->setObjectName(name);
        if (!shortcut.isEmpty()) a->setShortcut(shortcut);
        connect(a, &QAction::triggered, this, slot);
        return a;
    };
    Actions& a = actions_;
    a.newProject = make(QStringLiteral("new-project"), tr("&New Project from SEG-Y…"),
                        QKeySequence::New, [this] {
                            const QString segy = QFileDialog::getOpenFileName(
                                &host_, tr("SEG-Y File for the New Project"), QString(),
                                tr("SEG-Y (*.sgy *.segy *.SGY *.SEGY);;All files (*)"));
                            // Where the project goes is asked on the wizard's last page, once the
                            // import is set up, in the projects folder (the SEG-Y's own folder may
                            // be read-only).
                            if (!segy.isEmpty()) newProjectFromSegy(segy);
                        });
    a.openProject =
        make(QStringLiteral("open-project"), tr("&Open Project…"), QKeySequence::Open, [this] {
            const QString manifest = QFileDialog::getOpenFileName(
                &host_, tr("Open Project"), QString(), tr("Penumbra projects (*.penumbra)"));
            if (!manifest.isEmpty()) openProject(manifest);
        });
    a.openDataset = make(
        QStringLiteral("open"), tr("Open &Dataset…"), QKeySequence(tr("Ctrl+Shift+O")), [this] {
            const QString folder =
                QFileDialog::getExistingDirectory(&host_, tr("Open Dataset Folder"));
            if (!folder.isEmpty()) openPath(folder);
        });
    a.save = make(QStringLiteral("save"), tr("&Save Project"), QKeySequence::Save,
                  [this] { saveProject(); });
    a.saveAs =
        make(QStringLiteral("save-as"), tr("Save Project &As…"), QKeySequence::SaveAs, [this] {
            const QString manifest = QFileDialog::getSaveFileName(
                &host_, tr("Save Project As"), QString(), tr("Penumbra projects (*.penumbra)"));
            if (!manifest.isEmpty()) saveProjectAs(manifest);
        });
    a.importSegy = make(QStringLiteral("import"), tr("&Import SEG-Y as Dataset…"),
                        QKeySequence(tr("Ctrl+I")), [this] { importSegy(); });
    const std::pair<const char*, QString> views[] = {{"3d", tr("3D View…")},
                                                     {"inline", tr("Inline…")},
                                                     {"crossline", tr("Crossline…")},
                                                     {"time", tr("Time Slice…")},
                                                     {"basemap", tr("Base Map…")}};
    for (const auto& [view, text] : views) {
        QAction* exportAction =
            make(QStringLiteral("export-%1").arg(QLatin1String(view)), text,
                 view == std::string("3d") ? QKeySequence(tr("Ctrl+E")) : QKeySequence(),
                 [this, v = QString::fromLatin1(view)] { exportDialog(v); });
        a.exportViews.push_back(exportAction);
        if (view == std::string("3d")) {
            // On the toolbar it stands alone: it says that it exports, and what.
            exportAction->setIconText(tr("Export 3D Image…"));
            exportAction->setToolTip(tr("Export the 3D view as an image (PNG, TIFF or EXR)"));
            a.export3d = exportAction;
        }
    }
    a.autosaveInterval = make(
        QStringLiteral("autosave-interval"), tr("Autosave &Interval…"), QKeySequence(), [this] {
            bool ok = false;
            const int minutes = QInputDialog::getInt(
                &host_, tr("Autosave"),
                tr("Write a recovery file of unsaved work every (minutes):"),
                static_cast<int>(std::chrono::duration_cast<std::chrono::minutes>(
                                     controller_->autosaveInterval())
                                     .count()),
                1, 120, 1, &ok);
            if (!ok) return;
            QSettings().setValue(QStringLiteral("autosaveMinutes"), minutes);
            controller_->setAutosaveInterval(std::chrono::minutes(minutes));
        });
    a.quit =
        make(QStringLiteral("quit"), tr("&Quit"), QKeySequence::Quit, [this] { host_.close(); });
    // The menu says what Undo and Redo would do ("Undo Paint 412 picks"); the toolbar's labels
    // stay "Undo" and "Redo" (an explicit icon text) so that no button moves as the text
    // changes, and their tooltips say it instead.
    a.undo = undo_->createUndoAction(&host_, tr("&Undo"));
    a.undo->setShortcut(QKeySequence::Undo);
    a.undo->setObjectName(QStringLiteral("undo"));
    a.undo->setIconText(tr("Undo"));
    a.redo = undo_->createRedoAction(&host_, tr("&Redo"));
    a.redo->setShortcut(QKeySequence::Redo);
    a.redo->setObjectName(QStringLiteral("redo"));
    a.redo->setIconText(tr("Redo"));
    auto describe = [](QAction* action) {
        const QString tip =
            QStringLiteral("%1 (%2)").arg(action->text().remove(QLatin1Char('&')),
                                          action->shortcut().toString(QKeySequence::NativeText));
        if (action->toolTip() != tip) action->setToolTip(tip);  // emits changed() once more
    };
    for (QAction* action : {a.undo, a.redo}) {
        connect(action, &QAction::changed, this, [action, describe] { describe(action); });
        describe(action);
    }
    a.directionalOcclusion =
        make(QStringLiteral("directional-occlusion"), tr("&Directional Occlusion"),
             QKeySequence(tr("Ctrl+D")), [this](bool on) {
                 if (!paramsDock_) return;
                 paramsDock_->shading()->setCurrentIndex(on ? 0 : 1);
             });
    a.directionalOcclusion->setCheckable(true);
    a.directionalOcclusion->setChecked(true);
    a.resetCamera = make(
        QStringLiteral("reset-camera"), tr("Reset &Camera"), QKeySequence(tr("Ctrl+0")), [this] {
            if (session_) session_->setCamera(framingCamera(session_->volumeView(), 120.0f, 40.0f));
        });
    // View presets (world: crosslines along +X, inlines along −Z, samples down): face-on to the
    // inlines (crosslines to the right), face-on to the crosslines (inlines to the right), and
    // from above with inlines upward, like the base map of a survey whose inlines run north.
    auto preset = [this](float azimuth, float elevation) {
        if (session_)
            session_->setCamera(framingCamera(session_->volumeView(), azimuth, elevation));
    };
    a.viewInline = make(QStringLiteral("view-inline"), tr("View &Inline Face-On"),
                        QKeySequence(tr("Ctrl+1")), [preset] { preset(0.0f, 0.0f); });
    a.viewCrossline = make(QStringLiteral("view-crossline"), tr("View C&rossline Face-On"),
                           QKeySequence(tr("Ctrl+2")), [preset] { preset(90.0f, 0.0f); });
    a.viewTop = make(QStringLiteral("view-top"), tr("View from &Top"), QKeySequence(tr("Ctrl+3")),
                     [preset] { preset(0.0f, 89.0f); });
    a.newHorizon = make(QStringLiteral("new-horizon"), tr("&New Horizon"),
                        QKeySequence(tr("Ctrl+Shift+N")), [this] {
                            if (horizonsDock_) horizonsDock_->newHorizon();
                        });
    a.pickMode = make(QStringLiteral("pick-mode"), tr("&Pick Seeds"), QKeySequence(tr("Ctrl+K")),
                      [this](bool on) {
                          if (horizonsDock_) horizonsDock_->setPicking(on);
                      });
    a.pickMode->setCheckable(true);
    a.pickMode->setToolTip(
        tr("Pick seeds of the active horizon on the inline and crossline views"));
    a.track =
        make(QStringLiteral("track"), tr("&Track Horizon"), QKeySequence(tr("Ctrl+T")), [this] {
            if (horizonsDock_) horizonsDock_->track();
        });
    a.fillHoles = make(QStringLiteral("fill-holes"), tr("&Fill Holes"), QKeySequence(), [this] {
        if (horizonsDock_) horizonsDock_->fillHoles();
    });
    a.keyboardShortcuts =
        make(QStringLiteral("keyboard-shortcuts"), tr("&Keyboard and Mouse Shortcuts"),
             QKeySequence(QKeySequence::HelpContents), [this] { showKeyboardShortcuts(); });
    a.computeAttribute = make(QStringLiteral("compute-attribute"), tr("Compute &Attribute…"),
                              QKeySequence(), [this] { computeAttribute(); });
    a.about = make(QStringLiteral("about"), tr("&About Penumbra"), QKeySequence(),
                   [this] { showAbout(); });

    QMenu* file = host_.menuBar()->addMenu(tr("&File"));
    menus_.push_back(file);
    file->addActions({a.newProject, a.openProject, a.openDataset});
    recentMenu_ = file->addMenu(tr("Open &Recent"));
    file->addActions({a.save, a.saveAs});
    file->addSeparator();
    file->addAction(a.importSegy);
    file->addSeparator();
    QMenu* exportMenu = file->addMenu(tr("&Export Image"));
    for (QAction* exportAction : a.exportViews) exportMenu->addAction(exportAction);
    file->addSeparator();
    file->addAction(a.autosaveInterval);
    file->addSeparator();
    file->addAction(a.quit);
    QMenu* edit = host_.menuBar()->addMenu(tr("&Edit"));
    menus_.push_back(edit);
    edit->addActions({a.undo, a.redo});
    viewMenu_ = host_.menuBar()->addMenu(tr("&View"));
    menus_.push_back(viewMenu_);
    viewMenu_->addActions(
        {a.directionalOcclusion, a.resetCamera, a.viewInline, a.viewCrossline, a.viewTop});
    viewMenu_->addSeparator();
    QMenu* horizons = host_.menuBar()->addMenu(tr("&Horizons"));
    menus_.push_back(horizons);
    horizons->addActions({a.newHorizon, a.pickMode, a.track, a.fillHoles});
    QMenu* analysis = host_.menuBar()->addMenu(tr("&Analysis"));
    menus_.push_back(analysis);
    analysis->addAction(a.computeAttribute);
    QMenu* help = host_.menuBar()->addMenu(tr("&Help"));
    menus_.push_back(help);
    help->addActions({a.keyboardShortcuts, a.about});

    toolBar_ = host_.addToolBar(tr("Main"));
    toolBar_->setObjectName(QStringLiteral("mainToolBar"));
    toolBar_->addActions({a.openProject, a.save, a.undo, a.redo, a.directionalOcclusion,
                          a.resetCamera, a.pickMode, a.track, a.export3d});
    viewMenu_->addAction(toolBar_->toggleViewAction());
    updateRecentMenu();
}

SliceDock* Workspace::sliceDock(SliceAxis axis) const {
    return sliceDocks_[static_cast<int>(axis)];
}

void Workspace::createDocks() {
    // Made once for the window's lifetime; each survey's session is handed to them
    // (openSession), so that their places, their View-menu actions and the layout stay.
    view3D_ = new View3D(service_.get(), &host_);
    view3D_->setObjectName(QStringLiteral("view3D"));
    // The 3D view is the host's centre, unless the host has one of its own: then it is a dock.
    if (host_.centralWidget()) {
        view3dDock_ = new QDockWidget(tr("3D view"), &host_);
        view3dDock_->setObjectName(QStringLiteral("view3dDock"));
        view3dDock_->setWidget(view3D_);
        host_.addDockWidget(Qt::RightDockWidgetArea, view3dDock_);
    } else {
        host_.setCentralWidget(view3D_);
    }
    sliceDocks_[0] = new SliceDock(SliceAxis::Inline, undo_, &host_);
    sliceDocks_[1] = new SliceDock(SliceAxis::Crossline, undo_, &host_);
    sliceDocks_[2] = new SliceDock(SliceAxis::Time, undo_, &host_);
    tfDock_ = new TransferFunctionDock(undo_, &host_);
    paramsDock_ = new RenderParamsDock(undo_, &host_);
    baseMapDock_ = new BaseMapDock(undo_, &host_);
    lineDock_ = new LineDock(undo_, &host_);
    infoDock_ = new SurveyInfoDock(&host_);
    horizonsDock_ = new HorizonsDock(undo_, actions_.pickMode, &host_);
    sectionDock_ = new SectionDisplayDock(&host_);
    // Every dock, once, with its default place: beside the previous one of its area (the slice
    // views side by side along the bottom), or tabbed with the dock named. The View menu, the
    // session hand-over and the layout checks all go through this list (docks()).
    struct Place {
        SessionDock* dock;
        Qt::DockWidgetArea area;
        SessionDock* tabbedWith = nullptr;
    };
    const Place places[] = {
        {sliceDocks_[0], Qt::BottomDockWidgetArea},
        {sliceDocks_[1], Qt::BottomDockWidgetArea},
        {sliceDocks_[2], Qt::BottomDockWidgetArea},
        {lineDock_, Qt::BottomDockWidgetArea, sliceDocks_[2]},
        {tfDock_, Qt::RightDockWidgetArea},
        {paramsDock_, Qt::RightDockWidgetArea},
        {horizonsDock_, Qt::RightDockWidgetArea, paramsDock_},
        {sectionDock_, Qt::RightDockWidgetArea, horizonsDock_},
        {baseMapDock_, Qt::LeftDockWidgetArea},
        {infoDock_, Qt::LeftDockWidgetArea},
    };
    SessionDock* previousBottom = nullptr;
    for (const Place& p : places) {
        docks_.push_back(p.dock);
        if (p.tabbedWith) {
            host_.addDockWidget(p.area, p.dock);
            host_.tabifyDockWidget(p.tabbedWith, p.dock);
        } else if (p.area == Qt::BottomDockWidgetArea && previousBottom) {
            host_.splitDockWidget(previousBottom, p.dock, Qt::Horizontal);
        } else {
            host_.addDockWidget(p.area, p.dock);
        }
        if (p.area == Qt::BottomDockWidgetArea) previousBottom = p.dock;
    }
    paramsDock_->raise();
    // Hidden until there is a line to show (Draw Line and New show it; View ▸ Arbitrary line):
    // its tab would take a tab bar's height from the 3D view on a laptop screen.
    lineDock_->hide();
    // The dock toggles go above the toolbar's, after the view actions.
    QAction* toolbarToggle = toolBar_->toggleViewAction();
    for (QDockWidget* dock : docks())
        viewMenu_->insertAction(toolbarToggle, dock->toggleViewAction());
    auto showMessage = [this](const QString& text) { host_.statusBar()->showMessage(text, 6000); };
    connect(horizonsDock_, &HorizonsDock::message, this, showMessage);
    connect(lineDock_, &LineDock::message, this, showMessage);
    connect(baseMapDock_, &BaseMapDock::message, this, showMessage);
    connect(baseMapDock_, &BaseMapDock::lineAdded, this, [this] {
        lineDock_->show();
        lineDock_->raise();
    });
    connect(
        view3D_, &View3D::frameShown, this,
        [this](render::Quality quality, double ms, const QString& backend) {
            // Which renderer, and which image path: device frames through GL, or a host copy.
            frameLabel_->setText(
                tr("%1 frame %2 ms (%3, %4)")
                    .arg(quality == render::Quality::Interactive ? tr("interactive") : tr("final"))
                    .arg(ms, 0, 'f', 0)
                    .arg(backend,
                         view3D_->usesDeviceFrames() ? tr("device frames") : tr("host copy")));
            frameLabel_->setToolTip(view3D_->pathDescription());
            paramsDock_->showFrameTime(quality, ms, backend, view3D_->frameStats().step);
        });
    connect(view3D_, &View3D::renderFailed, this, [this](const QString& message) {
        frameLabel_->setText(tr("3D view: render failed"));
        host_.statusBar()->showMessage(tr("The 3D view cannot render: %1").arg(message), 15000);
    });
    // The layout docks fall back to when a saved one cannot be restored.
    defaultDockState_ = host_.saveState();
    QSettings settings;
    host_.restoreGeometry(settings.value(QStringLiteral("mainWindow/geometry")).toByteArray());
    // The dock layout waits for the window to be shown (a project's layout replaces this one).
    pendingDockState_ = settings.value(QStringLiteral("mainWindow/state")).toByteArray();
}

void Workspace::showEvent(QShowEvent*) {
    // Once the window is mapped and has its size: QMainWindow::restoreState on a hidden window
    // that is to be maximised keeps a copy of the layout to apply later, and a second restore
    // before the window is shown frees the items that copy points to (Qt 6.4 then crashes in
    // the first layout). So a layout is restored once, and only on a visible window.
    if (pendingDockState_)
        QTimer::singleShot(0, this, [this] {
            if (!host_.isVisible()) return;
            if (windowAtItsSize()) return applyPendingDockState();
            // Under a window manager a window to be maximised is mapped at its normal size and
            // maximised a moment later: a layout restored before that is stretched to the new
            // size, and the docks' saved sizes are lost. It waits for the size (the Resize case
            // of eventFilter), or a second where the size never comes.
            waitingForSize_ = true;
            QTimer::singleShot(1000, this, [this] {
                if (!std::exchange(waitingForSize_, false)) return;
                if (host_.isVisible()) applyPendingDockState();
            });
        });
}

bool Workspace::windowAtItsSize() const {
    const Qt::WindowStates state = host_.windowState();
    const QScreen* screen = host_.screen();
    if (!screen || !(state & (Qt::WindowMaximized | Qt::WindowFullScreen))) return true;
    const QSize target = state & Qt::WindowFullScreen ? screen->geometry().size()
                                                      : screen->availableGeometry().size();
    return host_.frameGeometry().size() == target;
}

void Workspace::applyPendingDockState() {
    if (!pendingDockState_) return;
    const QByteArray state = *std::exchange(pendingDockState_, std::nullopt);
    if (state.isEmpty()) {
        // No saved layout: the first-run sizes (QMainWindow::resizeDocks needs a laid-out window).
        applyDefaultDockSizes();
        return;
    }
    // A layout that does not restore, or that leaves the 3D view too small to use (saved on a far
    // larger screen), is dropped for the default one.
    const QSize minimum3d(240, 180);
    const bool restored = host_.restoreState(state);
    const QSize central = view3D_->size();
    if (restored && central.width() >= minimum3d.width() && central.height() >= minimum3d.height())
        return;
    host_.restoreState(defaultDockState_);
    applyDefaultDockSizes();
    host_.statusBar()->showMessage(
        restored ? tr("The saved dock layout leaves the 3D view %1 × %2 pixels in this window: "
                      "using the default layout")
                       .arg(central.width())
                       .arg(central.height())
                 : tr("The saved dock layout could not be read: using the default layout"),
        10000);
}

std::vector<QDockWidget*> Workspace::docks() const {
    return {docks_.begin(), docks_.end()};
}

void Workspace::handViewsTo(SurveySession* session) {
    view3D_->setSession(session);
    for (SessionDock* dock : docks_) dock->setSession(session);
}

void Workspace::openSession(std::unique_ptr<SurveySession> session) {
    // Nothing may still point into the old session when it goes: the views let go of it first,
    // and no frame may still read its volume.
    handViewsTo(nullptr);
    undo_->clear();
    service_->cancelAndWait();
    service_->releaseVolumeCopies();
    session_ = std::move(session);
    const Survey& s = session_->survey();
    emit titleChanged(QStringLiteral("%1 — Penumbra").arg(QString::fromStdString(s.name)), false);
    handViewsTo(session_.get());
    for (SliceDock* dock : sliceDocks_) {
        auto showMessage = [this](const QString& text) {
            host_.statusBar()->showMessage(text, 6000);
        };
        connect(dock->view(), &SliceView::message, this, showMessage);
    }
    actions_.pickMode->setChecked(false);
    connect(session_.get(), &SurveySession::pickingEnabledChanged, actions_.pickMode,
            &QAction::setChecked);
    connect(session_.get(), &SurveySession::cursorChanged, this, [this] {
        const auto& cursor = session_->cursor();
        cursorLabel_->setText(cursor ? readoutLine(*session_, *cursor) : QString());
    });
    connect(session_.get(), &SurveySession::renderParamsChanged, this, [this] {
        actions_.directionalOcclusion->setChecked(session_->renderParams().shading ==
                                                  render::Shading::DirectionalOcclusion);
    });
    // Display changes are edits too (ProjectScene.h, interpretationDiffers): the title marks them.
    // (Render parameter edits go through the undo stack, whose index change already updates it.)
    connect(session_.get(), &SurveySession::sectionDisplayChanged, this, &Workspace::updateTitle);
    host_.statusBar()->showMessage(
        tr("%1: IL %2–%3, XL %4–%5, %6 samples (%7); renderer %8")
            .arg(QString::fromStdString(s.name))
            .arg(s.inlines.first)
            .arg(s.inlines.last)
            .arg(s.crosslines.first)
            .arg(s.crosslines.last)
            .arg(session_->shape().samples)
            .arg(QString::fromLatin1(toString(session_->voxelType())) +
                 (session_->streamed() ? tr(", streamed from its store") : QString()))
            .arg(QString::fromStdString(service_->backendDescription())),
        8000);
}

void Workspace::applyDefaultDockSizes() {
    // The slice views a third of the height (the dock layout would otherwise leave them their
    // minimum and give the rest to the 3D view), the transfer-function curve half of the
    // right-hand column, the base map half of the left-hand one.
    const int h = host_.height();
    host_.resizeDocks({sliceDocks_[0]}, {h / 3}, Qt::Vertical);
    host_.resizeDocks({tfDock_, paramsDock_}, {h / 3, h / 3}, Qt::Vertical);
    host_.resizeDocks({baseMapDock_, infoDock_}, {h / 3, h / 3}, Qt::Vertical);
}

bool Workspace::openPath(const QString& path) {
    if (QFileInfo(path).suffix() == QLatin1String("penumbra")) return openProject(path);
    return controller_->openDataset(path.toStdString());
}

void Workspace::importSegy(const QString& path) {
    ImportWizard wizard(&host_, path);
    if (wizard.exec() == QDialog::Accepted && wizard.imported())
        openPath(QString::fromStdString(wizard.imported()->string()));
}

void Workspace::computeAttribute() {
    if (!session_) return;
    const Dataset& dataset = session_->dataset();
    AttributeDialog dialog(dataset.folder.empty() ? dataset.volumePath : dataset.folder, &host_);
    if (dialog.exec() != QDialog::Accepted || !dialog.written()) return;
    const QString written = QString::fromStdString(dialog.written()->string());
    if (ask(Prompt::OpenComputed,
            tr("Computed %1 into %2. Open it now?").arg(dialog.kindBox()->currentText(), written),
            QMessageBox::Open | QMessageBox::Close, QMessageBox::Open) == QMessageBox::Open &&
        maybeSave())
        openPath(written);
}

// --- Projects ------------------------------------------------------------------------------------

QMessageBox::StandardButton Workspace::ask(Prompt prompt, const QString& text,
                                           QMessageBox::StandardButtons buttons,
                                           QMessageBox::StandardButton fallback) {
    if (prompt_) return prompt_(prompt, text);
    QMessageBox box(prompt == Prompt::Warnings ? QMessageBox::Warning : QMessageBox::Question,
                    tr("Penumbra"), text, buttons, &host_);
    box.setDefaultButton(fallback);
    if (prompt == Prompt::LockedElsewhere)
        box.button(QMessageBox::Open)->setText(tr("Open Read-Only"));
    if (prompt == Prompt::Recover) {
        box.button(QMessageBox::Yes)->setText(tr("Recover"));
        box.button(QMessageBox::Ignore)->setText(tr("Keep for Later"));
    }
    return static_cast<QMessageBox::StandardButton>(box.exec());
}

void Workspace::showError(const QString& title, const QString& text) {
    if (prompt_) {
        prompt_(Prompt::Error, title + QStringLiteral(": ") + text);
        return;
    }
    QMessageBox::warning(&host_, title, text);
}

std::filesystem::path Workspace::untitledRecoveryManifest() {
    return ProjectController::untitledRecoveryManifest();
}

bool Workspace::isProjectModified() const {
    return controller_->modified();
}

QString Workspace::projectPath() const {
    return QString::fromStdString(controller_->manifest().string());
}

bool Workspace::isReadOnly() const {
    return controller_->readOnly();
}

void Workspace::updateTitle() {
    if (!session_) return;
    const std::filesystem::path& manifest = controller_->manifest();
    const QString name = manifest.empty() ? QString::fromStdString(session_->survey().name)
                                          : QString::fromStdString(manifest.stem().string());
    emit titleChanged(QStringLiteral("%1[*]%2 — Penumbra")
                          .arg(name, controller_->readOnly() ? tr(" (read-only)") : QString()),
                      isProjectModified());
    actions_.save->setEnabled(!controller_->readOnly());
}

bool Workspace::openProject(const QString& path) {
    return controller_->openProject(path.toStdString());
}

bool Workspace::offerUntitledRecovery() {
    return controller_->offerUntitledRecovery();
}

bool Workspace::newProjectFromSegy(const QString& segy, const QString& manifestPath,
                                   bool interactive) {
    if (!maybeSave()) return false;
    ImportWizard wizard(&host_, segy, ImportWizard::Purpose::NewProject);
    if (!manifestPath.isEmpty()) wizard.projectEdit()->setText(manifestPath);
    const bool imported = interactive
                              ? wizard.exec() == QDialog::Accepted && wizard.imported().has_value()
                              : wizard.runImport();
    if (!imported || !wizard.imported()) return false;
    const std::filesystem::path manifest =
        std::filesystem::absolute(wizard.projectManifest().toStdString());
    std::unique_ptr<SurveySession> session;
    try {
        session = std::make_unique<SurveySession>(
            openDataset(*wizard.imported(), controller_->storeAccess()));
    } catch (const Error& e) {
        showError(tr("Cannot open"), QString::fromStdString(e.what()));
        return false;
    }
    return controller_->startNewProject(std::move(session), manifest, segy.toStdString());
}

bool Workspace::saveProjectAs(const QString& manifestPath) {
    return controller_->saveAs(manifestPath.toStdString());
}

bool Workspace::saveProject() {
    return controller_->save();
}

void Workspace::autosaveNow() {
    controller_->autosaveNow();
}

bool Workspace::maybeSave() {
    return controller_->maybeSave();
}

// --- What the project controller asks of the window (ProjectWorkspace) ---------------------------

SurveySession* Workspace::session() const {
    return session_.get();
}

QByteArray Workspace::layoutGeometry() const {
    return host_.saveGeometry();
}

QByteArray Workspace::layoutState() const {
    // A layout not restored yet (the window not shown since) is still the one to keep.
    if (pendingDockState_ && !pendingDockState_->isEmpty()) return *pendingDockState_;
    return host_.saveState();
}

void Workspace::restoreLayout(const QByteArray& geometry, const QByteArray& state) {
    if (!geometry.isEmpty() && !host_.restoreGeometry(geometry))
        host_.statusBar()->showMessage(tr("The project's saved window size could not be read"),
                                       8000);
    if (state.isEmpty()) return;  // a project saved without a layout keeps the current one
    pendingDockState_ = state;
    if (host_.isVisible()) applyPendingDockState();
}

ProjectAnswer Workspace::ask(ProjectPrompt prompt, const QString& text,
                             const std::vector<ProjectAnswer>& answers) {
    static const std::pair<ProjectAnswer, QMessageBox::StandardButton> kButtons[] = {
        {ProjectAnswer::Yes, QMessageBox::Yes},
        {ProjectAnswer::No, QMessageBox::No},
        {ProjectAnswer::Cancel, QMessageBox::Cancel},
        {ProjectAnswer::Save, QMessageBox::Save},
        {ProjectAnswer::Discard, QMessageBox::Discard},
        {ProjectAnswer::Open, QMessageBox::Open},
        {ProjectAnswer::Ok, QMessageBox::Ok},
        {ProjectAnswer::Later, QMessageBox::Ignore}};
    auto buttonOf = [](ProjectAnswer a) {
        for (const auto& [answer, button] : kButtons)
            if (answer == a) return button;
        return QMessageBox::Cancel;
    };
    QMessageBox::StandardButtons buttons;
    for (ProjectAnswer a : answers) buttons |= buttonOf(a);
    const Prompt windowPrompt = static_cast<Prompt>(static_cast<int>(prompt));
    const QMessageBox::StandardButton answer =
        ask(windowPrompt, text, buttons, buttonOf(answers.front()));
    for (const auto& [a, button] : kButtons)
        if (button == answer) return a;
    return ProjectAnswer::Cancel;
}

QString Workspace::locateVolume(const QString& missing) {
    return locate_ ? locate_(missing)
                   : QFileDialog::getOpenFileName(
                         &host_, tr("Locate %1").arg(QFileInfo(missing).fileName()), QString(),
                         tr("Penumbra volumes (*.pvol)"));
}

QString Workspace::chooseProjectFile() {
    return QFileDialog::getSaveFileName(&host_, tr("Save Project As"), QString(),
                                        tr("Penumbra projects (*.penumbra)"));
}

void Workspace::showStatus(const QString& text, int milliseconds) {
    host_.statusBar()->showMessage(text, milliseconds);
}

QStringList Workspace::recentFiles() const {
    return QSettings().value(QStringLiteral("recentFiles")).toStringList();
}

void Workspace::rememberRecent(const QString& path) {
    QStringList recent = recentFiles();
    recent.removeAll(path);
    recent.prepend(path);
    while (recent.size() > 10) recent.removeLast();
    QSettings().setValue(QStringLiteral("recentFiles"), recent);
    updateRecentMenu();
}

void Workspace::updateRecentMenu() {
    recentMenu_->clear();
    const QStringList recent = recentFiles();
    for (const QString& path : recent)
        recentMenu_->addAction(path, this, [this, path] { openPath(path); });
    recentMenu_->setEnabled(!recent.isEmpty());
}

QString Workspace::exportTitle(const QString& view) const {
    if (!session_) return {};
    const Survey& s = session_->survey();
    const QString survey = QString::fromStdString(s.name);
    const AxisValues il = axisValues(s, SliceAxis::Inline),
                     xl = axisValues(s, SliceAxis::Crossline);
    if (view == QLatin1String("inline"))
        return tr("%1: inline %2").arg(survey).arg(il.numberAt(session_->index(SliceAxis::Inline)));
    if (view == QLatin1String("crossline"))
        return tr("%1: crossline %2")
            .arg(survey)
            .arg(xl.numberAt(session_->index(SliceAxis::Crossline)));
    if (view == QLatin1String("time"))
        return tr("%1: %2 slice at %3 %4")
            .arg(survey, s.z.domain == ZDomain::Time ? tr("time") : tr("depth"))
            .arg(s.z.valueAt(session_->index(SliceAxis::Time)), 0, 'g', 8)
            .arg(QString::fromLatin1(toString(s.z.unit)));
    if (view == QLatin1String("basemap")) return tr("%1: base map").arg(survey);
    return survey;
}

bool Workspace::exportView(const QString& view, const QString& path, int width, int height,
                           const std::optional<QString>& title) {
    if (!session_) return false;
    try {
        if (view == QLatin1String("3d")) {
            render::Scene scene = session_->scene();
            scene.params.quality = render::Quality::Final;
            const int w = width > 0 ? width : view3D_->width(),
                      h = height > 0 ? height : view3D_->height();
            scene.camera.fitClipPlanes(glm::vec3(0.0f),
                                       0.5f * glm::length(glm::vec3(scene.volume.dims)));
            render::Image image;
            image.resize(w, h);
            service_->renderNow(scene, image);
            if (QFileInfo(path).suffix().toLower() == QLatin1String("exr"))
                writeImageFloat(path.toStdString(), w, h, image.pixels);
            else
                writeImageRgba8(path.toStdString(), w, h, image.toRgba8(scene.params.background));
            return true;
        }
        QWidget* widget = nullptr;
        if (view == QLatin1String("inline")) widget = sliceDocks_[0]->view();
        if (view == QLatin1String("crossline")) widget = sliceDocks_[1]->view();
        if (view == QLatin1String("time")) widget = sliceDocks_[2]->view();
        if (view == QLatin1String("basemap")) widget = baseMapDock_->view();
        if (!widget) return false;
        // The view painted again at the size asked for (its text, lines and section drawn at
        // that resolution, not a screenshot enlarged), the width given and the view's aspect
        // kept, under a band with the title.
        const QSize shown = widget->size();
        const double scale =
            width > 0 ? double(width) / std::max(1, shown.width())
                      : (height > 0 ? double(height) / std::max(1, shown.height()) : 1.0);
        const QSize body(std::max(1, int(std::lround(shown.width() * scale))),
                         std::max(1, int(std::lround(shown.height() * scale))));
        const QString heading = title ? *title : exportTitle(view);
        QFont titleFont = widget->font();
        titleFont.setPointSizeF(titleFont.pointSizeF() * 1.3 * scale);
        titleFont.setBold(true);
        const int band =
            heading.isEmpty() ? 0 : int(std::ceil(QFontMetricsF(titleFont).height() * 1.6));
        QImage image(body.width(), body.height() + band, QImage::Format_ARGB32);
        image.fill(widget->palette().window().color());
        {
            QPainter painter(&image);
            painter.setRenderHint(QPainter::Antialiasing);
            painter.setRenderHint(QPainter::SmoothPixmapTransform);
            if (band > 0) {
                painter.setFont(titleFont);
                painter.setPen(widget->palette().windowText().color());
                painter.drawText(QRect(0, 0, body.width(), band), Qt::AlignCenter, heading);
            }
            painter.translate(0, band);
            painter.scale(scale, scale);
            widget->render(&painter, QPoint(), QRegion(), QWidget::DrawChildren);
        }
        writeImageRgba8(path.toStdString(), image.width(), image.height(), rgbaOf(image));
        return true;
    } catch (const std::exception& e) {
        showError(tr("Cannot export image"), QString::fromLocal8Bit(e.what()));
        return false;
    }
}

void Workspace::exportDialog(const QString& view) {
    if (!session_) return;
    // The 3D view renders at any width and height; a 2D view is painted again at a width, its
    // aspect kept, under a title for a report.
    const bool is3d = view == QLatin1String("3d");
    QDialog dialog(&host_);
    dialog.setObjectName(is3d ? QStringLiteral("export3dDialog")
                              : QStringLiteral("exportSectionDialog"));
    dialog.setWindowTitle(is3d ? tr("Export 3D View") : tr("Export Image"));
    auto* form = new QFormLayout(&dialog);
    auto* w = new QSpinBox(&dialog);
    w->setRange(is3d ? 16 : 64, 16384);
    w->setValue(is3d ? 1920 : 2400);
    form->addRow(tr("Width"), w);
    auto* h = new QSpinBox(&dialog);
    auto* heading = new QLineEdit(exportTitle(view), &dialog);
    if (is3d) {
        h->setRange(16, 16384);
        h->setValue(1080);
        form->addRow(tr("Height"), h);
        heading->hide();
    } else {
        w->setSuffix(tr(" px wide"));
        form->addRow(tr("Title"), heading);
        h->hide();
    }
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
    connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    form->addRow(buttons);
    if (dialog.exec() != QDialog::Accepted) return;
    const QString path =
        QFileDialog::getSaveFileName(&host_, tr("Export Image"), QStringLiteral("%1.png").arg(view),
                                     tr("Images (*.png *.tif *.tiff *.exr)"));
    if (path.isEmpty()) return;
    if (is3d)
        exportView(view, path, w->value(), h->value());
    else
        exportView(view, path, w->value(), 0, heading->text());
}

void Workspace::showKeyboardShortcuts() {
    if (!shortcutsDialog_) {
        auto keys = [](const QKeySequence& k) {
            return k.toString(QKeySequence::NativeText).toHtmlEscaped();
        };
        auto key = [&](int k) { return keys(QKeySequence(k)); };
        QString html = QStringLiteral("<table cellspacing=\"6\">");
        auto section = [&](const QString& title) {
            html += QStringLiteral("<tr><td colspan=\"2\"><b>%1</b></td></tr>").arg(title);
        };
        auto row = [&](const QString& what, const QString& how) {
            html +=
                QStringLiteral("<tr><td>%1</td><td>%2</td></tr>").arg(how, what.toHtmlEscaped());
        };
        // Every action with a shortcut, in menu order, so that the list cannot fall behind.
        section(tr("Menus"));
        // An action in a submenu is named by its path there, as the menus show it ("Export
        // Image ▸ 3D View"), not by its text alone.
        auto plain = [](QString text) { return text.remove(QLatin1Char('&')).remove(u'…'); };
        std::function<void(const QMenu*, const QString&)> list = [&](const QMenu* menu,
                                                                     const QString& path) {
            for (QAction* a : menu->actions()) {
                if (a->menu()) list(a->menu(), path + plain(a->text()) + QStringLiteral(" ▸ "));
                if (!a->shortcut().isEmpty()) row(path + plain(a->text()), keys(a->shortcut()));
            }
        };
        for (QAction* menu : host_.menuBar()->actions())
            if (menu->menu()) list(menu->menu(), QString());
        section(tr("Inline, crossline and time-slice views (click one first)"));
        row(tr("Next / previous slice"),
            key(Qt::Key_Up) + QStringLiteral(" ") + key(Qt::Key_Down) + QStringLiteral(", + −"));
        row(tr("10 slices on / back"),
            key(Qt::Key_PageUp) + QStringLiteral(" ") + key(Qt::Key_PageDown));
        row(tr("First / last slice"), key(Qt::Key_Home) + QStringLiteral(" ") + key(Qt::Key_End));
        row(tr("Zoom about the mouse"), tr("Wheel"));
        row(tr("Pan (when zoomed)"), tr("Left or middle drag"));
        row(tr("Show the whole slice (zoom reset)"), tr("Double-click, or Fit"));
        row(tr("Seed a pick (picking on)"), tr("Click"));
        row(tr("Remove the nearest seed"), tr("Ctrl+click"));
        row(tr("Paint a line of picks"), tr("Drag"));
        section(tr("3D view"));
        row(tr("Orbit"), tr("Left drag"));
        row(tr("Pan"), tr("Right or middle drag, Shift+left drag"));
        row(tr("Zoom"), tr("Wheel"));
        section(tr("Docks"));
        row(tr("Change a combo box or spin box"), tr("Click it, then Wheel or arrow keys"));
        html += QStringLiteral("</table>");
        shortcutsDialog_ = new QDialog(&host_);
        shortcutsDialog_->setObjectName(QStringLiteral("keyboardShortcuts"));
        shortcutsDialog_->setWindowTitle(tr("Keyboard and Mouse Shortcuts"));
        auto* layout = new QVBoxLayout(shortcutsDialog_);
        auto* text = new QLabel(html, shortcutsDialog_);
        text->setTextFormat(Qt::RichText);
        layout->addWidget(text);
        auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, shortcutsDialog_);
        connect(buttons, &QDialogButtonBox::rejected, shortcutsDialog_, &QDialog::close);
        layout->addWidget(buttons);
    }
    shortcutsDialog_->show();  // modeless: it can stay open beside the workspace
    shortcutsDialog_->raise();
}

void Workspace::showAbout() {
    QMessageBox::about(
        &host_, tr("About Penumbra"),
        tr("<h3>Penumbra %1</h3><p>Seismic interpretation with directional-occlusion volume "
           "rendering.</p>"
           "<p>Qt %2<br>VTK %3<br>GLM %4.%5.%6<br>OpenImageIO %7<br>GeographicLib %8<br>PROJ "
           "%9.%10.%11<br>"
           "segyio %12<br>Renderer: %13<br>CUDA: %14</p>")
            .arg(QCoreApplication::applicationVersion(), QString::fromLatin1(qVersion()),
                 QStringLiteral(VTK_VERSION))
            .arg(GLM_VERSION_MAJOR)
            .arg(GLM_VERSION_MINOR)
            .arg(GLM_VERSION_PATCH)
            .arg(QStringLiteral(OIIO_VERSION_STRING), QStringLiteral(GEOGRAPHICLIB_VERSION_STRING))
            .arg(PROJ_VERSION_MAJOR)
            .arg(PROJ_VERSION_MINOR)
            .arg(PROJ_VERSION_PATCH)
            .arg(QStringLiteral(PENUMBRA_SEGYIO_VERSION),
                 QString::fromStdString(service_->backendDescription()),
                 QString::fromStdString(render::cudaVersions())));
}

void Workspace::closeEvent(QCloseEvent* event) {
    if (horizonsDock_ && horizonsDock_->tracking()) horizonsDock_->cancelTracking();
    if (!maybeSave()) {
        event->ignore();
        return;
    }
    QSettings settings;
    settings.setValue(QStringLiteral("mainWindow/geometry"), host_.saveGeometry());
    settings.setValue(QStringLiteral("mainWindow/state"), layoutState());
    autosave_.stop();
    controller_->close();
    event->accept();
}

void Workspace::dragEnterEvent(QDragEnterEvent* event) {
    for (const QUrl& url : event->mimeData()->urls())
        if (url.isLocalFile() &&
            (isSegy(url.toLocalFile()) || QFileInfo(url.toLocalFile()).isDir() ||
             QFileInfo(url.toLocalFile()).suffix() == QLatin1String("penumbra"))) {
            event->acceptProposedAction();
            return;
        }
}

void Workspace::dropEvent(QDropEvent* event) {
    for (const QUrl& url : event->mimeData()->urls()) {
        if (!url.isLocalFile()) continue;
        const QString path = url.toLocalFile();
        event->acceptProposedAction();
        if (isSegy(path))
            importSegy(path);
        else
            openPath(path);
        return;
    }
}

// --- The application's host window -----------------------------------------------------------

MainWindow::MainWindow(render::Backend backend, QWidget* parent)
    : MainWindow(backend, render::cudaDeviceBackend(), parent) {}

MainWindow::MainWindow(render::Backend backend, const render::DeviceBackend& device,
                       QWidget* parent)
    : QMainWindow(parent) {
    setObjectName(QStringLiteral("penumbraMainWindow"));
    setWindowTitle(QStringLiteral("Penumbra"));
    // The first-run size, within the screen (a saved geometry replaces it).
    resize(QSize(1440, 900).boundedTo(screen()->availableGeometry().size()));
    workspace_ = new Workspace(*this, backend, device);
    connect(workspace_, &Workspace::titleChanged, this,
            [this](const QString& title, bool modified) {
                setWindowTitle(title);
                setWindowModified(modified);
            });
}

MainWindow::~MainWindow() {
    delete workspace_;  // before the window's own teardown: it removes what it added
}

}  // namespace penumbra::ui
