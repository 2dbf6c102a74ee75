#pragma once

#include <QDockWidget>

namespace penumbra::ui {

class SurveySession;

// The dock contract, as in Qt's dockwidgets example and Hotspot: a dock is made once, with its
// place in the window and its View-menu action; a body is built for each session it is handed
// (setSession; none: an empty dock), so that a new survey neither rebuilds the window nor moves
// its docks. The window lists its docks in one place (MainWindow::createDocks) and hands every one
// the session there.
class SessionDock : public QDockWidget {
    Q_OBJECT
  public:
    using QDockWidget::QDockWidget;
    // First forgets the old session (clearSessionBody, DockBody.h): no connection from it survives.
    virtual void setSession(SurveySession* session) = 0;
};

}  // namespace penumbra::ui
