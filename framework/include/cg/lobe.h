#pragma once
// Samples of a BRDF lobe in the plane of incidence: where the grader's lobe plots
// (grader/src/probes/lobe.h) and the viewer's live lobe panel evaluate a BRDF, so that
// what a student sees in cg-view is what the grader's plot shows.
#include <glm/vec3.hpp>
#include <initializer_list>
#include <string>
#include <vector>

namespace cg {

// The plane of incidence is xz with n = +z; the light comes from −x at the incidence
// angle, the viewer sweeps θ from −90° to 90° (the mirror direction is at +θi).
struct LobeSample {
    float incidenceDegrees;
    float viewDegrees;
    glm::vec3 l, v;
    std::string label() const;  // "lobe:30:-45.5"
};
std::vector<LobeSample> lobeSamples(std::initializer_list<float> incidenceDegrees, int steps = 181);

}  // namespace cg
