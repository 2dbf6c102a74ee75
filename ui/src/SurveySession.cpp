#include "penumbra/ui/SurveySession.h"

#include <algorithm>
#include <cmath>

namespace penumbra::ui {

const char* axisName(SliceAxis axis) {
    switch (axis) {
        case SliceAxis::Inline: return "inline";
        case SliceAxis::Crossline: return "crossline";
        case SliceAxis::Time: return "time";
    }
    return "";
}

SurveySession::SurveySession(Dataset dataset, QObject* parent) : QObject(parent), dataset_(std::move(dataset)) {
    const VolumeShape s = dataset_.volume.shape();
    position_[0] = static_cast<int>(s.inlines / 2);
    position_[1] = static_cast<int>(s.crosslines / 2);
    position_[2] = static_cast<int>(s.samples / 2);
    const auto& stats = dataset_.info.statistics;
    displayClip_ = std::max(std::abs(stats.percentile(0.5)), std::abs(stats.percentile(99.5)));
    if (!(displayClip_ > 0.0)) displayClip_ = std::max(1e-6, std::max(std::abs(stats.min), std::abs(stats.max)));
}

int SurveySession::count(SliceAxis axis) const {
    const VolumeShape s = dataset_.volume.shape();
    switch (axis) {
        case SliceAxis::Inline: return static_cast<int>(s.inlines);
        case SliceAxis::Crossline: return static_cast<int>(s.crosslines);
        case SliceAxis::Time: return static_cast<int>(s.samples);
    }
    return 0;
}

void SurveySession::setIndex(SliceAxis axis, int index) {
    index = std::clamp(index, 0, count(axis) - 1);
    int& slot = position_[static_cast<int>(axis)];
    if (slot == index) return;
    slot = index;
    emit positionChanged(axis, index);
}

}  // namespace penumbra::ui
