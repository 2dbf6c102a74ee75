#include "docks/DockWheelGuard.h"

#include <QAbstractSpinBox>
#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QEvent>
#include <QMainWindow>

namespace penumbra::ui {

DockWheelGuard::DockWheelGuard(QMainWindow* window) : QObject(window), window_(window) {
    qApp->installEventFilter(this);
}

DockWheelGuard::~DockWheelGuard() {
    qApp->removeEventFilter(this);
}

bool DockWheelGuard::guards(const QWidget* widget) const {
    if (!qobject_cast<const QComboBox*>(widget) && !qobject_cast<const QAbstractSpinBox*>(widget))
        return false;
    for (const QWidget* w = widget->parentWidget(); w; w = w->parentWidget())
        if (qobject_cast<const QDockWidget*>(w)) return w->parentWidget() == window_;
    return false;
}

bool DockWheelGuard::eventFilter(QObject* watched, QEvent* event) {
    const QEvent::Type type = event->type();
    if (type != QEvent::Polish && type != QEvent::Wheel) return false;
    auto* widget = qobject_cast<QWidget*>(watched);
    if (!widget || !guards(widget)) return false;
    if (type == QEvent::Polish) {
        // QApplication gives wheel-focus widgets focus before any filter sees the wheel.
        if (widget->focusPolicy() == Qt::WheelFocus) widget->setFocusPolicy(Qt::StrongFocus);
        return false;
    }
    if (widget->hasFocus()) return false;
    // Ignored and filtered: QApplication offers the wheel to the parents (the dock's scroll area).
    event->ignore();
    return true;
}

}  // namespace penumbra::ui
