#include "orbit_camera.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace cg::view {

namespace {

// Short of ±90°: at the pole the view direction is parallel to up and look-at is undefined.
constexpr float kMaxPitch = 1.55f;

// A frame with y = up: the orbit's angles are measured in it, so a scene with another
// up vector orbits about its own up.
void frame(glm::vec3 up, glm::vec3& x, glm::vec3& y, glm::vec3& z) {
    y = glm::normalize(up);
    const glm::vec3 helper = std::abs(y.z) < 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0);
    x = glm::normalize(glm::cross(y, helper));
    z = glm::cross(x, y);
}

}  // namespace

Orbit Orbit::through(glm::vec3 position, glm::vec3 target, glm::vec3 up) {
    Orbit orbit;
    orbit.target = target;
    orbit.up = up;
    const glm::vec3 offset = position - target;
    orbit.distance = std::max(glm::length(offset), 1e-3f);
    glm::vec3 x, y, z;
    frame(up, x, y, z);
    const glm::vec3 d = offset / orbit.distance;
    orbit.pitch = std::clamp(std::asin(std::clamp(glm::dot(d, y), -1.0f, 1.0f)), -kMaxPitch, kMaxPitch);
    orbit.yaw = std::atan2(glm::dot(d, x), glm::dot(d, z));
    return orbit;
}

glm::vec3 Orbit::position() const {
    glm::vec3 x, y, z;
    frame(up, x, y, z);
    const glm::vec3 d = std::cos(pitch) * (std::sin(yaw) * x + std::cos(yaw) * z) + std::sin(pitch) * y;
    return target + distance * d;
}

void Orbit::rotate(float dx, float dy) {
    yaw -= dx;
    pitch = std::clamp(pitch + dy, -kMaxPitch, kMaxPitch);
}

void Orbit::zoom(float steps) { distance = std::clamp(distance * std::pow(0.9f, steps), 1e-2f, 1e4f); }

Camera orbitCamera(const Camera& base, const Orbit& orbit) {
    Camera camera = base;
    camera.eye = orbit.position();
    camera.target = orbit.target;
    return camera;
}

}  // namespace cg::view
