#include "lobe3d.h"

#include "cg/brdf_table.h"
#include "cg/error.h"
#include "cg/math.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <imgui.h>
#include <utility>

namespace cg::view {

glm::vec3 lobeLightDirection(float incidenceDegrees) {
    const float t = incidenceDegrees * kRadiansPerDegree;
    return {-std::sin(t), 0.0f, std::cos(t)};
}

glm::vec3 lobeMirrorDirection(float incidenceDegrees) {
    const float t = incidenceDegrees * kRadiansPerDegree;
    return {std::sin(t), 0.0f, std::cos(t)};
}

glm::vec3 LobeHemisphere::direction(int t, int p, int thetaSteps, int phiSteps) {
    const float theta = 0.5f * kPiF * static_cast<float>(t) / static_cast<float>(thetaSteps - 1);
    const float phi = 2.0f * kPiF * static_cast<float>(p) / static_cast<float>(phiSteps);
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

LobeHemisphere lobeHemisphere(const CourseModule& course, ReflectionModel model, const Material& material,
                              float incidenceDegrees, int thetaSteps, int phiSteps) {
    if (thetaSteps < 2 || phiSteps < 3) throw Error("3D lobe: at least 2 θ and 3 φ steps");
    LobeHemisphere h;
    h.thetaSteps = thetaSteps;
    h.phiSteps = phiSteps;
    h.values.reserve(static_cast<size_t>(thetaSteps * phiSteps));
    const glm::vec3 n(0.0f, 0.0f, 1.0f), l = lobeLightDirection(incidenceDegrees);
    for (int t = 0; t < thetaSteps; ++t) {
        for (int p = 0; p < phiSteps; ++p) {
            const glm::vec3 v = LobeHemisphere::direction(t, p, thetaSteps, phiSteps);
            const glm::vec3 f = course.api().evaluateBrdf(model, material, n, l, v);
            const float value = (f.r + f.g + f.b) / 3.0f * std::max(0.0f, v.z);
            h.values.push_back(std::isfinite(value) ? std::max(value, 0.0f) : 0.0f);
            h.maximum = std::max(h.maximum, h.values.back());
        }
    }
    return h;
}

FittedLobeModel fittedLobeModel(const FitResult& fit, const Material& base) {
    Material m = base;
    m.table = nullptr;
    m.kd = glm::vec3(fit.params[0], fit.params[1], fit.params[2]);
    m.ks = glm::vec3(fit.params[3], fit.params[4], fit.params[5]);
    if (fit.model == FitModel::BlinnPhongNormalized) {
        m.shininess = fit.params[6];
        return {ReflectionModel::BlinnPhongNormalized, m};
    }
    m.roughness = fit.params[6];
    return {ReflectionModel::CookTorrance, m};
}

Material fitBase(const MeasuredBrdf& table, const Material& material) {
    Material base = material;
    base.table = nullptr;
    const auto sample = table.header.find("sample");
    if (sample == table.header.end() || !sample->is_object()) return base;
    for (auto [key, out] : {std::pair<const char*, glm::vec3*>{"eta", &base.eta}, {"k", &base.k}}) {
        const auto a = sample->find(key);
        if (a == sample->end()) continue;
        if (a->is_number()) *out = glm::vec3(a->get<float>());
        if (a->is_array() && a->size() == 3 && (*a)[0].is_number() && (*a)[1].is_number() && (*a)[2].is_number()) {
            *out = glm::vec3((*a)[0].get<float>(), (*a)[1].get<float>(), (*a)[2].get<float>());
        }
    }
    return base;
}

namespace {

// Everything that changes the samples, so they are recomputed only when it does (about
// 2000 BRDF calls through the module: cheap, but not every frame for every slider).
std::string sampleKey(const std::string& implementation, ReflectionModel model, const Material& p, float incidence) {
    std::string key = implementation + "|" + toString(model) + "|" + std::to_string(incidence);
    const float fields[] = {p.kd.x, p.kd.y, p.kd.z, p.ks.x, p.ks.y, p.ks.z, p.shininess, p.roughness, p.eta.x,
                            p.eta.y, p.eta.z, p.k.x, p.k.y, p.k.z, p.alpha.x, p.alpha.y};
    for (float f : fields) key += "," + std::to_string(f);
    char table[32];
    std::snprintf(table, sizeof table, "|%p", static_cast<const void*>(p.table));
    return key + table;
}

// A dark blue to red to yellow ramp of the value, so the shape reads in a still picture too.
ImU32 heat(float value, float brightness) {
    const float v = std::clamp(value, 0.0f, 1.0f);
    const glm::vec3 low(0.15f, 0.25f, 0.75f), mid(0.85f, 0.25f, 0.2f), high(1.0f, 0.9f, 0.35f);
    const glm::vec3 c = v < 0.5f ? low + (mid - low) * (v * 2.0f) : mid + (high - mid) * (v * 2.0f - 1.0f);
    const glm::vec3 s = glm::clamp(c * brightness, glm::vec3(0.0f), glm::vec3(1.0f));
    return IM_COL32(static_cast<int>(s.r * 255.0f), static_cast<int>(s.g * 255.0f), static_cast<int>(s.b * 255.0f), 255);
}

struct Projection {
    ImVec2 centre;
    float scale;
    float cy, sy, cp, sp;  // yaw about z, then the viewer raised by the pitch
    // World (z up) to camera: x right, y up, depth towards the viewer (orthographic).
    glm::vec3 camera(glm::vec3 w) const {
        const float x = cy * w.x - sy * w.y;
        const float away = sy * w.x + cy * w.y;  // away from the viewer, in the ground plane
        // Seen from above, what is farther away sits higher on the screen.
        return {x, cp * w.z + sp * away, sp * w.z - cp * away};
    }
    ImVec2 screen(glm::vec3 w) const {
        const glm::vec3 c = camera(w);
        return {centre.x + c.x * scale, centre.y - c.y * scale};
    }
};

void arrow(ImDrawList* draw, const Projection& pr, glm::vec3 to, ImU32 colour, const char* label, bool dashed) {
    const ImVec2 a = pr.screen(glm::vec3(0.0f)), b = pr.screen(to);
    if (dashed) {
        const int dashes = 14;
        for (int i = 0; i < dashes; i += 2) {
            const float t0 = static_cast<float>(i) / dashes, t1 = static_cast<float>(i + 1) / dashes;
            draw->AddLine(ImVec2(a.x + (b.x - a.x) * t0, a.y + (b.y - a.y) * t0),
                          ImVec2(a.x + (b.x - a.x) * t1, a.y + (b.y - a.y) * t1), colour, 2.0f);
        }
    } else {
        draw->AddLine(a, b, colour, 2.0f);
    }
    draw->AddCircleFilled(b, 3.0f, colour);
    draw->AddText(ImVec2(b.x + 4.0f, b.y - 14.0f), colour, label);
}

void drawLobe(const LobeHemisphere& h, const LobeHemisphere* fitted, float incidence, float yawDegrees, float pitchDegrees, float width) {
    const float height = width * 0.85f;
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##lobe3d", ImVec2(width, height));
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->AddRectFilled(origin, ImVec2(origin.x + width, origin.y + height), IM_COL32(24, 24, 28, 255));
    draw->PushClipRect(origin, ImVec2(origin.x + width, origin.y + height), true);
    const float yaw = yawDegrees * kRadiansPerDegree, pitch = pitchDegrees * kRadiansPerDegree;
    const Projection pr{ImVec2(origin.x + width * 0.5f, origin.y + height * 0.62f), width * 0.36f, std::cos(yaw),
                        std::sin(yaw), std::cos(pitch), std::sin(pitch)};

    // The surface point of a sample: its direction scaled by its value (the largest at 1;
    // with a fitted lobe beside it, one scale for both, so their sizes compare).
    const float top = std::max(h.maximum, fitted ? fitted->maximum : 0.0f);
    const float norm = top > 0.0f ? 1.0f / top : 0.0f;
    auto point = [&](int t, int p) {
        return LobeHemisphere::direction(t, p % h.phiSteps, h.thetaSteps, h.phiSteps) * (h.at(t, p % h.phiSteps) * norm);
    };

    // The ground plane's unit circle and the axes, drawn first so the lobe hides what is behind it.
    const ImU32 grid = IM_COL32(75, 75, 85, 255);
    for (int i = 0; i < 64; ++i) {
        const float a0 = 2.0f * kPiF * static_cast<float>(i) / 64.0f, a1 = 2.0f * kPiF * static_cast<float>(i + 1) / 64.0f;
        draw->AddLine(pr.screen({std::cos(a0), std::sin(a0), 0.0f}), pr.screen({std::cos(a1), std::sin(a1), 0.0f}), grid);
    }
    const ImU32 axis = IM_COL32(150, 150, 160, 255);
    arrow(draw, pr, {1.15f, 0.0f, 0.0f}, axis, "x", false);
    arrow(draw, pr, {0.0f, 1.15f, 0.0f}, axis, "y (tangent)", false);

    // Quads of the grid, far ones first (painter's algorithm), lit by a light over the
    // viewer's shoulder so the surface's curvature shows.
    struct Quad {
        ImVec2 corners[4];
        float depth;
        ImU32 colour;
    };
    std::vector<Quad> quads;
    quads.reserve(static_cast<size_t>((h.thetaSteps - 1) * h.phiSteps));
    const glm::vec3 light = glm::normalize(glm::vec3(0.3f, 0.5f, 1.0f));  // camera space
    for (int t = 0; t + 1 < h.thetaSteps; ++t) {
        for (int p = 0; p < h.phiSteps; ++p) {
            const glm::vec3 w[4] = {point(t, p), point(t, p + 1), point(t + 1, p + 1), point(t + 1, p)};
            glm::vec3 c[4];
            for (int i = 0; i < 4; ++i) c[i] = pr.camera(w[i]);
            glm::vec3 normal = glm::cross(c[2] - c[0], c[3] - c[1]);
            const float length = glm::length(normal);
            const float lit = length > 1e-12f ? 0.35f + 0.65f * std::abs(glm::dot(normal / length, light)) : 0.6f;
            const float value = 0.25f * (h.at(t, p % h.phiSteps) + h.at(t, (p + 1) % h.phiSteps) +
                                         h.at(t + 1, (p + 1) % h.phiSteps) + h.at(t + 1, p % h.phiSteps)) * norm;
            Quad q{{pr.screen(w[0]), pr.screen(w[1]), pr.screen(w[2]), pr.screen(w[3])},
                   0.25f * (c[0].z + c[1].z + c[2].z + c[3].z), heat(value, lit)};
            quads.push_back(q);
        }
    }
    std::sort(quads.begin(), quads.end(), [](const Quad& a, const Quad& b) { return a.depth < b.depth; });
    for (const Quad& q : quads) {
        draw->AddQuadFilled(q.corners[0], q.corners[1], q.corners[2], q.corners[3], q.colour);
    }

    // The fitted model's lobe as a wire of its θv rings and φ meridians over the measured one.
    if (fitted != nullptr && fitted->thetaSteps == h.thetaSteps && fitted->phiSteps == h.phiSteps) {
        const ImU32 blue = IM_COL32(90, 170, 255, 255);
        auto fit = [&](int t, int p) {
            return pr.screen(LobeHemisphere::direction(t, p % h.phiSteps, h.thetaSteps, h.phiSteps) *
                             (fitted->at(t, p % h.phiSteps) * norm));
        };
        for (int t = 0; t < h.thetaSteps; t += 3) {
            for (int p = 0; p < h.phiSteps; ++p) draw->AddLine(fit(t, p), fit(t, p + 1), blue);
        }
        for (int p = 0; p < h.phiSteps; p += 6) {
            for (int t = 0; t + 1 < h.thetaSteps; ++t) draw->AddLine(fit(t, p), fit(t + 1, p), blue);
        }
    }

    // N, L and R(L) on top: they are what the picture is read against.
    arrow(draw, pr, {0.0f, 0.0f, 1.15f}, IM_COL32(220, 220, 230, 255), "N (z)", false);
    const ImU32 amber = IM_COL32(224, 160, 0, 255);
    arrow(draw, pr, lobeLightDirection(incidence) * 1.15f, amber, "L", false);
    arrow(draw, pr, lobeMirrorDirection(incidence) * 1.15f, amber, "R(L)", true);
    draw->PopClipRect();
    char text[64];
    std::snprintf(text, sizeof text, "max f_r cos = %.3g", static_cast<double>(top));
    draw->AddText(ImVec2(origin.x + 4.0f, origin.y + 2.0f), IM_COL32(200, 200, 200, 255), text);
}

}  // namespace

void Lobe3dPanel::draw(const std::string& implementation, const CourseModule& course, const SceneMaterial& scene,
                       float& incidenceDegrees, float x, float y, float width) {
    if (!open) return;
    const ReflectionModel model = scene.model;
    const Material& material = scene.params;
    ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_Appearing);
    ImGui::SetNextWindowSize(ImVec2(width, 0.0f), ImGuiCond_Appearing);
    if (!ImGui::Begin("3D lobe", &open, ImGuiWindowFlags_NoSavedSettings)) {
        ImGui::End();
        return;
    }
    ImGui::Text("%s: f_r cos theta_v over the hemisphere", toString(model));
    ImGui::SliderFloat("light angle##3d", &incidenceDegrees, 0.0f, 89.0f, "%.0f deg");
    ImGui::SliderFloat("turn", &yawDegrees_, -180.0f, 180.0f, "%.0f deg");
    ImGui::SliderFloat("tilt", &pitchDegrees_, -10.0f, 89.0f, "%.0f deg");
    // Straight down N: the footprint of the lobe, where Ward's anisotropy is plainest.
    if (ImGui::Button("from above")) {
        yawDegrees_ = 0.0f;
        pitchDegrees_ = 89.0f;
    }
    // Assignment 4: the fit of the material's table, started once per module and table.
    const bool tabulated = model == ReflectionModel::Tabulated && scene.table && scene.table->brdf;
    if (tabulated) {
        const std::string fitKey = implementation + "|" + sampleKey("", model, material, 0.0f);
        if (fitKey != fitKey_) {
            fitKey_ = fitKey;
            fitReady_ = false;
            fitStatus_ = "fitting Cook-Torrance to the table ...";
            const std::shared_ptr<const MeasuredBrdf> brdf = scene.table->brdf;
            const CourseApi* api = &course.api();
            FitOptions options;
            options.base = fitBase_ = fitBase(*brdf, material);
            fit_ = std::async(std::launch::async, [brdf, api, options] {
                      return fitBrdf(*brdf, FitModel::CookTorrance, *api, options);
                  }).share();
            key_.clear();  // the fitted lobe joins the samples once it is there
        }
        if (!fitReady_ && fit_.valid() && fit_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
            fitReady_ = true;
            key_.clear();
        }
    }
    const std::string key = sampleKey(implementation, model, material, incidenceDegrees);
    if (key != key_) {
        key_ = key;
        error_.clear();
        fitted_ = LobeHemisphere{};
        try {
            samples_ = lobeHemisphere(course, model, material, incidenceDegrees);
            if (tabulated && fitReady_) {
                const FitResult fit = fit_.get();
                // One line, as the placeholder before it: the window keeps its first height.
                fitStatus_ = std::string(fit.converged() ? "blue wire: Cook-Torrance fitted ("
                                                         : "no fitted lobe: the fit stopped (") +
                             fitOutcomeName(fit.outcome) + ")";
                if (fit.converged()) {
                    const FittedLobeModel m = fittedLobeModel(fit, fitBase_);
                    fitted_ = lobeHemisphere(course, m.model, m.material, incidenceDegrees);
                }
            }
        } catch (const Error& e) {
            // A module that throws (a stub's TODO) says so here; the rest of the viewer goes on.
            error_ = e.what();
            samples_ = LobeHemisphere{};
        }
    }
    if (!error_.empty()) {
        ImGui::TextWrapped("3D lobe: %s", error_.c_str());
    } else {
        if (tabulated) ImGui::TextWrapped("%s", fitStatus_.c_str());
        drawLobe(samples_, fitted_.values.empty() ? nullptr : &fitted_, incidenceDegrees, yawDegrees_, pitchDegrees_, ImGui::GetContentRegionAvail().x);
        // Dragging the picture turns it (left-right) and tilts it (up-down).
        if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
            const ImVec2 d = ImGui::GetIO().MouseDelta;
            yawDegrees_ = std::remainder(yawDegrees_ + d.x * 0.5f, 360.0f);
            pitchDegrees_ = std::clamp(pitchDegrees_ - d.y * 0.5f, -10.0f, 89.0f);
        }
    }
    ImGui::End();
}

}  // namespace cg::view
