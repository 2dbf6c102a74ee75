#pragma once

// Work that the user waits for (an import, an attribute): run on a job runner's thread behind a
// window-modal progress dialog whose Cancel stops it, waiting in an event loop (the windows stay
// painted), not in a polling loop.
#include <QString>

#include <functional>

#include "penumbra/core/Progress.h"

class QWidget;

namespace penumbra::ui {

struct ModalJobResult {
    enum class Outcome { Done, Cancelled, Failed } outcome = Outcome::Failed;
    QString failure;  // Failed: the error's message
};

// `work` throws penumbra::Cancelled once its progress callback returns false. `progressed`, if
// given, sees each (throttled) progress step on the GUI thread.
ModalJobResult runModalJob(QWidget* parent, const QString& label,
                           std::function<void(const ProgressCallback&)> work,
                           const std::function<void(double)>& progressed = {});

}  // namespace penumbra::ui
