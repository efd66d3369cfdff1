#pragma once
// The constants and the few geometric tests that the framework, the grader, the viewer
// and the benchmarks share, defined once. Student code (assignments/, solutions/) keeps
// its own: it sees only the contract headers (assignments/include/cg/).
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace cg {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr float kPiF = static_cast<float>(kPi);
inline constexpr float kRadiansPerDegree = kPiF / 180.0f;

// The BRDF contract's domain: a BRDF is 0 unless both the light and the viewer are above
// the surface (N·L > 0 and N·V > 0, strictly; assignments/a2_brdf/HANDOUT.md, "Conventions").
inline bool aboveSurface(const glm::vec3& n, const glm::vec3& l, const glm::vec3& v) {
    return glm::dot(n, l) > 0.0f && glm::dot(n, v) > 0.0f;
}

}  // namespace cg
