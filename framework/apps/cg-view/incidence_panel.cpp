#include "incidence_panel.h"

#include "cg/error.h"
#include "cg/math.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <imgui.h>

namespace cg::view {

namespace {

constexpr int kSteps = 181;  // θo from −90° to 90° in 1° steps
const glm::vec3 kNormal(0.0f, 0.0f, 1.0f);

// What the sample was made with, as the table's header says (cg-measure's "sample":
// roughness_m, eta, k, substrate_kd; a synthetic table's model, kd, ks, shininess,
// roughness), as the contract's model: Cook-Torrance unless the header names Blinn-Phong.
struct SampleModel {
    bool known = false;
    FitModel model = FitModel::CookTorrance;
    Material material;
    std::string description;  // the parameters, for the legend's line
    std::string missing;      // why there is no such curve
};

bool readRgb(const nlohmann::json& object, const char* key, glm::vec3& out) {
    if (!object.contains(key)) return false;
    const nlohmann::json& a = object[key];
    if (a.is_number()) {
        out = glm::vec3(a.get<float>());
        return true;
    }
    if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() || !a[2].is_number()) return false;
    out = glm::vec3(a[0].get<float>(), a[1].get<float>(), a[2].get<float>());
    return true;
}

std::string rgbText(glm::vec3 c) {
    char text[96];
    std::snprintf(text, sizeof text, "(%.3g, %.3g, %.3g)", static_cast<double>(c.r), static_cast<double>(c.g),
                  static_cast<double>(c.b));
    return text;
}

SampleModel sampleModel(const MeasuredBrdf& table) {
    SampleModel s;
    if (!table.header.contains("sample") || !table.header["sample"].is_object()) {
        s.missing = "the table's header has no \"sample\": no parameters to draw the contract's model at";
        return s;
    }
    const nlohmann::json& sample = table.header["sample"];
    Material& m = s.material;
    m.kd = glm::vec3(0.0f);
    m.ks = glm::vec3(1.0f);  // the microfacets reflect all that Fresnel lets them
    if (!readRgb(sample, "kd", m.kd)) readRgb(sample, "substrate_kd", m.kd);
    readRgb(sample, "ks", m.ks);
    readRgb(sample, "eta", m.eta);
    readRgb(sample, "k", m.k);
    const std::string model = sample.value("model", std::string("cook-torrance"));
    if (model == "blinn-phong") {
        s.model = FitModel::BlinnPhongNormalized;
        if (!sample.contains("shininess") || !sample["shininess"].is_number()) {
            s.missing = "the table's header names Blinn-Phong but no \"shininess\"";
            return s;
        }
        m.shininess = sample["shininess"].get<float>();
        char text[160];
        std::snprintf(text, sizeof text, "blinn-phong at s = %.4g", static_cast<double>(m.shininess));
        s.description = text + std::string("\n          kd ") + rgbText(m.kd) + ", ks " + rgbText(m.ks);
    } else {
        const char* key = sample.contains("roughness_m") ? "roughness_m" : "roughness";
        if (!sample.contains(key) || !sample[key].is_number()) {
            s.missing = "the table's header has no sample.roughness_m (Beckmann's m)";
            return s;
        }
        m.roughness = sample[key].get<float>();
        char text[160];
        std::snprintf(text, sizeof text, "cook-torrance at m = %.3g, ks %s", static_cast<double>(m.roughness),
                      rgbText(m.ks).c_str());
        s.description = text + std::string("\n          eta ") + rgbText(m.eta) + ", k " + rgbText(m.k);
        if (m.kd != glm::vec3(0.0f)) s.description += "\n          kd " + rgbText(m.kd) + " (the substrate)";
    }
    s.known = true;
    return s;
}

// f of a fitted model at its 7 parameters (cg/measured.h's FitModel), through the
// module's own assignment-2 functions, as its fitResidual evaluates it.
glm::vec3 modelBrdf(const CourseApi& api, FitModel model, Material m, const float* params, glm::vec3 l, glm::vec3 v) {
    m.kd = glm::vec3(params[0], params[1], params[2]);
    m.ks = glm::vec3(params[3], params[4], params[5]);
    if (model == FitModel::BlinnPhongNormalized) {
        m.shininess = params[6];
        return api.lambert(m, kNormal, l, v) + api.blinnPhongNormalized(m, kNormal, l, v);
    }
    m.roughness = params[6];
    return api.cookTorrance(m, kNormal, l, v);
}

float pick(glm::vec3 c, int channel) { return channel == 0 ? (c.r + c.g + c.b) / 3.0f : c[channel - 1]; }

struct Curve {
    std::string label;
    ImU32 colour;
    std::vector<float> values;  // kSteps, θo from −90° to 90°
};

struct Dot {
    float thetaODegrees, value;
};

// A step of 1, 2 or 5 times a power of ten giving 3 to 6 ticks over `range`.
double niceStep(double range) {
    if (!(range > 0.0)) return 1.0;
    const double base = std::pow(10.0, std::floor(std::log10(range / 4.0)));
    for (double f : {1.0, 2.0, 5.0, 10.0}) {
        if (range / (base * f) <= 6.0) return base * f;
    }
    return base * 10.0;
}

void dashedVertical(ImDrawList* draw, float x, float top, float bottom, ImU32 colour) {
    for (float y = top; y < bottom; y += 8.0f) draw->AddLine(ImVec2(x, y), ImVec2(x, std::min(y + 4.0f, bottom)), colour);
}

// The cartesian plot: θo on x (−90° to 90°), the value on y (linear from 0, or four
// decades below the top on a log scale), grid, tick labels, the light's and the mirror
// direction's marks, the curves, the table's nodes as dots and the legend.
void drawPlot(const std::vector<Curve>& curves, const std::vector<Dot>& dots, const std::string& dotLabel,
              float thetaI, bool logScale, float width, float height) {
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const float line = ImGui::GetTextLineHeight();
    // The legend goes below the axis title, one line per curve and one for the dots, so
    // that it never hides a lobe.
    int entries = dots.empty() ? 0 : 1;
    for (const Curve& c : curves) entries += c.values.empty() ? 0 : 1;
    const float legendHeight = static_cast<float>(entries) * line + 4.0f;
    ImGui::Dummy(ImVec2(width, height + legendHeight));
    const float left = origin.x + 52.0f, right = origin.x + width - 8.0f;
    const float top = origin.y + 4.0f, bottom = origin.y + height - 2.0f * line - 6.0f;
    draw->AddRectFilled(origin, ImVec2(origin.x + width, origin.y + height + legendHeight), IM_COL32(24, 24, 28, 255));

    float highest = 0.0f;
    for (const Curve& c : curves) {
        for (float v : c.values) highest = std::max(highest, v);
    }
    for (const Dot& d : dots) highest = std::max(highest, d.value);
    if (!(highest > 0.0f)) highest = 1.0f;
    const double yMax = highest * 1.08, yMin = logScale ? highest * 1e-4 : 0.0;
    auto yOf = [&](double v) {
        double t;
        if (logScale) t = (std::log10(std::max(v, yMin)) - std::log10(yMin)) / (std::log10(yMax) - std::log10(yMin));
        else t = (v - yMin) / (yMax - yMin);
        return bottom - static_cast<float>(std::clamp(t, 0.0, 1.0)) * (bottom - top);
    };
    auto xOf = [&](double degrees) { return left + static_cast<float>((degrees + 90.0) / 180.0) * (right - left); };

    const ImU32 grid = IM_COL32(60, 60, 68, 255), axis = IM_COL32(140, 140, 150, 255), label = IM_COL32(190, 190, 190, 255);
    char text[64];
    for (int d = -90; d <= 90; d += 30) {
        const float x = xOf(d);
        draw->AddLine(ImVec2(x, top), ImVec2(x, bottom), d == 0 ? axis : grid);
        std::snprintf(text, sizeof text, "%d", d);
        const float w = ImGui::CalcTextSize(text).x;
        draw->AddText(ImVec2(x - w * 0.5f, bottom + 2.0f), label, text);
    }
    if (logScale) {
        for (double v = std::pow(10.0, std::ceil(std::log10(yMin))); v <= yMax; v *= 10.0) {
            const float y = yOf(v);
            draw->AddLine(ImVec2(left, y), ImVec2(right, y), grid);
            std::snprintf(text, sizeof text, "%.0e", v);
            draw->AddText(ImVec2(origin.x + 2.0f, y - line * 0.5f), label, text);
        }
    } else {
        const double step = niceStep(yMax);
        for (double v = 0.0; v <= yMax; v += step) {
            const float y = yOf(v);
            draw->AddLine(ImVec2(left, y), ImVec2(right, y), v == 0.0 ? axis : grid);
            std::snprintf(text, sizeof text, "%.3g", v);
            draw->AddText(ImVec2(origin.x + 2.0f, y - line * 0.5f), label, text);
        }
    }
    draw->AddRect(ImVec2(left, top), ImVec2(right, bottom), axis);
    const char* xTitle = "theta_o (deg): dphi = 0 | dphi = pi (mirror side)";
    draw->AddText(ImVec2(left + (right - left - ImGui::CalcTextSize(xTitle).x) * 0.5f, bottom + line + 4.0f), label,
                  xTitle);

    // The light's side and the mirror direction, as the polar lobe plot marks them.
    const ImU32 amber = IM_COL32(224, 160, 0, 255);
    draw->AddLine(ImVec2(xOf(-thetaI), top), ImVec2(xOf(-thetaI), bottom), IM_COL32(224, 160, 0, 110));
    dashedVertical(draw, xOf(thetaI), top, bottom, amber);

    draw->PushClipRect(ImVec2(left, top - 1.0f), ImVec2(right, bottom + 1.0f), true);
    for (const Curve& c : curves) {
        if (c.values.empty()) continue;
        for (int i = 0; i < kSteps; ++i) draw->PathLineTo(ImVec2(xOf(-90.0 + i), yOf(c.values[static_cast<size_t>(i)])));
        draw->PathStroke(c.colour, false, 2.0f);
    }
    const ImU32 dotColour = IM_COL32(255, 255, 255, 230);
    for (const Dot& d : dots) draw->AddCircleFilled(ImVec2(xOf(d.thetaODegrees), yOf(d.value)), 2.5f, dotColour);
    draw->PopClipRect();

    float y = origin.y + height;
    for (const Curve& c : curves) {
        if (c.values.empty()) continue;
        draw->AddLine(ImVec2(left + 6.0f, y + line * 0.5f), ImVec2(left + 22.0f, y + line * 0.5f), c.colour, 2.0f);
        draw->AddText(ImVec2(left + 26.0f, y), c.colour, c.label.c_str());
        y += line;
    }
    if (!dots.empty()) {
        draw->AddCircleFilled(ImVec2(left + 14.0f, y + line * 0.5f), 2.5f, dotColour);
        draw->AddText(ImVec2(left + 26.0f, y), dotColour, dotLabel.c_str());
    }
}

}  // namespace

