#include "penumbra/ui/MainWindow.h"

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
#include <QScreen>
#include <QSettings>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QToolBar>
#include <QUndoStack>

#include <GeographicLib/Config.h>
#include <OpenImageIO/oiioversion.h>
#include <proj.h>
#include <vtkVersionMacros.h>

#include "dialogs/ImportWizard.h"
#include "docks/Docks.h"
#include "docks/HorizonsDock.h"
#include "docks/SliceDock.h"
#include "docks/TransferFunctionEditor.h"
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

MainWindow::MainWindow(render::Backend backend, QWidget* parent)
    : MainWindow(backend, render::cudaDeviceBackend(), parent) {}

MainWindow::MainWindow(render::Backend backend, const render::DeviceBackend& device,
                       QWidget* parent)
    : QMainWindow(parent), backend_(backend) {
    setObjectName(QStringLiteral("penumbraMainWindow"));
    setWindowTitle(QStringLiteral("Penumbra"));
    setDockNestingEnabled(true);
    setAcceptDrops(true);
    // The first-run size, within the screen (a saved geometry replaces it).
    resize(QSize(1440, 900).boundedTo(screen()->availableGeometry().size()));
    undo_ = new QUndoStack(this);
    std::string chosen;
    service_ = std::make_unique<RenderService>(render::createRenderer(backend_, &chosen, 0, device),
                                               chosen);
    cursorLabel_ = new QLabel(this);
    cursorLabel_->setObjectName(QStringLiteral("cursorReadout"));
    frameLabel_ = new QLabel(this);
    frameLabel_->setObjectName(QStringLiteral("frameTime"));
    statusBar()->addWidget(cursorLabel_, 1);
    statusBar()->addPermanentWidget(frameLabel_);
    createActions();
    const int minutes =
        std::max(1, QSettings().value(QStringLiteral("autosaveMinutes"), 5).toInt());
    autosave_.setInterval(minutes * 60 * 1000);
    connect(&autosave_, &QTimer::timeout, this, &MainWindow::autosaveNow);
    connect(undo_, &QUndoStack::indexChanged, this, &MainWindow::updateTitle);
}

MainWindow::~MainWindow() {
    autosave_.stop();
    disconnect(undo_, nullptr, this,
               nullptr);  // its destruction clears the stack: no title updates
    // Views first (they hold the session and the render service), then the renderer, which may
    // still be reading the session's voxels, then (as members) the session.
    delete view3D_;
    view3D_ = nullptr;
    service_.reset();
}

QAction* MainWindow::action(const QString& name) const {
    const auto it = actions_.find(name);
    return it == actions_.end() ? nullptr : it->second;
}

