#pragma once
// Plots in the manner of the Disney BRDF Explorer, drawn with ImGui's draw list: the
// lobe f_r·cos θv in the plane of incidence (polar), and a small sphere lit by one
// light, both through a course module's own C++ functions, so they show the student's
// BRDF (or the solution's) as the parameters move.
#include "cg/course.h"
#include "cg/image.h"
#include "cg/scene.h"

#include <string>
#include <vector>

namespace cg::view {

struct LobeCurve {
    std::string label;
    unsigned colour;            // ImU32
    std::vector<float> values;  // f_r·cos θv, mean of the channels, θv from −90° to 90°
};

// The grader's plane of incidence (cg/lobe.h): n = +z, the light at
// `incidenceDegrees` from −x, the viewer sweeping θv.
LobeCurve lobeCurve(const CourseModule& course, ReflectionModel model, const Material& material,
                    float incidenceDegrees, const std::string& label, unsigned colour);

// Draws the curves in a polar plot of the given width at ImGui's cursor, scaled to the
// largest value, with the light and the mirror direction marked.
void drawLobePlot(const std::vector<LobeCurve>& curves, float incidenceDegrees, float width);

// A sphere seen from +z under one directional light at `incidenceDegrees` from the
// view direction (up and to the left), plus the ambient term: linear RGB, size x size.
Image litSphere(const CourseModule& course, ReflectionModel model, const Material& material,
                float incidenceDegrees, glm::vec3 ambient, int size);

}  // namespace cg::view