IncidencePanel::Fit& IncidencePanel::fit(const std::string& name, const CourseModule& course,
                                         const std::shared_ptr<const MeasuredBrdf>& measured, const Material& base,
                                         bool wait) {
    const std::string path = tables_.files()[static_cast<size_t>(this->table)];
    const std::string key = name + "|" + path + "|" + fitModelName(fitModel);
    Fit& f = fits_[key];
    if (!f.future.valid() && !f.result && f.error.empty()) {
        // On a thread of its own: Levenberg–Marquardt over a table's cells takes from a
        // fraction of a second to a few, and the frames go on meanwhile. The table and the
        // module outlive it (shared_ptr; the App keeps its modules to the end).
        FitOptions options;
        options.base = base;
        const FitModel model = fitModel;
        const CourseApi* api = &course.api();
        std::shared_ptr<const MeasuredBrdf> t = measured;
        f.future = std::async(std::launch::async, [t, model, api, options] { return fitBrdf(*t, model, *api, options); })
                       .share();
    }
    if (f.future.valid() &&
        (wait || f.future.wait_for(std::chrono::seconds(0)) == std::future_status::ready)) {
        try {
            f.result = f.future.get();
            const FitResult& r = *f.result;
            std::printf("cg-view: fit %s to %s (%s): kd %s, ks %s, %s %.4g; RMS residual %.4g over %d cells, %d "
                        "iterations, %.2f s; %s\n",
                        fitModelName(r.model), TableLibrary::name(path).c_str(), name.c_str(),
                        rgbText(glm::vec3(r.params[0], r.params[1], r.params[2])).c_str(),
                        rgbText(glm::vec3(r.params[3], r.params[4], r.params[5])).c_str(),
                        r.model == FitModel::CookTorrance ? "m" : "s", static_cast<double>(r.params[6]),
                        r.rmsResidual, r.cellCount, r.iterations, r.seconds, r.status.c_str());
        } catch (const Error& e) {
            f.error = e.what();
            std::fprintf(stderr, "cg-view: fit %s to %s: %s\n", fitModelName(fitModel), path.c_str(), e.what());
        }
        f.future = {};
        std::fflush(stdout);
    }
    return f;
}