void MainWindow::createActions() {
    auto make = [this](const QString& name, const QString& text, const QKeySequence& shortcut,
                       auto&& slot) {
        auto* a = new QAction(text, this);
        a->setObjectName(name);
        if (!shortcut.isEmpty()) a->setShortcut(shortcut);
        connect(a, &QAction::triggered, this, slot);
        actions_[name] = a;
        return a;
    };
    QMenu* file = menuBar()->addMenu(tr("&File"));
    file->addAction(make(
        QStringLiteral("new-project"), tr("&New Project from SEG-Y…"), QKeySequence::New, [this] {
            const QString segy = QFileDialog::getOpenFileName(
                this, tr("SEG-Y File for the New Project"), QString(),
                tr("SEG-Y (*.sgy *.segy *.SGY *.SEGY);;All files (*)"));
            if (segy.isEmpty()) return;
            const QString manifest = QFileDialog::getSaveFileName(
                this, tr("Save the New Project As"),
                QFileInfo(segy).absolutePath() + QLatin1Char('/') +
                    QFileInfo(segy).completeBaseName() + QStringLiteral(".penumbra"),
                tr("Penumbra projects (*.penumbra)"));
            if (!manifest.isEmpty()) newProjectFromSegy(segy, manifest);
        }));
    file->addAction(
        make(QStringLiteral("open-project"), tr("&Open Project…"), QKeySequence::Open, [this] {
            const QString manifest = QFileDialog::getOpenFileName(
                this, tr("Open Project"), QString(), tr("Penumbra projects (*.penumbra)"));
            if (!manifest.isEmpty()) openProject(manifest);
        }));
    file->addAction(make(QStringLiteral("open"), tr("Open &Dataset…"),
                         QKeySequence(tr("Ctrl+Shift+O")), [this] {
                             const QString folder =
                                 QFileDialog::getExistingDirectory(this, tr("Open Dataset Folder"));
                             if (!folder.isEmpty()) openPath(folder);
                         }));
    recentMenu_ = file->addMenu(tr("Open &Recent"));
    file->addAction(make(QStringLiteral("save"), tr("&Save Project"), QKeySequence::Save,
                         [this] { saveProject(); }));
    file->addAction(
        make(QStringLiteral("save-as"), tr("Save Project &As…"), QKeySequence::SaveAs, [this] {
            const QString manifest = QFileDialog::getSaveFileName(
                this, tr("Save Project As"), QString(), tr("Penumbra projects (*.penumbra)"));
            if (!manifest.isEmpty()) saveProjectAs(manifest);
        }));
    file->addSeparator();
    file->addAction(make(QStringLiteral("import"), tr("&Import SEG-Y as Dataset…"),
                         QKeySequence(tr("Ctrl+I")), [this] { importSegy(); }));
    file->addSeparator();
    QMenu* exportMenu = file->addMenu(tr("&Export Image"));
    const std::pair<const char*, QString> views[] = {{"3d", tr("3D View…")},
                                                     {"inline", tr("Inline…")},
                                                     {"crossline", tr("Crossline…")},
                                                     {"time", tr("Time Slice…")},
                                                     {"basemap", tr("Base Map…")}};
    for (const auto& [view, text] : views) {
        const QString name = QStringLiteral("export-%1").arg(QLatin1String(view));
        exportMenu->addAction(make(
            name, text, view == std::string("3d") ? QKeySequence(tr("Ctrl+E")) : QKeySequence(),
            [this, v = QString::fromLatin1(view)] { exportDialog(v); }));
    }
    file->addSeparator();
    file->addAction(make(
        QStringLiteral("autosave-interval"), tr("Autosave &Interval…"), QKeySequence(), [this] {
            bool ok = false;
            const int minutes = QInputDialog::getInt(
                this, tr("Autosave"), tr("Write a recovery file of unsaved work every (minutes):"),
                autosave_.interval() / 60000, 1, 120, 1, &ok);
            if (!ok) return;
            QSettings().setValue(QStringLiteral("autosaveMinutes"), minutes);
            autosave_.setInterval(minutes * 60000);
        }));
    file->addSeparator();
    file->addAction(
        make(QStringLiteral("quit"), tr("&Quit"), QKeySequence::Quit, [this] { close(); }));

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    QAction* undo = undo_->createUndoAction(this, tr("&Undo"));
    undo->setShortcut(QKeySequence::Undo);
    undo->setObjectName(QStringLiteral("undo"));
    QAction* redo = undo_->createRedoAction(this, tr("&Redo"));
    redo->setShortcut(QKeySequence::Redo);
    redo->setObjectName(QStringLiteral("redo"));
    actions_[QStringLiteral("undo")] = undo;
    actions_[QStringLiteral("redo")] = redo;
    edit->addAction(undo);
    edit->addAction(redo);

    viewMenu_ = menuBar()->addMenu(tr("&View"));
    QAction* shading = make(QStringLiteral("directional-occlusion"), tr("&Directional Occlusion"),
                            QKeySequence(tr("Ctrl+D")), [this](bool on) {
                                if (!paramsDock_) return;
                                paramsDock_->shading()->setCurrentIndex(on ? 0 : 1);
                            });
    shading->setCheckable(true);
    shading->setChecked(true);
    QAction* reset = make(
        QStringLiteral("reset-camera"), tr("Reset &Camera"), QKeySequence(tr("Ctrl+0")), [this] {
            if (session_) session_->setCamera(framingCamera(session_->volumeView(), 120.0f, 40.0f));
        });
    viewMenu_->addAction(shading);
    viewMenu_->addAction(reset);
    viewMenu_->addSeparator();

    QMenu* horizons = menuBar()->addMenu(tr("&Horizons"));
    horizons->addAction(make(QStringLiteral("new-horizon"), tr("&New Horizon"),
                             QKeySequence(tr("Ctrl+Shift+N")), [this] {
                                 if (horizonsDock_) horizonsDock_->newHorizon();
                             }));
    QAction* pick = make(QStringLiteral("pick-mode"), tr("&Pick Seeds"), QKeySequence(tr("Ctrl+K")),
                         [this](bool on) {
                             if (session_) session_->setPickingEnabled(on);
                             if (on && session_ && session_->activeHorizon() < 0 && horizonsDock_)
                                 horizonsDock_->newHorizon();
                         });
    pick->setCheckable(true);
    pick->setToolTip(tr("Pick seeds of the active horizon on the inline and crossline views"));
    horizons->addAction(pick);
    horizons->addAction(
        make(QStringLiteral("track"), tr("&Track Horizon"), QKeySequence(tr("Ctrl+T")), [this] {
            if (horizonsDock_) horizonsDock_->track();
        }));
    horizons->addAction(
        make(QStringLiteral("fill-holes"), tr("&Fill Holes"), QKeySequence(), [this] {
            if (horizonsDock_) horizonsDock_->fillHoles();
        }));

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(make(QStringLiteral("about"), tr("&About Penumbra"), QKeySequence(),
                         [this] { showAbout(); }));

    toolBar_ = addToolBar(tr("Main"));
    toolBar_->setObjectName(QStringLiteral("mainToolBar"));
    for (const char* name : {"open-project", "save", "undo", "redo", "directional-occlusion",
                             "reset-camera", "pick-mode", "track", "export-3d"})
        toolBar_->addAction(action(QString::fromLatin1(name)));
    viewMenu_->addAction(toolBar_->toggleViewAction());
    updateRecentMenu();
}

