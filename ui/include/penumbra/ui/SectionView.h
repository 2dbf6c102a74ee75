#pragma once

// One section of the survey as a widget a host drops into its own layout: the inline, crossline
// or time slice of the session it is given, with what moves through it (slider, go-to box, step,
// zoom, Fit) and, while the session's picking is on, the active horizon's seed picks. It is the
// workspace's section dock without the dock: the same view, the same keys and mouse.
#include <QWidget>

#include <memory>

#include "penumbra/ui/Export.h"
#include "penumbra/ui/SurveySession.h"

class QUndoStack;

namespace penumbra::ui {

class PENUMBRA_WIDGETS_EXPORT SectionView : public QWidget {
    Q_OBJECT
  public:
    /// A view of `axis`. Picks on it are undoable edits pushed to `undo` (the host's stack), or to
    /// a stack of the view's own when `undo` is null (undoStack()). Throws nothing.
    explicit SectionView(SliceAxis axis, QUndoStack* undo = nullptr, QWidget* parent = nullptr);
    ~SectionView() override;

    /// Shows `session` (not owned; null: an empty view). The session must outlive the view or
    /// be replaced first. Throws nothing.
    void setSession(SurveySession* session);
    /// The session shown, or null. Throws nothing.
    SurveySession* session() const;
    /// The axis given at construction. Throws nothing.
    SliceAxis axis() const;
    /// Where the view's edits go. Throws nothing.
    QUndoStack* undoStack() const;
    /// The section as it is drawn now (amplitudes, horizons, axes), the size of the view; null
    /// without a session. Throws nothing.
    QImage grabSection();

  signals:
    /// A line for the host's status bar (why a pick was refused, what a click did).
    void message(const QString& text);

  private:
    struct Impl;
    std::unique_ptr<Impl> d_;
};

}  // namespace penumbra::ui