void IncidencePanel::draw(const std::string& name, const CourseModule& course, float x, float y, bool wait) {
    if (!open) return;
    ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("plane of incidence (A4T1, A4T2)", &open, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::End();
        return;
    }
    const std::vector<std::string>& files = tables_.files();
    if (files.empty()) {
        ImGui::TextWrapped("No measured tables: data/ has no .cgbrdf file; name one with --table.");
        ImGui::End();
        return;
    }
    table = std::clamp(table, 0, static_cast<int>(files.size()) - 1);
    ImGui::SetNextItemWidth(220.0f);
    if (ImGui::BeginCombo("table", TableLibrary::name(files[static_cast<size_t>(table)]).c_str())) {
        for (int i = 0; i < static_cast<int>(files.size()); ++i) {
            if (ImGui::Selectable(TableLibrary::name(files[static_cast<size_t>(i)]).c_str(), i == table)) table = i;
        }
        ImGui::EndCombo();
    }
    std::shared_ptr<const MeasuredBrdf> t;
    try {
        t = tables_.table(table);
    } catch (const Error& e) {
        ImGui::PushTextWrapPos(ImGui::GetCursorPos().x + 430.0f);
        ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", e.what());
        ImGui::PopTextWrapPos();
        ImGui::End();
        return;
    }
    const SampleModel sample = sampleModel(*t);
    ImGui::SameLine();
    ImGui::TextDisabled("%d x %d x %d nodes", t->thetaCount(), t->thetaCount(), t->phiCount());

    ImGui::SetNextItemWidth(220.0f);
    ImGui::SliderFloat("theta_i", &thetaIDegrees, 0.0f, 89.0f, "%.1f deg");
    ImGui::SameLine();
    ImGui::Checkbox("log", &logScale);
    int quantity = withCosine ? 0 : 1;
    ImGui::RadioButton("f cos theta_o", &quantity, 0);
    ImGui::SameLine();
    ImGui::RadioButton("f", &quantity, 1);
    withCosine = quantity == 0;
    ImGui::SameLine();
    const char* channels[] = {"mean of RGB", "red", "green", "blue"};
    ImGui::SetNextItemWidth(120.0f);
    ImGui::Combo("channel", &channel, channels, 4);
    int model = static_cast<int>(fitModel);
    const char* models[] = {fitModelName(FitModel::BlinnPhongNormalized), fitModelName(FitModel::CookTorrance)};
    ImGui::SetNextItemWidth(160.0f);
    ImGui::Combo("fitted model", &model, models, 2);
    fitModel = static_cast<FitModel>(model);

    // The fit's base: Cook-Torrance's Fresnel term is not fitted, it is the sample's.
    Material base;
    if (sample.known) {
        base.eta = sample.material.eta;
        base.k = sample.material.k;
    }
    Fit& f = fit(name, course, t, base, wait);

    const CourseApi& api = course.api();
    const BrdfTable view = t->view();
    const float thetaI = thetaIDegrees * kRadiansPerDegree;
    const glm::vec3 l(-std::sin(thetaI), 0.0f, std::cos(thetaI));
    std::vector<Curve> curves(3);
    curves[0] = {name + ": tableLookup", IM_COL32(235, 90, 80, 255), {}};
    curves[1] = {std::string("fitted ") + fitModelName(fitModel), IM_COL32(60, 205, 255, 255), {}};  // not ImGui's own blue (66, 150, 250)
    curves[2] = {std::string("contract's ") + (sample.model == FitModel::CookTorrance ? "cook-torrance" : "blinn-phong") +
                     " at the sample's (header)",
                 IM_COL32(120, 220, 120, 255), {}};
    const bool fitted = f.result && !f.result->cells.empty();
    int nonFinite = 0;
    for (int s = 0; s < kSteps; ++s) {
        const float thetaO = static_cast<float>(-90 + s) * kRadiansPerDegree;
        const glm::vec3 v(std::sin(thetaO), 0.0f, std::cos(thetaO));
        const float weight = withCosine ? std::max(0.0f, std::cos(thetaO)) : 1.0f;
        auto add = [&](Curve& c, glm::vec3 value) {
            float shown = pick(value, channel) * weight;
            if (!std::isfinite(shown)) {
                ++nonFinite;
                shown = 0.0f;
            }
            c.values.push_back(std::max(shown, 0.0f));
        };
        add(curves[0], api.tableLookup(view, thetaI, std::abs(thetaO), thetaO > 0.0f ? kPiF : 0.0f));
        if (fitted) add(curves[1], modelBrdf(api, fitModel, base, f.result->params.data(), l, v));
        if (sample.known) {
            const Material& m = sample.material;
            const float params[kFitParameterCount] = {m.kd.x, m.kd.y, m.kd.z, m.ks.x, m.ks.y, m.ks.z,
                                                      sample.model == FitModel::CookTorrance ? m.roughness : m.shininess};
            add(curves[2], modelBrdf(api, sample.model, m, params, l, v));
        }
    }
    // The table's own nodes at the θi node nearest the slider, read by the framework:
    // where the student's look-up must pass exactly when θi is on a node.
    const float nodeStep = 90.0f / static_cast<float>(t->thetaCount() - 1);
    const int i = std::clamp(static_cast<int>(std::lround(thetaIDegrees / nodeStep)), 0, t->thetaCount() - 1);
    std::vector<Dot> dots;
    for (int j = 0; j < t->thetaCount(); ++j) {
        const float degrees = static_cast<float>(j) * nodeStep;
        const float weight = withCosine ? std::max(0.0f, std::cos(degrees * kRadiansPerDegree)) : 1.0f;
        dots.push_back({degrees, std::max(0.0f, pick(t->symmetric(i, j, t->phiCount() - 1), channel) * weight)});
        if (j > 0) dots.push_back({-degrees, std::max(0.0f, pick(t->symmetric(i, j, 0), channel) * weight)});
    }
    char dotLabel[64];
    std::snprintf(dotLabel, sizeof dotLabel, "table nodes at theta_i = %.1f deg", static_cast<double>(i * nodeStep));

    ImGui::TextUnformatted(withCosine ? "f cos theta_o (1/sr)" : "f (1/sr)");
    drawPlot(curves, dots, dotLabel, thetaIDegrees, logScale, 430.0f, 250.0f);
    if (nonFinite > 0) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%d values NaN or Inf (drawn as 0)", nonFinite);

    // What the fit found, and what the contract's curve is.
    ImGui::PushTextWrapPos(ImGui::GetCursorPos().x + 430.0f);
    if (!f.error.empty()) {
        ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "fit: %s", f.error.c_str());
    } else if (!f.result) {
        ImGui::TextDisabled("fitting %s to %s ...", fitModelName(fitModel),
                            TableLibrary::name(files[static_cast<size_t>(table)]).c_str());
    } else if (!fitted) {
        // Stopped before it had parameters worth drawing (a stub's zeros, a NaN): why.
        ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "fit %s: %s", fitModelName(f.result->model),
                           f.result->status.c_str());
    } else {
        const FitResult& r = *f.result;
        // One number per line where ImGui would otherwise wrap inside one (it breaks at
        // commas and full stops).
        const ImVec4 blue(0.45f, 0.82f, 1.0f, 1.0f);
        ImGui::TextColored(blue, "fit: %s = %.4g, RMS residual %.4g (start %.4g)",
                           r.model == FitModel::CookTorrance ? "m" : "s", static_cast<double>(r.params[6]),
                           r.rmsResidual, r.initialRmsResidual);
        ImGui::TextColored(blue, "     kd %s, ks %s", rgbText(glm::vec3(r.params[0], r.params[1], r.params[2])).c_str(),
                           rgbText(glm::vec3(r.params[3], r.params[4], r.params[5])).c_str());
        ImGui::TextDisabled("%d cells, %d iterations, %.2f s: %s", r.cellCount, r.iterations, r.seconds,
                            r.status.c_str());
    }
    if (sample.known) {
        ImGui::TextColored(ImVec4(0.5f, 0.85f, 0.5f, 1.0f), "contract: %s", sample.description.c_str());
    } else {
        ImGui::TextDisabled("contract's model: %s", sample.missing.c_str());
    }
    for (const TodoHit& todo : course.todos()) {
        if (todo.tag != "A4T1" && todo.tag != "A4T2") continue;
        ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.35f, 1.0f), "%s", describeTodo(todo).c_str());
    }
    ImGui::PopTextWrapPos();
    ImGui::End();
}

}  // namespace cg::view
