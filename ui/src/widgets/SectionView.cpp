#include "penumbra/ui/SectionView.h"

#include <QUndoStack>

#include "docks/SliceDock.h"
#include "widgets/EmbeddedDock.h"

namespace penumbra::ui {

struct SectionView::Impl {
    QUndoStack* undo = nullptr;
    SliceAxis axis;
    SliceDock* dock = nullptr;
    SurveySession* session = nullptr;
};

SectionView::SectionView(SliceAxis axis, QUndoStack* undo, QWidget* parent)
    : QWidget(parent), d_(new Impl) {
    d_->undo = undo ? undo : new QUndoStack(this);
    d_->axis = axis;
    d_->dock = embedDock(this, new SliceDock(axis, d_->undo, this));
}

SectionView::~SectionView() {
    d_->dock->setSession(nullptr);
}

void SectionView::setSession(SurveySession* session) {
    d_->dock->setSession(session);
    d_->session = session;
    if (SliceView* view = d_->dock->view())
        connect(view, &SliceView::message, this, &SectionView::message);
}

SurveySession* SectionView::session() const {
    return d_->session;
}

SliceAxis SectionView::axis() const {
    return d_->axis;
}

QUndoStack* SectionView::undoStack() const {
    return d_->undo;
}

QImage SectionView::grabSection() {
    SliceView* view = d_->dock->view();
    return view ? view->grab().toImage() : QImage();
}

}  // namespace penumbra::ui
