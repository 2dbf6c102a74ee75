// The scene builder's light (SceneBuilder.h, lightDirection): a light fixed to the survey is the
// map direction of its azimuth turned into the world through the survey's IL/XL ↔ X/Y transform,
// raised by its elevation along the time axis; a light that follows the view is the offset from
// the viewer's direction; and the view's (0, 0) is the headlight exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "penumbra/scene/RenderScene.h"
#include "penumbra/scene/SceneBuilder.h"

using namespace penumbra;

namespace {

constexpr double kRadians = std::numbers::pi / 180.0;

// A survey whose inlines run 30° east of north, bins 25 × 12.5 m, crossline step 2: none of the
// axes is the map's, nor isotropic.
Survey rotatedSurvey() {
    Survey s;
    s.inlines = {100, 139, 1};
    s.crosslines = {300, 378, 2};
    const double r = 30.0 * kRadians;
    // Increasing inline: 25 m along azimuth 120°; increasing crossline: 12.5 m along 30°.
    s.transform.x0 = 600000.0;
    s.transform.y0 = 6000000.0;
    s.transform.xPerInline = 25.0 * std::sin(r + std::numbers::pi / 2);
    s.transform.yPerInline = 25.0 * std::cos(r + std::numbers::pi / 2);
    s.transform.xPerCrossline = 12.5 * std::sin(r);
    s.transform.yPerCrossline = 12.5 * std::cos(r);
    return s;
}

struct View {
    render::VolumeView volume;
    render::Camera camera;
};

View viewOf(const Survey& s, float azimuth, float elevation) {
    View v;
    const VolumeShape shape{static_cast<int64_t>(s.inlines.count()),
                            static_cast<int64_t>(s.crosslines.count()), 60};
    v.volume.dims = {60, s.crosslines.count(), s.inlines.count()};
    v.volume.voxelToWorld = surveyVoxelToWorld(shape, 0.5f);
    v.camera = framingCamera(v.volume, azimuth, elevation, 1.0f);
    return v;
}

glm::dvec3 toWorld(const View& v, glm::vec3 eye) {
    return glm::transpose(glm::dmat3(glm::mat3(v.camera.view()))) * glm::dvec3(eye);
}

}  // namespace

TEST(LightDirection, TheViewsOriginIsTheHeadlightExactly) {
    const Survey s = rotatedSurvey();
    const View v = viewOf(s, 130.0f, 35.0f);
    EXPECT_EQ(lightDirection(ProjectLight{}, v.camera, v.volume, s), glm::vec3(0.0f, 0.0f, 1.0f));
    const glm::vec3 right = lightDirection({LightFrame::View, 90.0, 0.0}, v.camera, v.volume, s);
    EXPECT_NEAR(right.x, 1.0f, 1e-6f);
    EXPECT_NEAR(right.z, 0.0f, 1e-6f);
    const glm::vec3 above = lightDirection({LightFrame::View, 0.0, 30.0}, v.camera, v.volume, s);
    EXPECT_NEAR(above.y, 0.5f, 1e-6f);
    EXPECT_NEAR(above.z, std::cos(30.0 * kRadians), 1e-6f);
}

TEST(LightDirection, ASurveyLightIsItsMapAzimuthAndElevation) {
    const Survey s = rotatedSurvey();
    for (float cameraAzimuth : {0.0f, 130.0f, 250.0f}) {
        const View v = viewOf(s, cameraAzimuth, 35.0f);
        const glm::dmat3 worldToVoxel = glm::inverse(glm::dmat3(glm::mat3(v.volume.voxelToWorld)));
        const glm::dvec3 up = glm::normalize(-glm::dvec3(glm::mat3(v.volume.voxelToWorld)[0]));
        for (double azimuth : {0.0, 45.0, 200.0, 315.0})
            for (double elevation : {0.0, 30.0, 60.0}) {
                const glm::vec3 eye =
                    lightDirection({LightFrame::Survey, azimuth, elevation}, v.camera, v.volume, s);
                EXPECT_NEAR(glm::length(eye), 1.0f, 1e-6f);
                const glm::dvec3 world = toWorld(v, eye);
                // Raised by the elevation above the horizontal (the time axis is vertical).
                EXPECT_NEAR(std::asin(glm::dot(world, up)) / kRadians, elevation, 1e-3);
                // Its horizontal part, back through voxels and line numbers onto the map, points
                // along the azimuth, clockwise from grid north.
                const glm::dvec3 voxel = worldToVoxel * (world - glm::dot(world, up) * up);
                const double dxl = voxel.y * s.crosslines.step, dil = voxel.z * s.inlines.step;
                const double dx = s.transform.xPerInline * dil + s.transform.xPerCrossline * dxl;
                const double dy = s.transform.yPerInline * dil + s.transform.yPerCrossline * dxl;
                // The angle between the two, in (−180°, 180°].
                const double a = azimuth * kRadians;
                const double off = std::atan2(dx * std::cos(a) - dy * std::sin(a),
                                              dx * std::sin(a) + dy * std::cos(a));
                EXPECT_NEAR(off / kRadians, 0.0, 1e-3) << "camera " << cameraAzimuth << "°, light "
                                                       << azimuth << "° / " << elevation << "°";
            }
    }
}