SliceDock* MainWindow::sliceDock(SliceAxis axis) const {
    return sliceDocks_[static_cast<int>(axis)];
}

void MainWindow::openSession(std::unique_ptr<SurveySession> session) {
    // Tear down the previous survey's views.
    QList<QDockWidget*> docks = {sliceDocks_[0], sliceDocks_[1], sliceDocks_[2], tfDock_,
                                 paramsDock_,    baseMapDock_,   infoDock_,      horizonsDock_};
    for (QDockWidget* dock : docks) {
        if (!dock) continue;
        viewMenu_->removeAction(dock->toggleViewAction());
        removeDockWidget(dock);
        delete dock;
    }
    delete view3D_;
    view3D_ = nullptr;
    undo_->clear();
    service_->cancelAndWait();  // no frame may still read the old volume
    session_ = std::move(session);
    const Survey& s = session_->survey();
    setWindowTitle(QStringLiteral("%1 — Penumbra").arg(QString::fromStdString(s.name)));

    view3D_ = new View3D(session_.get(), service_.get(), this);
    setCentralWidget(view3D_);
    sliceDocks_[0] = new SliceDock(session_.get(), SliceAxis::Inline, undo_, this);
    sliceDocks_[1] = new SliceDock(session_.get(), SliceAxis::Crossline, undo_, this);
    sliceDocks_[2] = new SliceDock(session_.get(), SliceAxis::Time, undo_, this);
    tfDock_ = new TransferFunctionDock(session_.get(), undo_, this);
    paramsDock_ = new RenderParamsDock(session_.get(), undo_, this);
    baseMapDock_ = new BaseMapDock(session_.get(), this);
    infoDock_ = new SurveyInfoDock(session_.get(), this);
    horizonsDock_ =
        new HorizonsDock(session_.get(), undo_, action(QStringLiteral("pick-mode")), this);
    addDockWidget(Qt::BottomDockWidgetArea, sliceDocks_[0]);
    splitDockWidget(sliceDocks_[0], sliceDocks_[1], Qt::Horizontal);
    splitDockWidget(sliceDocks_[1], sliceDocks_[2], Qt::Horizontal);
    addDockWidget(Qt::RightDockWidgetArea, tfDock_);
    addDockWidget(Qt::RightDockWidgetArea, paramsDock_);
    addDockWidget(Qt::LeftDockWidgetArea, baseMapDock_);
    addDockWidget(Qt::LeftDockWidgetArea, infoDock_);
    addDockWidget(Qt::RightDockWidgetArea, horizonsDock_);
    tabifyDockWidget(paramsDock_, horizonsDock_);
    for (QDockWidget* dock : std::initializer_list<QDockWidget*>{
             sliceDocks_[0], sliceDocks_[1], sliceDocks_[2], tfDock_, paramsDock_, horizonsDock_,
             baseMapDock_, infoDock_})
        viewMenu_->addAction(dock->toggleViewAction());
    auto showMessage = [this](const QString& text) { statusBar()->showMessage(text, 6000); };
    connect(horizonsDock_, &HorizonsDock::message, this, showMessage);
    for (SliceDock* dock : sliceDocks_)
        connect(dock->view(), &SliceView::message, this, showMessage);
    action(QStringLiteral("pick-mode"))->setChecked(false);
    connect(session_.get(), &SurveySession::pickingEnabledChanged,
            action(QStringLiteral("pick-mode")), &QAction::setChecked);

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
            paramsDock_->showFrameTime(quality, ms, backend);
        });
    connect(session_.get(), &SurveySession::cursorChanged, this, [this] {
        const auto& cursor = session_->cursor();
        cursorLabel_->setText(cursor ? readoutLine(*session_, *cursor) : QString());
    });
    connect(session_.get(), &SurveySession::renderParamsChanged, this, [this] {
        action(QStringLiteral("directional-occlusion"))
            ->setChecked(session_->renderParams().shading == render::Shading::DirectionalOcclusion);
    });
    statusBar()->showMessage(tr("%1: IL %2–%3, XL %4–%5, %6 samples (%7); renderer %8")
                                 .arg(QString::fromStdString(s.name))
                                 .arg(s.inlines.first)
                                 .arg(s.inlines.last)
                                 .arg(s.crosslines.first)
                                 .arg(s.crosslines.last)
                                 .arg(session_->volume().shape().samples)
                                 .arg(QString::fromLatin1(toString(session_->volume().type())))
                                 .arg(QString::fromStdString(service_->backendDescription())),
                             8000);
    QSettings settings;
    restoreGeometry(settings.value(QStringLiteral("mainWindow/geometry")).toByteArray());
    // Without a saved layout, the docks get their first-run sizes once the window is laid out
    // (QMainWindow::resizeDocks has no effect before that); a project's layout replaces both.
    defaultDockSizesPending_ =
        !restoreState(settings.value(QStringLiteral("mainWindow/state")).toByteArray());
    if (defaultDockSizesPending_)
        QTimer::singleShot(0, this, [this] {
            if (defaultDockSizesPending_) applyDefaultDockSizes();
        });
}

