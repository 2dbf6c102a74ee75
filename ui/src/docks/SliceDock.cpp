#include "docks/SliceDock.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSlider>
#include <QUndoStack>
#include <QVBoxLayout>

#include "commands/Commands.h"
#include "docks/DockBody.h"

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
    : QDockWidget(dockTitle(axis), parent), axis_(axis), undo_(undo) {
    setObjectName(QStringLiteral("%1Dock").arg(axisName(axis)));
}

void SliceDock::setSession(SurveySession* session) {
    clearSessionBody(this, session_, session);
    view_ = nullptr;
    if (!session_) return;
    const SliceAxis axis = axis_;
    auto* body = new QWidget(this);
    auto* layout = new QVBoxLayout(body);
    layout->setContentsMargins(2, 2, 2, 2);
    view_ = new SliceView(session_, axis, body);
    layout->addWidget(view_, 1);
    auto* row = new QHBoxLayout;
    label_ = new QLabel(body);
    label_->setMinimumWidth(96);
    slider_ = new QSlider(Qt::Horizontal, body);
    slider_->setObjectName(QStringLiteral("%1Slider").arg(axisName(axis)));
    slider_->setRange(0, session_->count(axis) - 1);
    slider_->setValue(session_->index(axis));
    slider_->setPageStep(10);
    colormap_ = new QComboBox(body);
    colormap_->setObjectName(QStringLiteral("%1Colormap").arg(axisName(axis)));
    colormap_->addItems({tr("Seismic"), tr("Gray")});
    colormap_->setToolTip(tr("Colormap"));
    clip_ = new QDoubleSpinBox(body);
    clip_->setObjectName(QStringLiteral("%1Clip").arg(axisName(axis)));
    clip_->setRange(0.0, 49.0);
    clip_->setDecimals(2);
    clip_->setSingleStep(0.25);
    clip_->setValue(0.5);
    clip_->setSuffix(QStringLiteral(" %"));
    clip_->setToolTip(tr("Symmetric clip at this percentile of the amplitudes (and 100 − it)"));
    row->addWidget(label_);
    row->addWidget(slider_, 1);
    row->addWidget(colormap_);
    row->addWidget(clip_);
    layout->addLayout(row);
    setWidget(body);

    connect(slider_, &QSlider::valueChanged, this, [this](int value) {
        if (value != session_->index(axis_)) moveTo(value, slider_->isSliderDown());
    });
    connect(view_, &SliceView::stepRequested, this,
            [this](int delta) { moveTo(session_->index(axis_) + delta, false); });
    connect(view_, &SliceView::horizonEdited, this,
            [this](int index, const Horizon& before, const QString& text) {
                undo_->push(new EditHorizonCommand(session_, index, before,
                                                   session_->horizon(index), text));
            });
    connect(colormap_, &QComboBox::currentIndexChanged, this, [this](int index) {
        view_->setColormap(index == 0 ? SliceView::Colormap::Seismic : SliceView::Colormap::Gray);
    });
    connect(clip_, &QDoubleSpinBox::valueChanged, view_, &SliceView::setClipPercentile);
    connect(session_, &SurveySession::positionChanged, this, [this](SliceAxis changed, int index) {
        if (changed != axis_) return;
        if (slider_->value() != index) slider_->setValue(index);
        updateLabel();
    });
    updateLabel();
}

void SliceDock::moveTo(int index, bool merge) {
    index = std::clamp(index, 0, session_->count(axis_) - 1);
    const int from = session_->index(axis_);
    if (index == from) return;
    undo_->push(new MoveSliceCommand(session_, axis_, from, index, merge));
}

void SliceDock::updateLabel() {
    const Survey& s = session_->survey();
    const int index = session_->index(axis_);
    switch (axis_) {
        case SliceAxis::Inline:
            label_->setText(tr("IL %1").arg(s.inlines.lineAt(index)));
            break;
        case SliceAxis::Crossline:
            label_->setText(tr("XL %1").arg(s.crosslines.lineAt(index)));
            break;
        case SliceAxis::Time:
            label_->setText(
                tr("%1 %2").arg(s.z.valueAt(index)).arg(QString::fromLatin1(toString(s.z.unit))));
            break;
    }
}

}  // namespace penumbra::ui
