#include "penumbra/ui/MainWindow.h"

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
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QSettings>
#include <QSpinBox>
#include <QStatusBar>
#include <QToolBar>
#include <QUndoStack>

#include <GeographicLib/Config.h>
#include <OpenImageIO/oiioversion.h>
#include <proj.h>
#include <vtkVersionMacros.h>

#include "Docks.h"
#include "ImportWizard.h"
#include "RenderService.h"
#include "SliceDock.h"
#include "TransferFunctionEditor.h"
#include "View3D.h"
#include "penumbra/core/Error.h"
#include "penumbra/ui/ImageFiles.h"
#include "penumbra/ui/RenderScene.h"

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
        std::memcpy(out.data() + static_cast<std::size_t>(y) * rgba.width() * 4, rgba.constScanLine(y),
                    static_cast<std::size_t>(rgba.width()) * 4);
    return out;
}

}  // namespace

MainWindow::MainWindow(render::Backend backend, QWidget* parent) : QMainWindow(parent), backend_(backend) {
    setObjectName(QStringLiteral("penumbraMainWindow"));
    setWindowTitle(QStringLiteral("Penumbra"));
    setDockNestingEnabled(true);
    setAcceptDrops(true);
    resize(1440, 900);
    undo_ = new QUndoStack(this);
    std::string chosen;
    service_ = std::make_unique<RenderService>(render::createRenderer(backend_, &chosen), chosen);
    cursorLabel_ = new QLabel(this);
    cursorLabel_->setObjectName(QStringLiteral("cursorReadout"));
    frameLabel_ = new QLabel(this);
    frameLabel_->setObjectName(QStringLiteral("frameTime"));
    statusBar()->addWidget(cursorLabel_, 1);
    statusBar()->addPermanentWidget(frameLabel_);
    createActions();
}

MainWindow::~MainWindow() {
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
    auto make = [this](const QString& name, const QString& text, const QKeySequence& shortcut, auto&& slot) {
        auto* a = new QAction(text, this);
        a->setObjectName(name);
        if (!shortcut.isEmpty()) a->setShortcut(shortcut);
        connect(a, &QAction::triggered, this, slot);
        actions_[name] = a;
        return a;
    };
    QMenu* file = menuBar()->addMenu(tr("&File"));
    file->addAction(make(QStringLiteral("open"), tr("&Open Dataset…"), QKeySequence::Open, [this] {
        const QString folder = QFileDialog::getExistingDirectory(this, tr("Open Dataset Folder"));
        if (!folder.isEmpty()) openPath(folder);
    }));
    recentMenu_ = file->addMenu(tr("Open &Recent"));
    file->addAction(make(QStringLiteral("import"), tr("&Import SEG-Y…"), QKeySequence(tr("Ctrl+I")), [this] { importSegy(); }));
    file->addSeparator();
    QMenu* exportMenu = file->addMenu(tr("&Export Image"));
    const std::pair<const char*, QString> views[] = {{"3d", tr("3D View…")}, {"inline", tr("Inline…")}, {"crossline", tr("Crossline…")},
                                                     {"time", tr("Time Slice…")}, {"basemap", tr("Base Map…")}};
    for (const auto& [view, text] : views) {
        const QString name = QStringLiteral("export-%1").arg(QLatin1String(view));
        exportMenu->addAction(make(name, text, view == std::string("3d") ? QKeySequence(tr("Ctrl+E")) : QKeySequence(),
                                   [this, v = QString::fromLatin1(view)] { exportDialog(v); }));
    }
    file->addSeparator();
    file->addAction(make(QStringLiteral("quit"), tr("&Quit"), QKeySequence::Quit, [this] { close(); }));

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
    QAction* shading = make(QStringLiteral("directional-occlusion"), tr("&Directional Occlusion"), QKeySequence(tr("Ctrl+D")), [this](bool on) {
        if (!paramsDock_) return;
        paramsDock_->shading()->setCurrentIndex(on ? 0 : 1);
    });
    shading->setCheckable(true);
    shading->setChecked(true);
    QAction* reset = make(QStringLiteral("reset-camera"), tr("Reset &Camera"), QKeySequence(tr("Ctrl+0")), [this] {
        if (session_) session_->setCamera(framingCamera(session_->volumeView(), 120.0f, 40.0f));
    });
    viewMenu_->addAction(shading);
    viewMenu_->addAction(reset);
    viewMenu_->addSeparator();

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(make(QStringLiteral("about"), tr("&About Penumbra"), QKeySequence(), [this] { showAbout(); }));

    toolBar_ = addToolBar(tr("Main"));
    toolBar_->setObjectName(QStringLiteral("mainToolBar"));
    for (const char* name : {"open", "import", "undo", "redo", "directional-occlusion", "reset-camera", "export-3d"})
        toolBar_->addAction(action(QString::fromLatin1(name)));
    viewMenu_->addAction(toolBar_->toggleViewAction());
    updateRecentMenu();
}

SliceDock* MainWindow::sliceDock(SliceAxis axis) const { return sliceDocks_[static_cast<int>(axis)]; }

