#include "penumbra/ui/MainWindow.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QFileDialog>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>

#include "SliceDock.h"
#include "penumbra/core/Error.h"

namespace penumbra::ui {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
    setObjectName(QStringLiteral("penumbraMainWindow"));
    setWindowTitle(QStringLiteral("Penumbra"));
    setDockNestingEnabled(true);
    resize(1280, 800);
    createActions();
}

MainWindow::~MainWindow() = default;

void MainWindow::createActions() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    auto* open = new QAction(tr("&Open Dataset…"), this);
    open->setShortcut(QKeySequence::Open);
    connect(open, &QAction::triggered, this, &MainWindow::openDatasetDialog);
    file->addAction(open);
    file->addSeparator();
    auto* quit = new QAction(tr("&Quit"), this);
    quit->setShortcut(QKeySequence::Quit);
    connect(quit, &QAction::triggered, this, &QWidget::close);
    file->addAction(quit);
    viewMenu_ = menuBar()->addMenu(tr("&View"));
}

SliceDock* MainWindow::sliceDock(SliceAxis axis) const { return docks_[static_cast<int>(axis)]; }

void MainWindow::openSession(std::unique_ptr<SurveySession> session) {
    for (auto*& dock : docks_) {
        if (!dock) continue;
        viewMenu_->removeAction(dock->toggleViewAction());
        removeDockWidget(dock);
        delete dock;
        dock = nullptr;
    }
    session_ = std::move(session);
    const Survey& s = session_->survey();
    setWindowTitle(QStringLiteral("%1 — Penumbra").arg(QString::fromStdString(s.name)));
    docks_[0] = new SliceDock(session_.get(), SliceAxis::Inline, this);
    docks_[1] = new SliceDock(session_.get(), SliceAxis::Crossline, this);
    docks_[2] = new SliceDock(session_.get(), SliceAxis::Time, this);
    addDockWidget(Qt::TopDockWidgetArea, docks_[0]);
    addDockWidget(Qt::TopDockWidgetArea, docks_[1]);
    splitDockWidget(docks_[0], docks_[1], Qt::Horizontal);
    addDockWidget(Qt::BottomDockWidgetArea, docks_[2]);
    for (auto* dock : docks_) viewMenu_->addAction(dock->toggleViewAction());
    const VolumeShape shape = session_->volume().shape();
    statusBar()->showMessage(tr("%1: IL %2–%3, XL %4–%5, %6 samples (%7)")
                                 .arg(QString::fromStdString(s.name))
                                 .arg(s.inlines.first)
                                 .arg(s.inlines.last)
                                 .arg(s.crosslines.first)
                                 .arg(s.crosslines.last)
                                 .arg(shape.samples)
                                 .arg(QString::fromLatin1(toString(session_->volume().type()))));
    QSettings settings;
    restoreGeometry(settings.value(QStringLiteral("mainWindow/geometry")).toByteArray());
    restoreState(settings.value(QStringLiteral("mainWindow/state")).toByteArray());
}

void MainWindow::openDatasetDialog() {
    const QString folder = QFileDialog::getExistingDirectory(this, tr("Open Dataset Folder"));
    if (folder.isEmpty()) return;
    try {
        openSession(std::make_unique<SurveySession>(openDataset(folder.toStdString())));
    } catch (const Error& e) {
        QMessageBox::warning(this, tr("Cannot open dataset"), QString::fromStdString(e.what()));
    }
}

void MainWindow::closeEvent(QCloseEvent* event) {
    QSettings settings;
    settings.setValue(QStringLiteral("mainWindow/geometry"), saveGeometry());
    settings.setValue(QStringLiteral("mainWindow/state"), saveState());
    event->accept();
}

}  // namespace penumbra::ui
