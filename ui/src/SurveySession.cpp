#include "penumbra/ui/SurveySession.h"

#include <algorithm>
#include <cmath>

#include "penumbra/core/Error.h"
#include "penumbra/ui/RenderScene.h"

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
    displayClip_ = symmetricClip(dataset_.info.statistics);
    if (dataset_.survey.epsg) {
        try {
            geo_ = std::make_unique<GeoReference>(*dataset_.survey.epsg);
        } catch (const Error& e) {
            crsProblem_ = e.what();  // shown in the readout; X/Y still work
        }
    }
    transfer_ = defaultTransferFunction(dataset_.info.statistics);
    view_ = ui::volumeView(dataset_.volume);
    camera_ = framingCamera(view_, 120.0f, 40.0f);
}

SurveySession::~SurveySession() = default;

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

double SurveySession::clipAtPercentile(double percentile) const {
    return symmetricClip(dataset_.info.statistics, percentile);
}

void SurveySession::setCursor(std::optional<SurveyPoint> point, QObject* source) {
    cursor_ = point;
    emit cursorChanged(source);
}

PointReadout SurveySession::readout(const SurveyPoint& p) const {
    PointReadout r;
    const Survey& s = dataset_.survey;
    r.inlineNumber = s.inlines.lineAt(p.il);
    r.crosslineNumber = s.crosslines.lineAt(p.xl);
    r.z = s.z.valueAt(p.z);
    const int64_t il = std::lround(p.il), xl = std::lround(p.xl), z = std::lround(p.z);
    if (dataset_.volume.contains(il, xl, z)) r.amplitude = dataset_.volume.amplitude(il, xl, z);
    r.xy = s.transform.toXY(r.inlineNumber, r.crosslineNumber);
    if (geo_) {
        try {
            r.latLon = geo_->toWgs84(r.xy);
            r.mgrs = toMgrs(*r.latLon);
        } catch (const Error&) {
            r.latLon.reset();
        }
    }
    return r;
}

void SurveySession::setTransferFunction(const TransferFunction& tf) {
    if (tf == transfer_) return;
    transfer_ = tf;
    emit transferFunctionChanged();
}

void SurveySession::setRenderParams(const render::RenderParams& params) {
    params_ = params;
    emit renderParamsChanged();
}

void SurveySession::setCamera(const render::Camera& camera) {
    camera_ = camera;
    emit cameraChanged();
}

render::Scene SurveySession::scene() const {
    render::Scene scene;
    scene.volume = view_;
    scene.transfer = transferTable(transfer_, dataset_.volume);
    scene.camera = camera_;
    scene.params = params_;
    // Storage axis 0 is the sample, 1 the crossline, 2 the inline.
    if (slicePlanesShown_)
        scene.planes = {render::SlicePlane{2, static_cast<float>(position_[0])},
                    render::SlicePlane{1, static_cast<float>(position_[1])},
                    render::SlicePlane{0, static_cast<float>(position_[2])}};
    return scene;
}

void SurveySession::setSlicePlanesShown(bool shown) {
    if (shown == slicePlanesShown_) return;
    slicePlanesShown_ = shown;
    emit slicePlanesShownChanged(shown);
}

}  // namespace penumbra::ui
