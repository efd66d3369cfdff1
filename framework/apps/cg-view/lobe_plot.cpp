#include "lobe_plot.h"

#include "cg/lobe.h"  // the grader's samples of the plane of incidence
#include "cg/math.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <imgui.h>

namespace cg::view {

namespace {

constexpr int kLobeSteps = 181;

// The shape of the lobe, not its colour (as the grader's SVG plots do).
float magnitude(glm::vec3 c) { return (c.r + c.g + c.b) / 3.0f; }

void dashedLine(ImDrawList* draw, ImVec2 a, ImVec2 b, ImU32 colour) {
    const int dashes = 12;
    for (int i = 0; i < dashes; i += 2) {
        const float t0 = static_cast<float>(i) / dashes, t1 = static_cast<float>(i + 1) / dashes;
        draw->AddLine(ImVec2(a.x + (b.x - a.x) * t0, a.y + (b.y - a.y) * t0),
                      ImVec2(a.x + (b.x - a.x) * t1, a.y + (b.y - a.y) * t1), colour, 1.5f);
    }
}

}  // namespace

LobeCurve lobeCurve(const CourseModule& course, ReflectionModel model, const Material& material,
                    float incidenceDegrees, const std::string& label, unsigned colour) {
    LobeCurve curve{label, colour, {}};
    const glm::vec3 n(0.0f, 0.0f, 1.0f);
    for (const LobeSample& s : lobeSamples({incidenceDegrees}, kLobeSteps)) {
        const glm::vec3 f = course.api().evaluateBrdf(model, material, n, s.l, s.v);
        const float value = magnitude(f) * std::max(0.0f, s.v.z);
        // A NaN or Inf from a broken BRDF would wreck the scale: drawn as 0, the panel's
        // numbers (and the grader) say what went wrong.
        curve.values.push_back(std::isfinite(value) ? std::max(value, 0.0f) : 0.0f);
    }
    return curve;
}

void drawLobePlot(const std::vector<LobeCurve>& curves, float incidenceDegrees, float width) {
    const float radius = width * 0.5f - 6.0f;
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImGui::Dummy(ImVec2(width, radius + 12.0f));
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 centre(origin.x + width * 0.5f, origin.y + radius + 6.0f);
    auto at = [&](float degrees, float r) {
        return ImVec2(centre.x + r * std::sin(degrees * kRadiansPerDegree), centre.y - r * std::cos(degrees * kRadiansPerDegree));
    };
    draw->AddRectFilled(origin, ImVec2(origin.x + width, origin.y + radius + 12.0f), IM_COL32(24, 24, 28, 255));
    float top = 0.0f;
    for (const LobeCurve& c : curves) {
        for (float v : c.values) top = std::max(top, v);
    }
    const float scale = top > 0.0f ? radius / (top * 1.1f) : 0.0f;
    const ImU32 ringText = IM_COL32(140, 140, 150, 255);
    char text[64];
    for (float f : {0.25f, 0.5f, 0.75f, 1.0f}) {
        draw->PathArcTo(centre, f * radius, kPiF, 2.0f * kPiF, 48);
        draw->PathStroke(IM_COL32(70, 70, 78, 255), false, 1.0f);
        // Each ring's value of f_r cos θv, on the light's side just above the surface,
        // where a lobe (mostly forward and up) crosses least.
        if (scale > 0.0f) {
            std::snprintf(text, sizeof text, "%.2g", static_cast<double>(f * radius / scale));
            draw->AddText(ImVec2(centre.x - f * radius + 2.0f, centre.y - ImGui::GetTextLineHeight()), ringText, text);
        }
    }
    draw->AddLine(at(-90.0f, radius), at(90.0f, radius), IM_COL32(130, 130, 140, 255));
    draw->AddLine(centre, at(0.0f, radius), IM_COL32(90, 90, 100, 255));  // the normal
    draw->AddText(ImVec2(centre.x + 3.0f, centre.y - radius - 2.0f), IM_COL32(200, 200, 210, 255), "N");
    const ImU32 amber = IM_COL32(224, 160, 0, 255);
    draw->AddLine(centre, at(-incidenceDegrees, radius), amber, 2.0f);  // towards the light
    dashedLine(draw, centre, at(incidenceDegrees, radius), amber);       // the mirror direction

    for (const LobeCurve& c : curves) {
        const int n = static_cast<int>(c.values.size());
        for (int i = 0; i < n; ++i) {
            const float degrees = -90.0f + 180.0f * static_cast<float>(i) / static_cast<float>(n - 1);
            draw->PathLineTo(at(degrees, c.values[static_cast<size_t>(i)] * scale));
        }
        draw->PathStroke(c.colour, false, 2.0f);
    }
    std::snprintf(text, sizeof text, "max f_r cos = %.3g", static_cast<double>(top));
    draw->AddText(ImVec2(origin.x + 4.0f, origin.y + 2.0f), IM_COL32(200, 200, 200, 255), text);
    float y = origin.y + 2.0f + ImGui::GetTextLineHeight();  // below the maximum
    for (const LobeCurve& c : curves) {
        const float w = ImGui::CalcTextSize(c.label.c_str()).x;
        draw->AddText(ImVec2(origin.x + width - w - 4.0f, y), c.colour, c.label.c_str());
        y += ImGui::GetTextLineHeight();
    }
}

Image litSphere(const CourseModule& course, ReflectionModel model, const Material& material,
                float incidenceDegrees, glm::vec3 ambient, int size) {
    Image image(size, size, glm::vec3(0.03f));
    const float t = incidenceDegrees * kRadiansPerDegree;
    // Up and to the left of the viewer, at the lobe plot's angle from the view direction.
    const glm::vec3 l = glm::normalize(glm::vec3(-0.8f * std::sin(t), 0.6f * std::sin(t), std::cos(t)));
    const glm::vec3 v(0.0f, 0.0f, 1.0f);  // orthographic: the same direction everywhere
    // Irradiance π: a white Lambertian surface facing the light has radiance 1.
    const float irradiance = kPiF;
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const float px = (2.0f * (static_cast<float>(x) + 0.5f) / static_cast<float>(size)) - 1.0f;
            const float py = 1.0f - (2.0f * (static_cast<float>(y) + 0.5f) / static_cast<float>(size));
            const float r2 = px * px + py * py;
            if (r2 > 1.0f) continue;
            const glm::vec3 n(px, py, std::sqrt(1.0f - r2));
            const float cosine = std::max(glm::dot(n, l), 0.0f);
            glm::vec3 radiance = material.ka * ambient;
            if (cosine > 0.0f) radiance += course.api().evaluateBrdf(model, material, n, l, v) * irradiance * cosine;
            // Magenta marks a NaN or Inf, so a broken BRDF shows where it breaks.
            const bool finite = std::isfinite(radiance.r) && std::isfinite(radiance.g) && std::isfinite(radiance.b);
            image.at(x, y) = finite ? radiance : glm::vec3(1.0f, 0.0f, 1.0f);
        }
    }
    return image;
}

}  // namespace cg::view
