#pragma once

#include <QObject>

class QMainWindow;
class QWidget;

namespace penumbra::ui {

// The wheel over a dock scrolls it; it never changes a combo box or spin box that the pointer
// happens to cross. Such controls of the window's docks take the wheel only once they have focus
// (a click or Tab), and the wheel does not give it to them. Installed on the application, so
// that it covers the controls that each session's dock bodies make.
class DockWheelGuard : public QObject {
  public:
    explicit DockWheelGuard(QMainWindow* window);
    ~DockWheelGuard() override;

  protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

  private:
    bool guards(const QWidget* widget) const;
    QMainWindow* window_;
};

}  // namespace penumbra::ui
