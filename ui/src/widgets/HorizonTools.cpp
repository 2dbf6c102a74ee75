#include "penumbra/ui/HorizonTools.h"

#include <QAction>
#include <QUndoStack>

#include "docks/HorizonsDock.h"
#include "widgets/EmbeddedDock.h"

namespace penumbra::ui {

struct HorizonTools::Impl {
    QUndoStack* undo = nullptr;
    QAction* pick = nullptr;
    HorizonsDock* dock = nullptr;
    SurveySession* session = nullptr;
};

HorizonTools::HorizonTools(QUndoStack* undo, QWidget* parent) : QWidget(parent), d_(new Impl) {
    d_->undo = undo ? undo : new QUndoStack(this);
    // As the workspace's Pick Seeds action: the session's picking, and a horizon to pick into.
    d_->pick = new QAction(tr("&Pick Seeds"), this);
    d_->pick->setObjectName(QStringLiteral("pick-mode"));
    d_->pick->setCheckable(true);
    d_->pick->setShortcut(QKeySequence(tr("Ctrl+K")));
    d_->pick->setToolTip(tr("Pick seeds of the active horizon on the inline and crossline views"));
    connect(d_->pick, &QAction::triggered, this, [this](bool on) { d_->dock->setPicking(on); });
    d_->dock = embedDock(this, new HorizonsDock(d_->undo, d_->pick, this));
    connect(d_->dock, &HorizonsDock::message, this, &HorizonTools::message);
    connect(d_->dock, &HorizonsDock::trackingFinished, this, &HorizonTools::trackingFinished);
}

HorizonTools::~HorizonTools() {
    setSession(nullptr);
}

void HorizonTools::setSession(SurveySession* session) {
    if (d_->session) disconnect(d_->session, nullptr, this, nullptr);
    d_->dock->setSession(session);
    d_->session = session;
    d_->pick->setChecked(session && session->pickingEnabled());
    if (session)
        connect(session, &SurveySession::pickingEnabledChanged, d_->pick, &QAction::setChecked);
}

SurveySession* HorizonTools::session() const {
    return d_->session;
}

QUndoStack* HorizonTools::undoStack() const {
    return d_->undo;
}

QAction* HorizonTools::pickAction() const {
    return d_->pick;
}

void HorizonTools::newHorizon() {
    if (d_->session) d_->dock->newHorizon();
}

void HorizonTools::track() {
    if (d_->session) d_->dock->track();
}

bool HorizonTools::tracking() const {
    return d_->dock->tracking();
}

void HorizonTools::cancelTracking() {
    d_->dock->cancelTracking();
}

bool HorizonTools::importText(const QString& path) {
    return d_->session && d_->dock->importText(path);
}

bool HorizonTools::exportFile(const QString& path, int index) {
    return d_->session && d_->dock->exportFile(path, index);
}

}  // namespace penumbra::ui
