#include "penumbra/ui/PenumbraModule.h"

#include "penumbra/core/Error.h"
#include "workspace/Workspace.h"

namespace penumbra::ui {

PenumbraModule::PenumbraModule(QObject* parent) : QObject(parent) {}

PenumbraModule::~PenumbraModule() {
    uninstall();
}

void PenumbraModule::install(QMainWindow& host, HostServices& services) {
    if (workspace_) throw Error("the Penumbra module is installed already");
    workspace_ = new Workspace(host, services.backend, render::cudaDeviceBackend());
    if (services.setTitle) connect(workspace_, &Workspace::titleChanged, this, services.setTitle);
}

void PenumbraModule::uninstall() {
    delete workspace_;
    workspace_ = nullptr;
}

bool PenumbraModule::maybeClose() {
    return !workspace_ || workspace_->maybeSave();
}

bool PenumbraModule::openPath(const QString& path) {
    return workspace_ && workspace_->openPath(path);
}

SurveySession* PenumbraModule::session() const {
    return workspace_ ? workspace_->session() : nullptr;
}

}  // namespace penumbra::ui
