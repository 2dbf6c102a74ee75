#include "commands/Commands.h"

namespace penumbra::ui {

EditTransferFunctionCommand::EditTransferFunctionCommand(SurveySession* session,
                                                         TransferFunction before,
                                                         TransferFunction after, QString text,
                                                         int gesture)
    : session_(session), before_(std::move(before)), after_(std::move(after)), gesture_(gesture) {
    setText(text);
}

bool EditTransferFunctionCommand::mergeWith(const QUndoCommand* other) {
    const auto* o = static_cast<const EditTransferFunctionCommand*>(other);
    if (gesture_ == 0 || o->gesture_ != gesture_) return false;
    after_ = o->after_;
    return true;
}

EditRenderParamsCommand::EditRenderParamsCommand(SurveySession* session,
                                                 render::RenderParams before,
                                                 render::RenderParams after, QString text,
                                                 int field, int gesture)
    : session_(session), before_(before), after_(after), field_(field), gesture_(gesture) {
    setText(text);
}

bool EditRenderParamsCommand::mergeWith(const QUndoCommand* other) {
    const auto* o = static_cast<const EditRenderParamsCommand*>(other);
    if (gesture_ == 0 || o->gesture_ != gesture_ || o->field_ != field_) return false;
    after_ = o->after_;
    return true;
}

EditLightCommand::EditLightCommand(SurveySession* session, ProjectLight before, ProjectLight after,
                                   QString text, int gesture)
    : session_(session), before_(before), after_(after), gesture_(gesture) {
    setText(text);
}

bool EditLightCommand::mergeWith(const QUndoCommand* other) {
    const auto* o = static_cast<const EditLightCommand*>(other);
    if (gesture_ == 0 || o->gesture_ != gesture_) return false;
    after_ = o->after_;
    return true;
}

}  // namespace penumbra::ui
