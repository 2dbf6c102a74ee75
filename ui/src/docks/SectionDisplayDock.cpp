#include "docks/SectionDisplayDock.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QSignalBlocker>

#include <algorithm>
#include <cmath>

#include "docks/DockBody.h"
#include "penumbra/tf/Colormaps.h"
#include "penumbra/ui/SurveySession.h"

namespace penumbra::ui {

SectionDisplayDock::SectionDisplayDock(QWidget* parent)
    : SessionDock(tr("Section display"), parent) {
    setObjectName(QStringLiteral("sectionDisplayDock"));
}

void SectionDisplayDock::setSession(SurveySession* session) {
    clearSessionBody(this, session_, session);
    if (!session_) return;
    auto* body = new QWidget(this);
    auto* form = new QFormLayout(body);
    colormap_ = new QComboBox(body);
    colormap_->setObjectName(QStringLiteral("sectionColormap"));
    for (SeismicColormap map : allColormaps())
        colormap_->addItem(QString::fromUtf8(colormapTitle(map)), static_cast<int>(map));
    clipMode_ = new QComboBox(body);
    clipMode_->setObjectName(QStringLiteral("sectionClipMode"));
    clipMode_->addItems({tr("Percentile"), tr("± amplitude")});
    clip_ = new QDoubleSpinBox(body);
    clip_->setObjectName(QStringLiteral("sectionClip"));
    clip_->setKeyboardTracking(false);
    polarity_ = new QCheckBox(tr("Reverse polarity"), body);
    polarity_->setObjectName(QStringLiteral("sectionPolarity"));
    mode_ = new QComboBox(body);
    mode_->setObjectName(QStringLiteral("sectionMode"));
    mode_->addItems({tr("Variable density"), tr("Wiggle"), tr("Wiggle + variable density")});
    orientation_ = new QComboBox(body);
    orientation_->setObjectName(QStringLiteral("timeSliceOrientation"));
    orientation_->addItems({tr("Map: north up, as the base map"), tr("Line grid: inlines down")});
    grid_ = new QCheckBox(tr("Line and Z grid"), body);
    grid_->setObjectName(QStringLiteral("sectionGrid"));
    scale_ = new QComboBox(body);
    scale_->setObjectName(QStringLiteral("sectionScale"));
    scale_->addItems({tr("Fit to the view"), tr("Fixed")});
    const QString unit = QString::fromLatin1(toString(session_->survey().z.unit));
    tracesPerCm_ = new QDoubleSpinBox(body);
    tracesPerCm_->setObjectName(QStringLiteral("tracesPerCm"));
    tracesPerCm_->setRange(0.5, 1000.0);
    tracesPerCm_->setDecimals(1);
    tracesPerCm_->setSuffix(tr(" traces/cm"));
    tracesPerCm_->setKeyboardTracking(false);
    zPerCm_ = new QDoubleSpinBox(body);
    zPerCm_->setObjectName(QStringLiteral("zPerCm"));
    zPerCm_->setRange(1.0, 100000.0);
    zPerCm_->setDecimals(0);
    zPerCm_->setSuffix(QStringLiteral(" %1/cm").arg(unit));
    zPerCm_->setKeyboardTracking(false);
    form->addRow(tr("Colour map"), colormap_);
    form->addRow(tr("Clip"), clipMode_);
    form->addRow(QString(), clip_);
    form->addRow(QString(), polarity_);
    form->addRow(tr("Inline, crossline"), mode_);
    form->addRow(tr("Time slice"), orientation_);
    form->addRow(QString(), grid_);
    form->addRow(tr("Scale"), scale_);
    form->addRow(QString(), tracesPerCm_);
    form->addRow(QString(), zPerCm_);
    setScrollingBody(this, body);

    for (QComboBox* box : {colormap_, clipMode_, mode_, orientation_, scale_})
        connect(box, &QComboBox::currentIndexChanged, this, [this] { storeSetting(); });
    for (QDoubleSpinBox* box : {clip_, tracesPerCm_, zPerCm_})
        connect(box, &QDoubleSpinBox::valueChanged, this, [this] { storeSetting(); });
    for (QCheckBox* box : {polarity_, grid_})
        connect(box, &QCheckBox::toggled, this, [this] { storeSetting(); });
    connect(session_, &SurveySession::sectionDisplayChanged, this,
            &SectionDisplayDock::showSetting);
    showSetting();
}

void SectionDisplayDock::showSetting() {
    const SectionDisplay& d = session_->sectionDisplay();
    syncing_ = true;
    colormap_->setCurrentIndex(colormap_->findData(static_cast<int>(d.colormap)));
    clipMode_->setCurrentIndex(d.clipMode == ClipMode::Percentile ? 0 : 1);
    if (d.clipMode == ClipMode::Percentile) {
        clip_->setRange(0.0, 49.0);
        clip_->setDecimals(2);
        clip_->setSingleStep(0.25);
        clip_->setSuffix(QStringLiteral(" %"));
        clip_->setToolTip(tr("Symmetric clip at this percentile of the amplitudes (and 100 − it)"));
        clip_->setValue(d.clipPercentile);
    } else {
        // Up to ten times the data's largest amplitude, in steps of a hundredth of the clip.
        const double largest =
            std::max(std::abs(session_->statistics().min), std::abs(session_->statistics().max));
        const double clip = session_->sectionClip();
        clip_->setRange(0.0, std::max(largest, clip) * 10.0);
        clip_->setDecimals(clip < 10.0 ? 4 : 1);
        clip_->setSingleStep(clip / 100.0);
        clip_->setSuffix(QString());
        clip_->setToolTip(tr("The colour map spans ± this amplitude"));
        clip_->setValue(clip);
    }
    polarity_->setChecked(d.polarityReversed);
    mode_->setCurrentIndex(static_cast<int>(d.mode));
    orientation_->setCurrentIndex(d.timeSliceOrientation == TimeSliceOrientation::Map ? 0 : 1);
    grid_->setChecked(d.grid);
    scale_->setCurrentIndex(d.fixedScale ? 1 : 0);
    tracesPerCm_->setValue(d.tracesPerCm);
    zPerCm_->setValue(d.zPerCm);
    tracesPerCm_->setEnabled(d.fixedScale);
    zPerCm_->setEnabled(d.fixedScale);
    syncing_ = false;
}

void SectionDisplayDock::storeSetting() {
    if (syncing_) return;
    SectionDisplay d = session_->sectionDisplay();
    d.colormap = static_cast<SeismicColormap>(colormap_->currentData().toInt());
    const ClipMode mode =
        clipMode_->currentIndex() == 0 ? ClipMode::Percentile : ClipMode::Amplitude;
    if (mode != d.clipMode) {
        // Switching keeps the picture: the amplitude mode starts at the percentile's amplitude.
        if (mode == ClipMode::Amplitude) d.clipAmplitude = session_->sectionClip();
        d.clipMode = mode;
    } else if (mode == ClipMode::Percentile) {
        d.clipPercentile = clip_->value();
    } else if (clip_->value() > 0.0) {
        d.clipAmplitude = clip_->value();
    }
    d.polarityReversed = polarity_->isChecked();
    d.mode = static_cast<SectionMode>(mode_->currentIndex());
    d.timeSliceOrientation =
        orientation_->currentIndex() == 0 ? TimeSliceOrientation::Map : TimeSliceOrientation::Lines;
    d.grid = grid_->isChecked();
    d.fixedScale = scale_->currentIndex() == 1;
    d.tracesPerCm = tracesPerCm_->value();
    d.zPerCm = zPerCm_->value();
    session_->setSectionDisplay(d);
}

}  // namespace penumbra::ui
