#pragma once

#include <QDockWidget>
#include <QFrame>
#include <QScrollArea>
#include <QStyle>

namespace penumbra::ui {

// Gives a dock whose body is a form or a list of controls a body that scrolls. Without it the
// docks' combined minimum heights become the main window's (1199 px before this, 2026-12-16),
// which pushes the window, and the slice views along its bottom edge, off a 1080-pixel screen,
// let alone a 768-pixel laptop. The body still fills the dock when there is room, and the dock
// keeps the body's width, so that only a readout that grows later can need a horizontal bar.
inline void setScrollingBody(QDockWidget* dock, QWidget* body) {
    auto* scroll = new QScrollArea(dock);
    scroll->setObjectName(dock->objectName() + QStringLiteral("Scroll"));
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setWidgetResizable(true);
    scroll->setWidget(body);
    scroll->setMinimumWidth(body->minimumSizeHint().width() +
                            scroll->style()->pixelMetric(QStyle::PM_ScrollBarExtent));
    dock->setWidget(scroll);
}

// What every dock's setSession() does first: forget the old session (no connection from it to
// the dock survives) and delete the body made for it. The dock itself, its place in the window
// and its View-menu action stay; the caller then builds a body for `next`, or shows `empty`.
template <typename Session>
void clearSessionBody(QDockWidget* dock, Session*& current, Session* next) {
    if (current) QObject::disconnect(current, nullptr, dock, nullptr);
    if (QWidget* old = dock->widget()) {
        dock->setWidget(nullptr);
        delete old;
    }
    current = next;
}

}  // namespace penumbra::ui
