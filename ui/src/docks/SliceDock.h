#pragma once

#include <QDockWidget>

#include "views/SliceView.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QSlider;
class QUndoStack;

namespace penumbra::ui {

// A dock holding one slice view, the slider that moves its slice, and its colormap and clip.
// Every slice move (slider or keys) is an undoable command; a slider drag is one undo step.
class SliceDock : public QDockWidget {
    Q_OBJECT
  public:
    SliceDock(SurveySession* session, SliceAxis axis, QUndoStack* undo, QWidget* parent = nullptr);

    SliceView* view() const { return view_; }
    QSlider* slider() const { return slider_; }
    QComboBox* colormapBox() const { return colormap_; }
    QDoubleSpinBox* clipBox() const { return clip_; }

  private:
    void moveTo(int index, bool merge);
    void updateLabel();

    SurveySession* session_;
    SliceAxis axis_;
    QUndoStack* undo_;
    SliceView* view_;
    QSlider* slider_;
    QLabel* label_;
    QComboBox* colormap_;
    QDoubleSpinBox* clip_;
};

}  // namespace penumbra::ui
