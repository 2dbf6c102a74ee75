#pragma once

#include <QDockWidget>
#include <QVBoxLayout>
#include <QWidget>

namespace penumbra::ui {

// The SDK's widgets (SectionView, TransferFunctionEditor, HorizonTools) are the workspace's docks
// without the dock: the dock, made once and handed each session (SessionDock), lives inside the
// widget as a plain child with no title bar and nothing to float, close or move, so that what a
// host embeds is exactly what the workspace shows.
template <typename Dock>
Dock* embedDock(QWidget* owner, Dock* dock) {
    dock->setFeatures(QDockWidget::NoDockWidgetFeatures);
    dock->setTitleBarWidget(new QWidget(dock));
    auto* layout = new QVBoxLayout(owner);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(dock);
    return dock;
}

}  // namespace penumbra::ui
