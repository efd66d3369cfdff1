#include "cg/lobe.h"

#include "cg/math.h"

#include <cmath>
#include <cstdio>

namespace cg {

std::string LobeSample::label() const {
    char buffer[48];
    std::snprintf(buffer, sizeof buffer, "lobe:%g:%g", static_cast<double>(incidenceDegrees),
                  static_cast<double>(viewDegrees));
    return buffer;
}

std::vector<LobeSample> lobeSamples(std::initializer_list<float> incidenceDegrees, int steps) {
    std::vector<LobeSample> samples;
    for (float incidence : incidenceDegrees) {
        const float ti = incidence * kRadiansPerDegree;
        for (int k = 0; k < steps; ++k) {
            const float view = -90.0f + 180.0f * static_cast<float>(k) / static_cast<float>(steps - 1);
            const float tv = view * kRadiansPerDegree;
            samples.push_back({incidence, view, glm::vec3(-std::sin(ti), 0.0f, std::cos(ti)),
                               glm::vec3(std::sin(tv), 0.0f, std::cos(tv))});
        }
    }
    return samples;
}

}  // namespace cg
