#pragma once

// Undoable edits: horizons, arbitrary lines, transfer functions and render parameters. Consecutive
// edits of one kind from one continuous gesture (dragging a slider or a control point) merge into a
// single undo step. Moving a slice is navigation, not an edit: it is never on the undo stack.
#include <QUndoCommand>

#include "penumbra/ui/SurveySession.h"

namespace penumbra::ui {

enum CommandId { kTransferFunctionEdit = 2, kRenderParamsEdit = 3, kLightEdit = 4 };

// A change of one horizon (picks, a track, hole filling, clearing, renaming): the whole horizon
// before and after, so that undo restores it exactly.
class EditHorizonCommand : public QUndoCommand {
  public:
    EditHorizonCommand(SurveySession* session, int index, Horizon before, Horizon after,
                       QString text)
        : session_(session), index_(index), before_(std::move(before)), after_(std::move(after)) {
        setText(text);
    }
    void undo() override { session_->setHorizon(index_, before_); }
    void redo() override { session_->setHorizon(index_, after_); }

  private:
    SurveySession* session_;
    int index_;
    Horizon before_, after_;
};

// A horizon added to or removed from the survey's list.
class AddHorizonCommand : public QUndoCommand {
  public:
    AddHorizonCommand(SurveySession* session, SurveySession::HorizonEntry entry, int index,
                      QString text, bool remove = false)
        : session_(session), entry_(std::move(entry)), index_(index), remove_(remove) {
        setText(text);
    }
    void undo() override { remove_ ? restore() : take(); }
    void redo() override { remove_ ? take() : restore(); }

  private:
    void restore() { index_ = session_->insertHorizon(entry_, index_); }
    void take() { entry_ = session_->takeHorizon(index_); }
    SurveySession* session_;
    SurveySession::HorizonEntry entry_;
    int index_;
    bool remove_;
};

// An arbitrary line added to or removed from the survey's list.
class AddLineCommand : public QUndoCommand {
  public:
    AddLineCommand(SurveySession* session, ArbitraryLine line, int index, QString text,
                   bool remove = false)
        : session_(session), line_(std::move(line)), index_(index), remove_(remove) {
        setText(text);
    }
    void undo() override { remove_ ? restore() : take(); }
    void redo() override { remove_ ? take() : restore(); }

  private:
    void restore() { index_ = session_->insertLine(line_, index_); }
    void take() { line_ = session_->takeLine(index_); }
    SurveySession* session_;
    ArbitraryLine line_;
    int index_;
    bool remove_;
};

// A line renamed or its nodes changed: the whole line before and after.
class EditLineCommand : public QUndoCommand {
  public:
    EditLineCommand(SurveySession* session, int index, ArbitraryLine before, ArbitraryLine after,
                    QString text)
        : session_(session), index_(index), before_(std::move(before)), after_(std::move(after)) {
        setText(text);
    }
    void undo() override { session_->setLine(index_, before_); }
    void redo() override { session_->setLine(index_, after_); }

  private:
    SurveySession* session_;
    int index_;
    ArbitraryLine before_, after_;
};

class EditTransferFunctionCommand : public QUndoCommand {
  public:
    EditTransferFunctionCommand(SurveySession* session, TransferFunction before,
                                TransferFunction after, QString text, int gesture);
    void undo() override { session_->setTransferFunction(before_); }
    void redo() override { session_->setTransferFunction(after_); }
    int id() const override { return kTransferFunctionEdit; }
    bool mergeWith(const QUndoCommand* other) override;

  private:
    SurveySession* session_;
    TransferFunction before_, after_;
    int gesture_;  // edits of one drag share it (0: never merges)
};

class EditRenderParamsCommand : public QUndoCommand {
  public:
    // Changes of one parameter in one gesture (the same non-zero `gesture`) merge.
    EditRenderParamsCommand(SurveySession* session, render::RenderParams before,
                            render::RenderParams after, QString text, int field, int gesture);
    void undo() override { session_->setRenderParams(before_); }
    void redo() override { session_->setRenderParams(after_); }
    int id() const override { return kRenderParamsEdit; }
    bool mergeWith(const QUndoCommand* other) override;

  private:
    SurveySession* session_;
    render::RenderParams before_, after_;
    int field_;
    int gesture_;  // 0: never merges
};

// The 3D view's light (SurveySession::setLight): the edits of one gesture (a drag of the sun, the
// steps of one spin box) merge into one entry.
class EditLightCommand : public QUndoCommand {
  public:
    EditLightCommand(SurveySession* session, ProjectLight before, ProjectLight after, QString text,
                     int gesture);
    void undo() override { session_->setLight(before_); }
    void redo() override { session_->setLight(after_); }
    int id() const override { return kLightEdit; }
    bool mergeWith(const QUndoCommand* other) override;

  private:
    SurveySession* session_;
    ProjectLight before_, after_;
    int gesture_;  // 0: never merges
};

}  // namespace penumbra::ui