void MainWindow::applyDefaultDockSizes() {
    defaultDockSizesPending_ = false;
    // The slice views a third of the height (the dock layout would otherwise leave them their
    // minimum and give the rest to the 3D view), the transfer-function curve half of the
    // right-hand column, the base map half of the left-hand one.
    const int h = height();
    resizeDocks({sliceDocks_[0]}, {h / 3}, Qt::Vertical);
    resizeDocks({tfDock_, paramsDock_}, {h / 3, h / 3}, Qt::Vertical);
    resizeDocks({baseMapDock_, infoDock_}, {h / 3, h / 3}, Qt::Vertical);
}

bool MainWindow::openPath(const QString& path) {
    if (QFileInfo(path).suffix() == QLatin1String("penumbra")) return openProject(path);
    if (!maybeSave()) return false;
    try {
        auto session = std::make_unique<SurveySession>(openDataset(path.toStdString()));
        releaseProject();
        openSession(std::move(session));
        project_ = captureState();  // an untitled workspace starts unmodified
        updateTitle();
        autosave_.start();
        rememberRecent(QFileInfo(path).absoluteFilePath());
        return true;
    } catch (const Error& e) {
        showError(tr("Cannot open"), QString::fromStdString(e.what()));
        return false;
    }
}

void MainWindow::importSegy(const QString& path) {
    ImportWizard wizard(this, path);
    if (wizard.exec() == QDialog::Accepted && wizard.imported())
        openPath(QString::fromStdString(wizard.imported()->string()));
}

// --- Projects ------------------------------------------------------------------------------------

QMessageBox::StandardButton MainWindow::ask(Prompt prompt, const QString& text,
                                            QMessageBox::StandardButtons buttons,
                                            QMessageBox::StandardButton fallback) {
    if (prompt_) return prompt_(prompt, text);
    QMessageBox box(prompt == Prompt::Warnings ? QMessageBox::Warning : QMessageBox::Question,
                    tr("Penumbra"), text, buttons, this);
    box.setDefaultButton(fallback);
    if (prompt == Prompt::LockedElsewhere)
        box.button(QMessageBox::Open)->setText(tr("Open Read-Only"));
    if (prompt == Prompt::Recover) {
        box.button(QMessageBox::Yes)->setText(tr("Recover"));
        box.button(QMessageBox::No)->setText(tr("Discard"));
    }
    return static_cast<QMessageBox::StandardButton>(box.exec());
}

