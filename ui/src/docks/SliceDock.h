#pragma once

#include <QDockWidget>
#include "docks/SessionDock.h"

#include "views/SliceView.h"

class QLabel;
class QSlider;
class QSpinBox;
class QUndoStack;

namespace penumbra::ui {

// A dock holding one slice view and what moves through it: the slider, a go-to box (a line
// number, or a time or depth), the step of the arrow keys (PageUp/PageDown go 10 steps), the
// zoom level and a Fit button. How amplitudes are shown is the section display's (one setting
// for all three views, SectionDisplayDock).
//
// Moving the slice is navigation: it changes the session's position and never the undo history,
// which holds edits only (4 steps of browsing once took 5 Ctrl+Z to reach a transfer-function
// edit). Positions are still saved with the project's view.
class SliceDock : public SessionDock {
    Q_OBJECT
  public:
    // Made once; its body is made for each session (setSession; none: empty).
    SliceDock(SliceAxis axis, QUndoStack* undo, QWidget* parent = nullptr);
    void setSession(SurveySession* session) override;

    SliceView* view() const { return view_; }
    QSlider* slider() const { return slider_; }
    QSpinBox* goToBox() const { return goTo_; }  // in line numbers (or samples' Z)
    QSpinBox* stepBox() const { return step_; }  // in slices

  private:
    void moveTo(int index);
    void updateLabel();
    void updateZoom();

    SurveySession* session_ = nullptr;
    SliceAxis axis_;
    QUndoStack* undo_;
    SliceView* view_ = nullptr;
    QSlider* slider_ = nullptr;
    QLabel* label_ = nullptr;
    QSpinBox* goTo_ = nullptr;
    QSpinBox* step_ = nullptr;
    QLabel* zoom_ = nullptr;
};

}  // namespace penumbra::ui
