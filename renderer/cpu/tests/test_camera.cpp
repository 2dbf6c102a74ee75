#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "penumbra/render/Camera.h"
#include "penumbra/render/Scene.h"

using namespace penumbra::render;

TEST(Camera, EyeLooksAtTargetFromAzimuthAndElevation) {
    Camera c;
    c.target = {1, 2, 3};
    c.azimuthDegrees = 0;
    c.elevationDegrees = 0;
    c.distance = 5;
    EXPECT_NEAR(c.eye().z, 8.0f, 1e-5);
    EXPECT_NEAR(c.forward().z, -1.0f, 1e-6);
    c.elevationDegrees = 90.0f - 1e-3f;
    EXPECT_GT(c.eye().y, 6.99f);
    const glm::vec4 t = c.view() * glm::vec4(c.target, 1.0f);
    EXPECT_NEAR(t.x, 0.0f, 1e-4);
    EXPECT_NEAR(t.y, 0.0f, 1e-4);
    EXPECT_NEAR(t.z, -5.0f, 1e-4);
}

TEST(Camera, OrbitClampsElevationAndZoomPanMove) {
    Camera c;
    c.orbit(400.0f, 200.0f);
    EXPECT_FLOAT_EQ(c.elevationDegrees, 89.0f);
    EXPECT_NEAR(c.azimuthDegrees, std::fmod(30.0f + 400.0f, 360.0f), 1e-4);
    const float d = c.distance;
    c.zoom(2.0f);
    EXPECT_FLOAT_EQ(c.distance, d / 2.0f);
    c.orthographic = true;
    const float h = c.orthographicHeight;
    c.zoom(4.0f);
    EXPECT_FLOAT_EQ(c.orthographicHeight, h / 4.0f);
    const glm::vec3 before = c.target;
    c.pan(0.5f, 0.0f);
    EXPECT_NEAR(glm::length(c.target - before), 0.5f * c.orthographicHeight, 1e-5);
}

TEST(Camera, FrameEnclosesTheSphere) {
    Camera c;
    c.frame(glm::vec3(0.0f), 2.0f);
    EXPECT_LT(c.nearPlane, c.distance - 2.0f + 1e-3f);
    EXPECT_GT(c.farPlane, c.distance + 2.0f);
    const glm::mat4 vp = c.projection(1.0f) * c.view();
    for (glm::vec3 p : {glm::vec3(2, 0, 0), glm::vec3(0, 2, 0), glm::vec3(0, 0, -2)}) {
        glm::vec4 clip = vp * glm::vec4(p, 1.0f);
        clip /= clip.w;
        EXPECT_LE(std::abs(clip.x), 1.0f);
        EXPECT_LE(std::abs(clip.y), 1.0f);
        EXPECT_LE(std::abs(clip.z), 1.0f);
    }
}

TEST(Scene, CentredVoxelToWorldCentresTheVolume) {
    const glm::mat4 m = centredVoxelToWorld({10, 20, 30}, {1.0f, 0.5f, 2.0f});
    const glm::vec4 first = m * glm::vec4(0, 0, 0, 1);
    const glm::vec4 last = m * glm::vec4(9, 19, 29, 1);
    EXPECT_NEAR(first.x, -4.5f, 1e-6);
    EXPECT_NEAR(last.y, 4.75f, 1e-6);
    EXPECT_NEAR(first.z + last.z, 0.0f, 1e-5);
}

TEST(Scene, InteractiveQualityDoublesStepAndInterval) {
    RenderParams p;
    p.step = 0.75f;
    p.occlusionInterval = 3;
    const RenderParams q = p.atQuality(Quality::Interactive);
    EXPECT_FLOAT_EQ(q.step, 1.5f);
    EXPECT_EQ(q.occlusionInterval, 6);
    EXPECT_FLOAT_EQ(q.resolutionScale(), 0.5f);
    EXPECT_FLOAT_EQ(p.atQuality(Quality::Final).step, 0.75f);
}