void MainWindow::openSession(std::unique_ptr<SurveySession> session) {
    // Tear down the previous survey's views.
    QList<QDockWidget*> docks = {sliceDocks_[0], sliceDocks_[1], sliceDocks_[2], tfDock_, paramsDock_, baseMapDock_, infoDock_};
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
    addDockWidget(Qt::BottomDockWidgetArea, sliceDocks_[0]);
    splitDockWidget(sliceDocks_[0], sliceDocks_[1], Qt::Horizontal);
    splitDockWidget(sliceDocks_[1], sliceDocks_[2], Qt::Horizontal);
    addDockWidget(Qt::RightDockWidgetArea, tfDock_);
    addDockWidget(Qt::RightDockWidgetArea, paramsDock_);
    addDockWidget(Qt::LeftDockWidgetArea, baseMapDock_);
    addDockWidget(Qt::LeftDockWidgetArea, infoDock_);
    for (QDockWidget* dock : std::initializer_list<QDockWidget*>{sliceDocks_[0], sliceDocks_[1], sliceDocks_[2], tfDock_,
                                                                 paramsDock_, baseMapDock_, infoDock_})
        viewMenu_->addAction(dock->toggleViewAction());

    connect(view3D_, &View3D::frameShown, this, [this](render::Quality quality, double ms, const QString& backend) {
        frameLabel_->setText(tr("%1 frame %2 ms (%3)")
                                 .arg(quality == render::Quality::Interactive ? tr("interactive") : tr("final"))
                                 .arg(ms, 0, 'f', 0)
                                 .arg(backend));
        paramsDock_->showFrameTime(quality, ms, backend);
    });
    connect(session_.get(), &SurveySession::cursorChanged, this, [this] {
        const auto& cursor = session_->cursor();
        cursorLabel_->setText(cursor ? readoutLine(*session_, *cursor) : QString());
    });
    connect(session_.get(), &SurveySession::renderParamsChanged, this, [this] {
        action(QStringLiteral("directional-occlusion"))->setChecked(session_->renderParams().shading == render::Shading::DirectionalOcclusion);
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
    restoreState(settings.value(QStringLiteral("mainWindow/state")).toByteArray());
}

bool MainWindow::openPath(const QString& path) {
    try {
        openSession(std::make_unique<SurveySession>(openDataset(path.toStdString())));
        rememberRecent(QFileInfo(path).absoluteFilePath());
        return true;
    } catch (const Error& e) {
        QMessageBox::warning(this, tr("Cannot open"), QString::fromStdString(e.what()));
        return false;
    }
}

void MainWindow::importSegy(const QString& path) {
    ImportWizard wizard(this, path);
    if (wizard.exec() == QDialog::Accepted && wizard.imported())
        openPath(QString::fromStdString(wizard.imported()->string()));
}

QStringList MainWindow::recentFiles() const { return QSettings().value(QStringLiteral("recentFiles")).toStringList(); }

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
    for (const QString& path : recent) recentMenu_->addAction(path, this, [this, path] { openPath(path); });
    recentMenu_->setEnabled(!recent.isEmpty());
}

bool MainWindow::exportView(const QString& view, const QString& path, int width, int height) {
    if (!session_) return false;
    try {
        if (view == QLatin1String("3d")) {
            render::Scene scene = session_->scene();
            scene.params.quality = render::Quality::Final;
            const int w = width > 0 ? width : view3D_->width(), h = height > 0 ? height : view3D_->height();
            scene.camera.fitClipPlanes(glm::vec3(0.0f), 0.5f * glm::length(glm::vec3(scene.volume.dims)));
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
        if (width > 0 && height > 0) image = image.scaled(width, height, Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
        writeImageRgba8(path.toStdString(), image.width(), image.height(), rgbaOf(image));
        return true;
    } catch (const std::exception& e) {
        QMessageBox::warning(this, tr("Cannot export image"), QString::fromLocal8Bit(e.what()));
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
        auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
        connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
        connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
        form->addRow(buttons);
        if (dialog.exec() != QDialog::Accepted) return;
        width = w->value();
        height = h->value();
    }
    const QString path = QFileDialog::getSaveFileName(this, tr("Export Image"), QStringLiteral("%1.png").arg(view),
                                                      tr("Images (*.png *.tif *.tiff *.exr)"));
    if (!path.isEmpty()) exportView(view, path, width, height);
}

void MainWindow::showAbout() {
    QMessageBox::about(this, tr("About Penumbra"),
                       tr("<h3>Penumbra %1</h3><p>Seismic interpretation with directional-occlusion volume rendering.</p>"
                          "<p>Qt %2<br>VTK %3<br>GLM %4.%5.%6<br>OpenImageIO %7<br>GeographicLib %8<br>PROJ %9.%10.%11<br>"
                          "segyio %12<br>Renderer: %13<br>CUDA: %14</p>")
                           .arg(QCoreApplication::applicationVersion(), QString::fromLatin1(qVersion()),
                                QStringLiteral(VTK_VERSION))
                           .arg(GLM_VERSION_MAJOR).arg(GLM_VERSION_MINOR).arg(GLM_VERSION_PATCH)
                           .arg(QStringLiteral(OIIO_VERSION_STRING), QStringLiteral(GEOGRAPHICLIB_VERSION_STRING))
                           .arg(PROJ_VERSION_MAJOR).arg(PROJ_VERSION_MINOR).arg(PROJ_VERSION_PATCH)
                           .arg(QStringLiteral(PENUMBRA_SEGYIO_VERSION), QString::fromStdString(service_->backendDescription()),
                                QString::fromStdString(render::cudaVersions())));
}

void MainWindow::closeEvent(QCloseEvent* event) {
    QSettings settings;
    settings.setValue(QStringLiteral("mainWindow/geometry"), saveGeometry());
    settings.setValue(QStringLiteral("mainWindow/state"), saveState());
    event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
    for (const QUrl& url : event->mimeData()->urls())
        if (url.isLocalFile() && (isSegy(url.toLocalFile()) || QFileInfo(url.toLocalFile()).isDir())) {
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
