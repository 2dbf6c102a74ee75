#pragma once

#include "docks/SessionDock.h"
#include "views/LineView.h"

class QComboBox;
class QToolButton;
class QUndoStack;

namespace penumbra::ui {

// The arbitrary lines of the survey and the section along the chosen one (docs/lines.md): the
// list of lines, New (type or paste the nodes, IL XL or X Y), Import and Export (ASCII, one node
// a row), Rename and Remove, each an undoable edit; lines are drawn on the base map too
// (BaseMapDock's Draw Line).
class LineDock : public SessionDock {
    Q_OBJECT
  public:
    explicit LineDock(QUndoStack* undo, QWidget* parent = nullptr);
    void setSession(SurveySession* session) override;
    LineView* view() const { return view_; }
    QComboBox* lineChoice() const { return choice_; }

    // The dialogs' work, for the menus and the tests: each returns an error message, or empty.
    QString addLineFromText(const QString& name, const QString& nodes, LineColumns columns);
    QString importLine(const QString& path, LineColumns columns);
    QString exportActiveLine(const QString& path, LineColumns columns);
    void removeActiveLine();

  signals:
    void message(const QString& text);

  private:
    void refillChoice();
    void newLine();
    void importDialog();
    void exportDialog();
    void renameActive();
    SurveySession* session_ = nullptr;
    QUndoStack* undo_;
    LineView* view_ = nullptr;
    QComboBox* choice_ = nullptr;
    QToolButton *export_ = nullptr, *rename_ = nullptr, *remove_ = nullptr;
};

}  // namespace penumbra::ui
