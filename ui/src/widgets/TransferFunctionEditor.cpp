#include "penumbra/ui/TransferFunctionEditor.h"

#include <QStringList>
#include <QUndoStack>

#include "docks/TransferFunctionDock.h"
#include "penumbra/ui/SurveySession.h"
#include "widgets/EmbeddedDock.h"

namespace penumbra::ui {

struct TransferFunctionEditor::Impl {
    QUndoStack* undo = nullptr;
    TransferFunctionDock* dock = nullptr;
    SurveySession* session = nullptr;
    QString lastError;
};

TransferFunctionEditor::TransferFunctionEditor(QUndoStack* undo, QWidget* parent)
    : QWidget(parent), d_(new Impl) {
    d_->undo = undo ? undo : new QUndoStack(this);
    d_->dock = embedDock(this, new TransferFunctionDock(d_->undo, this));
}

TransferFunctionEditor::~TransferFunctionEditor() {
    d_->dock->setSession(nullptr);
}

void TransferFunctionEditor::setSession(SurveySession* session) {
    d_->dock->setSession(session);
    d_->session = session;
}

SurveySession* TransferFunctionEditor::session() const {
    return d_->session;
}

QUndoStack* TransferFunctionEditor::undoStack() const {
    return d_->undo;
}

QStringList TransferFunctionEditor::presetNames() const {
    QStringList names;
    for (const std::string& name : TransferFunction::presetNames())
        names << QString::fromStdString(name);
    return names;
}

bool TransferFunctionEditor::applyPreset(const QString& name) {
    if (!d_->session || !presetNames().contains(name)) return false;
    d_->dock->applyPreset(name);
    return true;
}

bool TransferFunctionEditor::saveTo(const QString& path) {
    d_->lastError = d_->session ? d_->dock->saveTo(path) : tr("No survey is open");
    return d_->lastError.isEmpty();
}

bool TransferFunctionEditor::loadFrom(const QString& path) {
    d_->lastError = d_->session ? d_->dock->loadFrom(path) : tr("No survey is open");
    return d_->lastError.isEmpty();
}

QString TransferFunctionEditor::lastError() const {
    return d_->lastError;
}

}  // namespace penumbra::ui
