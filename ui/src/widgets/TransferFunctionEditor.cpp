#include "penumbra/ui/TransferFunctionEditor.h"

#include <QStringList>
#include <QUndoStack>

#include "commands/Commands.h"
#include "docks/TransferFunctionDock.h"
#include "penumbra/core/Error.h"
#include "penumbra/ui/SurveySession.h"
#include "widgets/EmbeddedDock.h"

namespace penumbra::ui {

struct TransferFunctionEditor::Impl {
    QUndoStack* undo = nullptr;
    TransferFunctionDock* dock = nullptr;
    SurveySession* session = nullptr;
    QString lastError;

    void push(const TransferFunction& tf, const QString& text) {
        if (tf == session->transferFunction()) return;
        undo->push(
            new EditTransferFunctionCommand(session, session->transferFunction(), tf, text, 0));
    }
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
    d_->push(TransferFunction::preset(name.toStdString(), d_->session->displayClip()),
             tr("Apply preset %1").arg(name));
    return true;
}

bool TransferFunctionEditor::saveTo(const QString& path) {
    d_->lastError.clear();
    if (!d_->session) return d_->lastError = tr("No survey is open"), false;
    try {
        saveTransferFunction(path.toStdString(), d_->session->transferFunction());
        return true;
    } catch (const Error& e) {
        d_->lastError = QString::fromStdString(e.what());
        return false;
    }
}

bool TransferFunctionEditor::loadFrom(const QString& path) {
    d_->lastError.clear();
    if (!d_->session) return d_->lastError = tr("No survey is open"), false;
    try {
        d_->push(loadTransferFunction(path.toStdString()), tr("Load transfer function"));
        return true;
    } catch (const Error& e) {
        d_->lastError = QString::fromStdString(e.what());
        return false;
    }
}

QString TransferFunctionEditor::lastError() const {
    return d_->lastError;
}

}  // namespace penumbra::ui