void MainWindow::showError(const QString& title, const QString& text) {
    if (prompt_) {
        prompt_(Prompt::Error, title + QStringLiteral(": ") + text);
        return;
    }
    QMessageBox::warning(this, title, text);
}

std::filesystem::path MainWindow::untitledRecoveryManifest() {
    const QString base = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation);
    return std::filesystem::path(base.toStdString()) / "recovery" / "untitled.penumbra";
}

std::filesystem::path MainWindow::recoveryManifest() const {
    return projectPath_.empty() ? untitledRecoveryManifest() : projectPath_;
}

ProjectState MainWindow::captureState() const {
    if (!session_) return {};
    return captureProject(project_, projectPath_, *session_, saveGeometry(), saveState());
}

bool MainWindow::isProjectModified() const {
    return session_ && interpretationDiffers(captureState(), project_);
}

void MainWindow::updateTitle() {
    if (!session_) return;
    const QString name = projectPath_.empty()
                             ? QString::fromStdString(session_->survey().name)
                             : QString::fromStdString(projectPath_.stem().string());
    setWindowTitle(
        QStringLiteral("%1[*]%2 — Penumbra").arg(name, readOnly_ ? tr(" (read-only)") : QString()));
    setWindowModified(isProjectModified());
    if (QAction* save = action(QStringLiteral("save"))) save->setEnabled(!readOnly_);
}

void MainWindow::releaseProject() {
    lock_.release();
    projectPath_.clear();
    readOnly_ = false;
    project_ = {};
}

