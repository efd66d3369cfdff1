#pragma once
// Lobe plots: a BRDF's f_r cos θ in the plane of incidence, the student's against the
// reference's, as a polar plot (SVG), so that a student sees at a glance that a
// highlight is too wide, too strong or points the wrong way.
#include "cg/lobe.h"
#include "probes/probes.h"

#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace cg::grader {

// Writes the plot; labels are those of the samples, values as the probe returns them.
void writeLobePlot(const std::string& path, const Probe& probe, const std::vector<std::string>& labels,
                   const std::vector<float>& expected, const std::vector<float>& actual);

}  // namespace cg::grader
