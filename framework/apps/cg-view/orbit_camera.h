#pragma once
// Orbiting the scene's camera about its target, and moving a light the same way: a
// direction on a sphere about the target, in yaw (about the up axis) and pitch.
#include "cg/scene.h"

namespace cg::view {

struct Orbit {
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float yaw = 0.0f;    // radians about up; 0 looks from +z
    float pitch = 0.0f;  // radians above the plane normal to up
    float distance = 4.0f;

    // The orbit through `position` about `target`.
    static Orbit through(glm::vec3 position, glm::vec3 target, glm::vec3 up);
    glm::vec3 position() const;
    // Turns by a drag of (dx, dy) radians; pitch stays short of the poles, where the
    // look-at frame would flip.
    void rotate(float dx, float dy);
    // Wheel steps: each brings the point 10% closer (negative: farther).
    void zoom(float steps);
};

// The scene camera looking from the orbit's position.
Camera orbitCamera(const Camera& base, const Orbit& orbit);

}  // namespace cg::view
