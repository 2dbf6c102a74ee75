#include "docks/SliceDock.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>

#include <cmath>

#include "commands/Commands.h"
#include "docks/DockBody.h"
#include "models/AxisTicks.h"

namespace penumbra::ui {
namespace {

QString dockTitle(SliceAxis axis) {
    switch (axis) {
        case SliceAxis::Inline:
            return QObject::tr("Inline");
        case SliceAxis::Crossline:
            return QObject::tr("Crossline");
        case SliceAxis::Time:
            return QObject::tr("Time slice");
    }
    return {};
}

}  // namespace

SliceDock::SliceDock(SliceAxis axis, QUndoStack* undo, QWidget* parent)
    : SessionDock(dockTitle(axis), parent), axis_(axis), undo_(undo) {
    setObjectName(QStringLiteral("%1Dock").arg(axisName(axis)));
}

void SliceDock::setSession(SurveySession* session) {
    clearSessionBody(this, session_, session);
    view_ = nullptr;
    if (!session_) return;
    const SliceAxis axis = axis_;
    const QString name = QString::fromLatin1(axisName(axis));
    auto* body = new QWidget(this);
    auto* layout = new QVBoxLayout(body);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->setSpacing(2);
    view_ = new SliceView(session_, axis, body);
    layout->addWidget(view_, 1);
    auto* row = new QHBoxLayout;
    label_ = new QLabel(body);
    label_->setMinimumWidth(label_->fontMetrics().horizontalAdvance(QStringLiteral("XL 00000")));
    slider_ = new QSlider(Qt::Horizontal, body);
    slider_->setObjectName(name + QStringLiteral("Slider"));
    slider_->setRange(0, session_->count(axis) - 1);
    slider_->setValue(session_->index(axis));
    slider_->setPageStep(10);
    slider_->setMinimumWidth(100);  // never a bare handle, however narrow the dock
    const AxisValues numbers = axisValues(session_->survey(), axis);
    goTo_ = new QSpinBox(body);
    goTo_->setObjectName(name + QStringLiteral("GoTo"));
    goTo_->setRange(std::min(numbers.numberAt(0), numbers.numberAt(numbers.count - 1)),
                    std::max(numbers.numberAt(0), numbers.numberAt(numbers.count - 1)));
    goTo_->setSingleStep(std::max(1, static_cast<int>(std::lround(std::abs(numbers.step)))));
    goTo_->setKeyboardTracking(false);  // goes when typing ends, not at each digit
    goTo_->setToolTip(
        axis == SliceAxis::Time
            ? tr("Go to this %1").arg(QString::fromLatin1(toString(session_->survey().z.unit)))
            : tr("Go to this line number"));
    step_ = new QSpinBox(body);
    step_->setObjectName(name + QStringLiteral("Step"));
    step_->setRange(1, std::max(1, session_->count(axis) - 1));
    step_->setPrefix(tr("step "));
    step_->setToolTip(tr("Slices per Up/Down key; PageUp/PageDown go 10 steps"));
    zoom_ = new QLabel(tr("100 %"), body);
    zoom_->setObjectName(name + QStringLiteral("Zoom"));
    zoom_->setToolTip(tr("Zoom (the wheel over the slice zooms about the mouse)"));
    zoom_->setMinimumWidth(zoom_->fontMetrics().horizontalAdvance(QStringLiteral("6400 %")));
    zoom_->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
    auto* fit = new QToolButton(body);
    fit->setObjectName(name + QStringLiteral("Fit"));
    fit->setText(tr("Fit"));
    fit->setToolTip(tr("Show the whole slice (Double-click on the slice does the same)"));
    row->addWidget(label_);
    row->addWidget(slider_, 1);
    row->addWidget(goTo_);
    row->addWidget(step_);
    row->addWidget(zoom_);
    row->addWidget(fit);
    layout->addLayout(row);
    setWidget(body);

    connect(slider_, &QSlider::valueChanged, this, [this](int value) {
        if (value != session_->index(axis_)) moveTo(value);
    });
    connect(goTo_, &QSpinBox::valueChanged, this,
            [this](int number) { moveTo(axisValues(session_->survey(), axis_).indexOf(number)); });
    connect(view_, &SliceView::stepRequested, this, [this](int delta) {
        // ±1 and ±10 steps of the chosen size; Home and End go to the ends whatever the step.
        const int steps =
            std::abs(delta) == 1 || std::abs(delta) == 10 ? delta * step_->value() : delta;
        moveTo(session_->index(axis_) + steps);
    });
    connect(view_, &SliceView::horizonEdited, this,
            [this](int index, const Horizon& before, const QString& text) {
                undo_->push(new EditHorizonCommand(session_, index, before,
                                                   session_->horizon(index), text));
            });
    connect(fit, &QToolButton::clicked, view_, &SliceView::fit);
    connect(view_, &SliceView::zoomChanged, this, &SliceDock::updateZoom);
    connect(session_, &SurveySession::sectionDisplayChanged, this, &SliceDock::updateZoom);
    connect(session_, &SurveySession::positionChanged, this, [this](SliceAxis changed, int index) {
        if (changed != axis_) return;
        if (slider_->value() != index) slider_->setValue(index);
        updateLabel();
    });
    updateLabel();
}

void SliceDock::moveTo(int index) {
    session_->setIndex(axis_, std::clamp(index, 0, session_->count(axis_) - 1));
}

void SliceDock::updateZoom() {
    // At a fixed scale, the scale itself (the wheel zooms it too); else the zoom over the fit.
    const double zoom = view_->zoom();
    const SectionDisplay& d = session_->sectionDisplay();
    if (d.fixedScale && axis_ != SliceAxis::Time) {
        zoom_->setText(tr("%1 tr/cm, %2 %3/cm")
                           .arg(d.tracesPerCm / zoom, 0, 'g', 3)
                           .arg(d.zPerCm / zoom, 0, 'g', 3)
                           .arg(QString::fromLatin1(toString(session_->survey().z.unit))));
        return;
    }
    zoom_->setText(tr("%1 %").arg(std::lround(zoom * 100)));
}

void SliceDock::updateLabel() {
    const Survey& s = session_->survey();
    const int index = session_->index(axis_);
    const AxisValues numbers = axisValues(s, axis_);
    {
        const QSignalBlocker quiet(goTo_);
        goTo_->setValue(numbers.numberAt(index));
    }
    switch (axis_) {
        case SliceAxis::Inline:
            label_->setText(tr("IL %1").arg(numbers.numberAt(index)));
            break;
        case SliceAxis::Crossline:
            label_->setText(tr("XL %1").arg(numbers.numberAt(index)));
            break;
        case SliceAxis::Time:
            label_->setText(
                tr("%1 %2").arg(s.z.valueAt(index)).arg(QString::fromLatin1(toString(s.z.unit))));
            break;
    }
}

}  // namespace penumbra::ui
