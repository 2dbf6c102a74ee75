#include "penumbra/ui/RenderScene.h"

#include <algorithm>
#include <cmath>

namespace penumbra::ui {

glm::mat4 surveyVoxelToWorld(const VolumeShape& shape, float verticalScale) {
    const glm::ivec3 dims(static_cast<int>(shape.samples), static_cast<int>(shape.crosslines),
                          static_cast<int>(shape.inlines));
    const glm::mat3 axes(glm::vec3(0, -1, 0), glm::vec3(1, 0, 0), glm::vec3(0, 0, -1));
    return render::centredVoxelToWorld(dims, glm::vec3(verticalScale, 1.0f, 1.0f), axes);
}

render::VolumeView volumeView(const Volume& volume, float verticalScale) {
    render::VolumeView v;
    v.voxels = volume.data();
    v.format = volume.type() == VoxelType::UInt8 ? render::VoxelFormat::UInt8
                                                 : render::VoxelFormat::Float32;
    const VolumeShape s = volume.shape();
    v.dims = {static_cast<int>(s.samples), static_cast<int>(s.crosslines),
              static_cast<int>(s.inlines)};
    v.voxelToWorld = surveyVoxelToWorld(s, verticalScale);
    return v;
}

render::TransferTable transferTable(const TransferFunction& tf, const Volume& volume) {
    render::TransferTable t;
    const auto fill = [&](const std::vector<Rgba>& entries) {
        t.entries.assign(entries.begin(), entries.end());
    };
    if (volume.type() == VoxelType::UInt8) {
        fill(tf.tableForCodes(volume.mapping().offset, volume.mapping().scale));
    } else {
        fill(tf.table(1024));
        t.valueMin = static_cast<float>(tf.valueMin);
        t.valueMax = static_cast<float>(tf.valueMax);
    }
    return t;
}

double symmetricClip(const VolumeStatistics& stats, double percentile) {
    const double clip = std::max(std::abs(stats.percentile(percentile)),
                                 std::abs(stats.percentile(100.0 - percentile)));
    return clip > 0.0 ? clip : std::max({std::abs(stats.min), std::abs(stats.max), 1e-6});
}

TransferFunction defaultTransferFunction(const VolumeStatistics& stats) {
    return TransferFunction::seismicHideZero(symmetricClip(stats));
}

render::Camera framingCamera(const render::VolumeView& view, float azimuth, float elevation,
                             float distanceFactor) {
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (int c = 0; c < 8; ++c) {
        const glm::vec3 v((c & 1) ? view.dims.x - 0.5f : -0.5f,
                          (c & 2) ? view.dims.y - 0.5f : -0.5f,
                          (c & 4) ? view.dims.z - 0.5f : -0.5f);
        const glm::vec3 w(view.voxelToWorld * glm::vec4(v, 1.0f));
        lo = glm::min(lo, w);
        hi = glm::max(hi, w);
    }
    const glm::vec3 centre = 0.5f * (lo + hi);
    const float radius = 0.5f * glm::length(hi - lo);
    render::Camera camera;
    camera.azimuthDegrees = azimuth;
    camera.elevationDegrees = elevation;
    camera.frame(centre, radius);
    camera.distance *= std::max(distanceFactor, 0.05f);
    camera.orthographicHeight *= std::max(distanceFactor, 0.05f);
    camera.fitClipPlanes(centre, radius);
    return camera;
}

}  // namespace penumbra::ui
