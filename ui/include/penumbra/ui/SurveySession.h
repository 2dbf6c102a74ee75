#pragma once

#include <QObject>

#include "penumbra/seismic/Dataset.h"

namespace penumbra::ui {

enum class SliceAxis { Inline = 0, Crossline = 1, Time = 2 };
const char* axisName(SliceAxis axis);

// The open survey and the interpreter's current position in it (0-based inline, crossline and
// sample indices). Every view observes this one object, so that they stay in step.
class SurveySession : public QObject {
    Q_OBJECT
public:
    explicit SurveySession(Dataset dataset, QObject* parent = nullptr);

    const Dataset& dataset() const { return dataset_; }
    const Survey& survey() const { return dataset_.survey; }
    const Volume& volume() const { return dataset_.volume; }
    const VolumeStatistics& statistics() const { return dataset_.info.statistics; }

    int index(SliceAxis axis) const { return position_[static_cast<int>(axis)]; }
    int count(SliceAxis axis) const;
    void setIndex(SliceAxis axis, int index);

    // Symmetric amplitude clip for display: max(|P0.5|, |P99.5|), i.e. 0.5 % percentile clipping.
    double displayClip() const { return displayClip_; }

signals:
    void positionChanged(penumbra::ui::SliceAxis axis, int index);

private:
    Dataset dataset_;
    int position_[3] = {0, 0, 0};
    double displayClip_ = 1.0;
};

}  // namespace penumbra::ui
