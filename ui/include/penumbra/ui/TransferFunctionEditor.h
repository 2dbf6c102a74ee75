#pragma once

// The transfer-function editor as a widget a host drops into its own layout: the data's
// histogram behind the opacity curve and the colour strip (drag a point to move it, click to add
// one, right-click to remove it, double-click a colour point to pick its colour), the presets,
// the value range, and the table of points. Every edit is an undoable command that changes the
// session's transfer function, so every view of the session follows it.
#include <QWidget>

#include <memory>

#include "penumbra/ui/Export.h"

class QUndoStack;

namespace penumbra::ui {

class SurveySession;

class PENUMBRA_WIDGETS_EXPORT TransferFunctionEditor : public QWidget {
    Q_OBJECT
  public:
    /// Edits go to `undo` (the host's stack), or to a stack of the editor's own when `undo` is
    /// null (undoStack()). Throws nothing.
    explicit TransferFunctionEditor(QUndoStack* undo = nullptr, QWidget* parent = nullptr);
    ~TransferFunctionEditor() override;

    /// Edits `session`'s transfer function (not owned; null: an empty editor). The session must
    /// outlive the editor or be replaced first. Throws nothing.
    void setSession(SurveySession* session);
    /// The session edited, or null. Throws nothing.
    SurveySession* session() const;
    /// Where the editor's edits go. Throws nothing.
    QUndoStack* undoStack() const;
    /// The presets offered, by name, and choosing one (an undoable edit); false for a name that
    /// is not one or without a session. Throw nothing.
    QStringList presetNames() const;
    bool applyPreset(const QString& name);
    /// Saves the session's transfer function to a JSON file / loads one as an undoable edit.
    /// False when there is no session or the file cannot be written or read, with the reason in
    /// lastError() (the host decides how to show it). Throw nothing.
    bool saveTo(const QString& path);
    bool loadFrom(const QString& path);
    /// Why the last saveTo or loadFrom failed (empty after a success). Throws nothing.
    QString lastError() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> d_;
};

}  // namespace penumbra::ui
