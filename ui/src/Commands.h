#pragma once

// Undoable edits: slice moves, transfer-function edits and render-parameter changes. Consecutive
// edits of one kind from one continuous gesture (dragging a slider or a control point) merge into
// a single undo step.
#include <QElapsedTimer>
#include <QUndoCommand>

#include "penumbra/ui/SurveySession.h"

namespace penumbra::ui {

enum CommandId { kSliceMove = 1, kTransferFunctionEdit = 2, kRenderParamsEdit = 3 };

class MoveSliceCommand : public QUndoCommand {
public:
    MoveSliceCommand(SurveySession* session, SliceAxis axis, int from, int to, bool merge);
    void undo() override { session_->setIndex(axis_, from_); }
    void redo() override { session_->setIndex(axis_, to_); }
    int id() const override { return kSliceMove; }
    bool mergeWith(const QUndoCommand* other) override;

private:
    SurveySession* session_;
    SliceAxis axis_;
    int from_, to_;
    bool merge_;
};

class EditTransferFunctionCommand : public QUndoCommand {
public:
    EditTransferFunctionCommand(SurveySession* session, TransferFunction before, TransferFunction after, QString text,
                                int gesture);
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
    EditRenderParamsCommand(SurveySession* session, render::RenderParams before, render::RenderParams after, QString text,
                            int field);
    void undo() override { session_->setRenderParams(before_); }
    void redo() override { session_->setRenderParams(after_); }
    int id() const override { return kRenderParamsEdit; }
    bool mergeWith(const QUndoCommand* other) override;

private:
    SurveySession* session_;
    render::RenderParams before_, after_;
    int field_;  // changes of the same parameter within a second (one gesture) merge
    QElapsedTimer since_;
};

}  // namespace penumbra::ui
