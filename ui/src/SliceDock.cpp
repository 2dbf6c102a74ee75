#include "SliceDock.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QSlider>
#include <QVBoxLayout>

namespace penumbra::ui {
namespace {

QString dockTitle(SliceAxis axis) {
    switch (axis) {
        case SliceAxis::Inline: return QObject::tr("Inline");
        case SliceAxis::Crossline: return QObject::tr("Crossline");
        case SliceAxis::Time: return QObject::tr("Time slice");
    }
    return {};
}

}  // namespace

SliceDock::SliceDock(SurveySession* session, SliceAxis axis, QWidget* parent)
    : QDockWidget(dockTitle(axis), parent), session_(session), axis_(axis) {
    setObjectName(QStringLiteral("%1Dock").arg(axisName(axis)));
    auto* body = new QWidget(this);
    auto* layout = new QVBoxLayout(body);
    layout->setContentsMargins(2, 2, 2, 2);
    view_ = new SliceView(session, axis, body);
    layout->addWidget(view_, 1);
    auto* row = new QHBoxLayout;
    label_ = new QLabel(body);
    label_->setMinimumWidth(110);
    slider_ = new QSlider(Qt::Horizontal, body);
    slider_->setObjectName(QStringLiteral("%1Slider").arg(axisName(axis)));
    slider_->setRange(0, session->count(axis) - 1);
    slider_->setValue(session->index(axis));
    slider_->setPageStep(10);
    row->addWidget(label_);
    row->addWidget(slider_, 1);
    layout->addLayout(row);
    setWidget(body);

    connect(slider_, &QSlider::valueChanged, this, [this](int value) { session_->setIndex(axis_, value); });
    connect(session_, &SurveySession::positionChanged, this, [this](SliceAxis changed, int index) {
        if (changed != axis_) return;
        if (slider_->value() != index) slider_->setValue(index);
        updateLabel();
    });
    updateLabel();
}

void SliceDock::updateLabel() {
    const Survey& s = session_->survey();
    const int index = session_->index(axis_);
    switch (axis_) {
        case SliceAxis::Inline: label_->setText(tr("IL %1").arg(s.inlines.lineAt(index))); break;
        case SliceAxis::Crossline: label_->setText(tr("XL %1").arg(s.crosslines.lineAt(index))); break;
        case SliceAxis::Time:
            label_->setText(tr("%1 %2").arg(s.z.valueAt(index)).arg(QString::fromLatin1(toString(s.z.unit))));
            break;
    }
}

}  // namespace penumbra::ui
