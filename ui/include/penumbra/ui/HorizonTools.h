#pragma once

// The horizon tools as a widget a host drops into its own layout: the session's horizons (name,
// colour, shown, coverage), new and delete, seed picking (pickAction(): picks are made on the
// inline and crossline sections, SectionView), the auto-tracker with its parameters, run in the
// background with progress and cancel, hole filling, ASCII and .vtp import and export, and how
// surfaces are coloured in 3D. Every edit is an undoable command.
#include <QWidget>

#include <memory>

#include "penumbra/ui/Export.h"

class QAction;
class QUndoStack;

namespace penumbra::ui {

class SurveySession;

class PENUMBRA_WIDGETS_EXPORT HorizonTools : public QWidget {
    Q_OBJECT
  public:
    /// Edits go to `undo` (the host's stack), or to a stack of the widget's own when `undo` is
    /// null (undoStack()). Throws nothing.
    explicit HorizonTools(QUndoStack* undo = nullptr, QWidget* parent = nullptr);
    /// Cancels a tracking run in progress and waits for it. Throws nothing.
    ~HorizonTools() override;

    /// Works on `session` (not owned; null: an empty widget); a tracking run on the old session
    /// is cancelled first. The session must outlive the widget or be replaced first. Throws
    /// nothing.
    void setSession(SurveySession* session);
    /// The session worked on, or null. Throws nothing.
    SurveySession* session() const;
    /// Where the widget's edits go. Throws nothing.
    QUndoStack* undoStack() const;
    /// Seed picking on and off (checkable; Ctrl+K where the host adds it to a menu). Turning it
    /// on without an active horizon makes a new one. Throws nothing.
    QAction* pickAction() const;

    /// A new empty horizon, made active (an undoable edit). Throws nothing.
    void newHorizon();
    /// Tracks the active horizon from its seeds in the background; trackingFinished says how it
    /// ended, message why it stopped. Throws nothing.
    void track();
    /// Whether a tracking run is in progress. Throws nothing.
    bool tracking() const;
    /// Stops a tracking run; the horizon keeps what was tracked before it started. Throws
    /// nothing.
    void cancelTracking();
    /// Imports an ASCII horizon file (IL XL Z per line) as a new horizon; false, with the reason
    /// in a message, when it cannot be read. Throws nothing.
    bool importText(const QString& path);
    /// Exports horizon `index` to an ASCII (.txt, .dat, .xyz) or VTK (.vtp) file; false, with the
    /// reason in a message, when it cannot be written. Throws nothing.
    bool exportFile(const QString& path, int index);

  signals:
    /// A line for the host's status bar.
    void message(const QString& text);
    /// A tracking run ended: completed (true) or cancelled or failed (false).
    void trackingFinished(bool ok);

  private:
    struct Impl;
    std::unique_ptr<Impl> d_;
};

}  // namespace penumbra::ui
