#include "penumbra/render/Camera.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace penumbra::render {

glm::vec3 Camera::forward() const {
    const float az = glm::radians(azimuthDegrees), el = glm::radians(elevationDegrees);
    // The eye sits at target − forward · distance; azimuth turns about +Y, elevation lifts it.
    return -glm::vec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
}

glm::vec3 Camera::eye() const {
    return target - forward() * distance;
}

glm::vec3 Camera::right() const {
    return glm::normalize(glm::cross(forward(), glm::vec3(0.0f, 1.0f, 0.0f)));
}

glm::vec3 Camera::up() const {
    return glm::cross(right(), forward());
}

glm::mat4 Camera::view() const {
    return glm::lookAt(eye(), target, up());
}

glm::mat4 Camera::projection(float aspect) const {
    if (orthographic) {
        const float h = 0.5f * orthographicHeight, w = h * aspect;
        return glm::ortho(-w, w, -h, h, nearPlane, farPlane);
    }
    return glm::perspective(glm::radians(fieldOfViewDegrees), aspect, nearPlane, farPlane);
}

void Camera::orbit(float deltaAzimuth, float deltaElevation) {
    azimuthDegrees = std::fmod(azimuthDegrees + deltaAzimuth, 360.0f);
    elevationDegrees = std::clamp(elevationDegrees + deltaElevation, -89.0f, 89.0f);
}

void Camera::pan(float dxFraction, float dyFraction) {
    const float visibleHeight =
        orthographic ? orthographicHeight
                     : 2.0f * distance * std::tan(0.5f * glm::radians(fieldOfViewDegrees));
    target += (-dxFraction * right() + dyFraction * up()) * visibleHeight;
}

void Camera::zoom(float factor) {
    if (factor <= 0.0f) return;
    if (orthographic)
        orthographicHeight = std::max(orthographicHeight / factor, 1e-3f);
    else
        distance = std::max(distance / factor, 1e-3f);
}

void Camera::frame(glm::vec3 centre, float radius) {
    target = centre;
    const float halfFov = 0.5f * glm::radians(fieldOfViewDegrees);
    distance = radius / std::sin(halfFov) * 1.05f;
    orthographicHeight = 2.1f * radius;
    fitClipPlanes(centre, radius);
}

void Camera::fitClipPlanes(glm::vec3 centre, float radius) {
    const float d = glm::length(eye() - centre);
    farPlane = d + radius * 1.01f + 1e-3f;
    nearPlane = std::max(d - radius * 1.01f, std::max(1e-3f, 1e-3f * farPlane));
}

}  // namespace penumbra::render
