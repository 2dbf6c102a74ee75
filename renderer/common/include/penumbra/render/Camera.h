#pragma once

#include <glm/glm.hpp>
#include "penumbra/render/Export.h"

namespace penumbra::render {

// An orbit camera around a target: azimuth and elevation in degrees, distance in world units,
// perspective (vertical field of view) or orthographic (visible height). World +Y is up. No
// method throws.
class PENUMBRA_RENDER_EXPORT Camera {
  public:
    glm::vec3 target{0.0f};
    float azimuthDegrees = 30.0f;
    float elevationDegrees = 25.0f;
    float distance = 3.0f;
    float fieldOfViewDegrees = 35.0f;
    bool orthographic = false;
    float orthographicHeight = 2.0f;
    float nearPlane = 0.05f;
    float farPlane = 100.0f;

    glm::vec3 eye() const;
    glm::vec3 forward() const;  // unit vector from the eye to the target
    glm::vec3 up() const;
    glm::vec3 right() const;

    glm::mat4 view() const;
    glm::mat4 projection(float aspect) const;

    // Interaction: orbit by degrees (elevation is kept within ±89°), pan by a fraction of the
    // visible height, zoom by a factor (> 1 moves closer).
    void orbit(float deltaAzimuth, float deltaElevation);
    void pan(float dxFraction, float dyFraction);
    void zoom(float factor);
    // Frames a sphere of `radius` around `centre`, and sets near/far planes to enclose it.
    void frame(glm::vec3 centre, float radius);
    // Keeps near/far planes tight around a bounding sphere (for depth precision).
    void fitClipPlanes(glm::vec3 centre, float radius);
};

}  // namespace penumbra::render