bool MainWindow::openLoadedState(const LoadedProject& loaded,
                                 const std::filesystem::path& pathsFrom) {
    ProjectState state = loaded.state;
    if (state.volumes.empty()) {
        showError(
            tr("Cannot open project"),
            tr("%1: the project has no volume").arg(QString::fromStdString(pathsFrom.string())));
        return false;
    }
    const auto active = static_cast<std::size_t>(state.activeVolume);
    std::filesystem::path volume = resolveVolumePath(pathsFrom, state.volumes[active]);
    if (active < loaded.volumeMissing.size() && loaded.volumeMissing[active]) {
        const QString missing = QString::fromStdString(volume.string());
        QString reason = missing;
        for (const ProjectWarning& w : loaded.warnings)
            if (w.kind == ProjectWarning::Kind::MissingVolume && w.index == int(active))
                reason = QString::fromStdString(w.message);
        if (ask(Prompt::MissingVolume,
                tr("The project's volume cannot be opened:\n%1\n\nLocate it?").arg(reason),
                QMessageBox::Yes | QMessageBox::Cancel, QMessageBox::Yes) != QMessageBox::Yes)
            return false;
        const QString chosen = locate_
                                   ? locate_(missing)
                                   : QFileDialog::getOpenFileName(
                                         this, tr("Locate %1").arg(QFileInfo(missing).fileName()),
                                         QString(), tr("Penumbra volumes (*.pvol)"));
        if (chosen.isEmpty()) return false;
        volume = chosen.toStdString();
    }
    Dataset dataset;
    try {
        dataset = openDataset(volume);
    } catch (const Error& e) {
        showError(tr("Cannot open project"), QString::fromStdString(e.what()));
        return false;
    }
    const VolumeShape shape = dataset.volume.shape();
    if (shape.inlines != state.survey.inlines.count() ||
        shape.crosslines != state.survey.crosslines.count() ||
        shape.samples != state.survey.z.count) {
        showError(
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
        showError(tr("Cannot open project"), QString::fromStdString(e.what()));
        return false;
    }
    openSession(std::move(session));
    restoreGeometry(QByteArray::fromBase64(QByteArray::fromStdString(state.view.windowGeometry)));
    if (restoreState(QByteArray::fromBase64(QByteArray::fromStdString(state.view.dockState))))
        defaultDockSizesPending_ = false;
    QStringList problems;
    for (const ProjectWarning& w : loaded.warnings)
        if (w.kind != ProjectWarning::Kind::MissingVolume)
            problems << QString::fromStdString(w.message);
    if (!problems.isEmpty())
        ask(Prompt::Warnings,
            tr("The project opened, but:\n\n%1").arg(problems.join(QStringLiteral("\n"))),
            QMessageBox::Ok, QMessageBox::Ok);
    return true;
}

bool MainWindow::openProject(const QString& path) {
    if (!maybeSave()) return false;
    const std::filesystem::path manifest = std::filesystem::absolute(path.toStdString());
    LoadedProject loaded;
    try {
        loaded = loadProject(manifest);
    } catch (const Error& e) {
        showError(tr("Cannot open project"), QString::fromStdString(e.what()));
        return false;
    }
    // The lock: a holder elsewhere gets a read-only offer. The OS releases the lock of a process
    // that died, so a crashed session's project opens normally.
    ProjectLock lock;
    bool readOnly = false;
    try {
        if (const auto holder = ProjectLock::acquire(manifest, lock)) {
            const auto answer = ask(Prompt::LockedElsewhere,
                                    tr("%1 is open in %2.\n\nOpen it read-only?")
                                        .arg(QString::fromStdString(manifest.filename().string()),
                                             QString::fromStdString(holder->describe())),
                                    QMessageBox::Open | QMessageBox::Cancel, QMessageBox::Open);
            if (answer == QMessageBox::Cancel) return false;
            readOnly = true;
        }
    } catch (const Error& e) {
        readOnly = true;  // a folder we cannot write to: read-only, said in the status bar
        statusBar()->showMessage(QString::fromStdString(e.what()), 8000);
    }
    // Unsaved work of a session that ended without saving (ours only when we hold the lock).
    bool recovered = false;
    LoadedProject toOpen = loaded;
    if (!readOnly && hasRecovery(manifest)) {
        const QDateTime when =
            QFileInfo(QString::fromStdString(recoveryPath(manifest).string())).lastModified();
        const auto answer =
            ask(Prompt::Recover,
                tr("Penumbra did not close %1 cleanly. Recover the unsaved work autosaved at %2?")
                    .arg(QString::fromStdString(manifest.filename().string()),
                         when.toString(Qt::ISODate)),
                QMessageBox::Yes | QMessageBox::No | QMessageBox::Cancel, QMessageBox::Yes);
        if (answer == QMessageBox::Cancel) return false;
        if (answer == QMessageBox::Yes) {
            try {
                toOpen = loadRecovery(manifest);
                recovered = true;
            } catch (const Error& e) {
                showError(tr("Cannot recover"), QString::fromStdString(e.what()));
            }
        } else {
            removeRecovery(manifest);
        }
    }
    if (!openLoadedState(toOpen, manifest)) return false;
    lock_ = std::move(lock);
    projectPath_ = manifest;
    readOnly_ = readOnly;
    project_ = loaded.state;  // recovered work and a relocated volume count as unsaved changes
    if (!recovered && toOpen.state.volumes != loaded.state.volumes)
        project_.volumes = toOpen.state.volumes;
    updateTitle();
    if (!readOnly_) autosave_.start();
    rememberRecent(QString::fromStdString(manifest.string()));
    statusBar()->showMessage(
        tr("Opened %1%2%3")
            .arg(QString::fromStdString(manifest.string()),
                 readOnly_ ? tr(" read-only") : QString(),
                 recovered ? tr(" with recovered work (not saved yet)") : QString()),
        8000);
    return true;
}

bool MainWindow::offerUntitledRecovery() {
    const std::filesystem::path manifest = untitledRecoveryManifest();
    if (!hasRecovery(manifest)) return false;
    const QDateTime when =
        QFileInfo(QString::fromStdString(recoveryPath(manifest).string())).lastModified();
    const auto answer =
        ask(Prompt::Recover,
            tr("Penumbra did not close cleanly. Recover the unsaved work autosaved at %1?")
                .arg(when.toString(Qt::ISODate)),
            QMessageBox::Yes | QMessageBox::No, QMessageBox::Yes);
    if (answer != QMessageBox::Yes) {
        removeRecovery(manifest);
        return false;
    }
    try {
        const LoadedProject loaded = loadRecovery(manifest);
        if (!openLoadedState(loaded, manifest)) return false;
        releaseProject();
        project_ = {};  // nothing of it is saved anywhere yet
        project_.volumes = loaded.state.volumes;
        updateTitle();
        autosave_.start();
        return true;
    } catch (const Error& e) {
        showError(tr("Cannot recover"), QString::fromStdString(e.what()));
        return false;
    }
}

bool MainWindow::newProjectFromSegy(const QString& segy, const QString& manifestPath,
                                    bool interactive) {
    if (!maybeSave()) return false;
    const std::filesystem::path manifest = std::filesystem::absolute(manifestPath.toStdString());
    const std::filesystem::path folder = projectFolder(manifest);
    ImportWizard wizard(this, segy);
    wizard.outputEdit()->setText(
        QString::fromStdString((folder / "volumes" / manifest.stem()).string()));
    const bool imported = interactive
                              ? wizard.exec() == QDialog::Accepted && wizard.imported().has_value()
                              : wizard.runImport();
    if (!imported || !wizard.imported()) return false;
    try {
        auto session = std::make_unique<SurveySession>(openDataset(*wizard.imported()));
        releaseProject();
        openSession(std::move(session));
        project_ = {};
        project_.name = manifest.stem().string();
        project_.volumes = {{"seismic",
                             manifestVolumePath(manifest, session_->dataset().volumePath),
                             segy.toStdString()}};
    } catch (const Error& e) {
        showError(tr("Cannot open"), QString::fromStdString(e.what()));
        return false;
    }
    return saveProjectAs(QString::fromStdString(manifest.string()));
}

bool MainWindow::saveProjectAs(const QString& manifestPath) {
    if (!session_) return false;
    std::filesystem::path manifest = std::filesystem::absolute(manifestPath.toStdString());
    if (manifest.extension() != kProjectExtension) manifest += kProjectExtension;
    std::error_code folderError;
    std::filesystem::create_directories(projectFolder(manifest), folderError);
    if (folderError) {
        showError(tr("Cannot save project"),
                  tr("%1: cannot create the project folder: %2")
                      .arg(QString::fromStdString(projectFolder(manifest).string()),
                           QString::fromStdString(folderError.message())));
        return false;
    }
    ProjectLock lock;
    if (manifest != projectPath_ || readOnly_) {
        try {
            if (const auto holder = ProjectLock::acquire(manifest, lock)) {
                showError(tr("Cannot save project"),
                          tr("%1 is open in %2.")
                              .arg(QString::fromStdString(manifest.string()),
                                   QString::fromStdString(holder->describe())));
                return false;
            }
        } catch (const Error& e) {
            showError(tr("Cannot save project"), QString::fromStdString(e.what()));
            return false;
        }
    }
    ProjectState base = project_;
    if (base.name.empty() || manifest != projectPath_) base.name = manifest.stem().string();
    ProjectState state = captureProject(base, manifest, *session_, saveGeometry(), saveState());
    try {
        penumbra::saveProject(manifest, state);
    } catch (const Error& e) {
        showError(tr("Cannot save project"), QString::fromStdString(e.what()));
        return false;
    }
    removeRecovery(recoveryManifest());  // the untitled or the old project's recovery file
    if (lock.held()) {
        lock_ = std::move(lock);
        readOnly_ = false;
    }
    projectPath_ = manifest;
    project_ = state;
    updateTitle();
    autosave_.start();
    rememberRecent(QString::fromStdString(manifest.string()));
    statusBar()->showMessage(tr("Saved %1").arg(QString::fromStdString(manifest.string())), 5000);
    return true;
}

bool MainWindow::saveProject() {
    if (!session_) return false;
    if (projectPath_.empty() || readOnly_) {
        const QString manifest = QFileDialog::getSaveFileName(
            this, tr("Save Project As"), QString(), tr("Penumbra projects (*.penumbra)"));
        return !manifest.isEmpty() && saveProjectAs(manifest);
    }
    const ProjectState state = captureState();
    try {
        penumbra::saveProject(projectPath_, state);
    } catch (const Error& e) {
        showError(
            tr("Cannot save project"),
            tr("%1\n\nThe project on disk is unchanged.").arg(QString::fromStdString(e.what())));
        return false;
    }
    project_ = state;
    removeRecovery(projectPath_);
    updateTitle();
    statusBar()->showMessage(tr("Saved %1").arg(QString::fromStdString(projectPath_.string())),
                             5000);
    return true;
}

void MainWindow::autosaveNow() {
    if (!session_ || readOnly_) return;
    const ProjectState state = captureState();
    if (!interpretationDiffers(state, project_) && state.view == project_.view) return;
    try {
        const std::filesystem::path manifest = recoveryManifest();
        std::filesystem::create_directories(projectFolder(manifest));
        // Untitled work refers to its volume by absolute path (the recovery folder is elsewhere).
        ProjectState toWrite = projectPath_.empty() ? captureProject(project_, {}, *session_,
                                                                     saveGeometry(), saveState())
                                                    : state;
        saveRecovery(manifest, toWrite);
        statusBar()->showMessage(tr("Autosaved unsaved work"), 3000);
    } catch (const std::exception& e) {
        statusBar()->showMessage(tr("Autosave failed: %1").arg(QString::fromLocal8Bit(e.what())),
                                 8000);
    }
}

bool MainWindow::maybeSave() {
    if (!session_) return true;
    if (isProjectModified()) {
        const QString name = projectPath_.empty()
                                 ? tr("this survey")
                                 : QString::fromStdString(projectPath_.filename().string());
        const auto answer =
            ask(Prompt::UnsavedChanges, tr("Save the changes to %1?").arg(name),
                QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
        if (answer == QMessageBox::Cancel) return false;
        if (answer == QMessageBox::Save && !saveProject()) return false;
    } else if (!projectPath_.empty() && !readOnly_ && !(captureState().view == project_.view)) {
        // Only the view changed (camera, slices, layout): kept without asking.
        try {
            const ProjectState state = captureState();
            penumbra::saveProject(projectPath_, state);
            project_ = state;
        } catch (const Error&) {
            // the interpretation is saved; a lost camera position is not worth a dialog here
        }
    }
    if (!readOnly_) removeRecovery(recoveryManifest());
    return true;
}

QStringList MainWindow::recentFiles() const {
    return QSettings().value(QStringLiteral("recentFiles")).toStringList();
}

void MainWindow::rememberRecent(const QString& path) {
    QStringList recent = recentFiles();
    recent.removeAll(path);
    recent.prepend(path);
    while (recent.size() > 10) recent.removeLast();
    QSettings().setValue(QStringLiteral("recentFiles"), recent);
    updateRecentMenu();
}

void MainWindow::updateRecentMenu() {
    recentMenu_->clear();
    const QStringList recent = recentFiles();
    for (const QString& path : recent)
        recentMenu_->addAction(path, this, [this, path] { openPath(path); });
    recentMenu_->setEnabled(!recent.isEmpty());
}

bool MainWindow::exportView(const QString& view, const QString& path, int width, int height) {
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
        QImage image = widget->grab().toImage();
        if (width > 0 && height > 0)
            image = image.scaled(width, height, Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
        writeImageRgba8(path.toStdString(), image.width(), image.height(), rgbaOf(image));
        return true;
    } catch (const std::exception& e) {
        showError(tr("Cannot export image"), QString::fromLocal8Bit(e.what()));
        return false;
    }
}

void MainWindow::exportDialog(const QString& view) {
    if (!session_) return;
    int width = 0, height = 0;
    if (view == QLatin1String("3d")) {
        QDialog dialog(this);
        dialog.setWindowTitle(tr("Export 3D View"));
        auto* form = new QFormLayout(&dialog);
        auto* w = new QSpinBox(&dialog);
        auto* h = new QSpinBox(&dialog);
        w->setRange(16, 16384);
        h->setRange(16, 16384);
        w->setValue(1920);
        h->setValue(1080);
        form->addRow(tr("Width"), w);
        form->addRow(tr("Height"), h);
        auto* buttons =
            new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
        connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
        connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
        form->addRow(buttons);
        if (dialog.exec() != QDialog::Accepted) return;
        width = w->value();
        height = h->value();
    }
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Export Image"), QStringLiteral("%1.png").arg(view),
                                     tr("Images (*.png *.tif *.tiff *.exr)"));
    if (!path.isEmpty()) exportView(view, path, width, height);
}

void MainWindow::showAbout() {
    QMessageBox::about(
        this, tr("About Penumbra"),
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

void MainWindow::closeEvent(QCloseEvent* event) {
    if (horizonsDock_ && horizonsDock_->tracking()) horizonsDock_->cancelTracking();
    if (!maybeSave()) {
        event->ignore();
        return;
    }
    QSettings settings;
    settings.setValue(QStringLiteral("mainWindow/geometry"), saveGeometry());
    settings.setValue(QStringLiteral("mainWindow/state"), saveState());
    autosave_.stop();
    lock_.release();
    event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
    for (const QUrl& url : event->mimeData()->urls())
        if (url.isLocalFile() &&
            (isSegy(url.toLocalFile()) || QFileInfo(url.toLocalFile()).isDir() ||
             QFileInfo(url.toLocalFile()).suffix() == QLatin1String("penumbra"))) {
            event->acceptProposedAction();
            return;
        }
}

void MainWindow::dropEvent(QDropEvent* event) {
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

}  // namespace penumbra::ui
