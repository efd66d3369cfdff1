// The ImGui panel at the right: what is drawn and how, the selected objects' material,
// the plots, and the keys.
#include "app.h"
#include "lobe_plot.h"
#include "material_match.h"

#include "cg/reflection_models.h"

#include <cstdint>
#include <cstdio>
#include <imgui.h>
#include <string>
#include <utility>

namespace cg::view {

namespace {

// preview: what the closed combo shows ("mixed" where the selection's models differ).
bool modelCombo(const char* label, ReflectionModel& model, const char* preview = nullptr) {
    bool changed = false;
    if (ImGui::BeginCombo(label, preview ? preview : toString(model))) {
        for (const ReflectionModelInfo& entry : kReflectionModels) {
            const ReflectionModel m = entry.model;
            if (ImGui::Selectable(toString(m), m == model)) {
                model = m;
                changed = true;
            }
        }
        ImGui::EndCombo();
    }
    return changed;
}

const char* kKeys =
    "left drag   orbit          wheel   zoom\n"
    "right drag  move the light (or shift + left drag)\n"
    "M / shift+M next / previous reflection model\n"
    "S           next shading mode (flat, Gouraud, Phong)\n"
    "G           GL or software path\n"
    "C           side by side: models, impl, paths, off\n"
    "Tab         select the next object (or all)\n"
    "R           reset camera and light\n"
    "H           hide / show this panel\n"
    "P, F12      screenshot (cg-view-N.png)\n"
    "Esc, Q      quit";

}  // namespace

void App::drawPanel(int fbWidth, int fbHeight) {
    const ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
    const float width = static_cast<float>(panelWidth(fbWidth)) / scale.x;
    ImGui::SetNextWindowPos(ImVec2(static_cast<float>(fbWidth) / scale.x - width, 0.0f));
    ImGui::SetNextWindowSize(ImVec2(width, static_cast<float>(fbHeight) / scale.y));
    ImGui::Begin("cg-view", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);

    ImGui::TextWrapped("%s", displayPath(scene_.path).c_str());
    const double ms = times_.recent();
    ImGui::Text("%.1f ms per frame (%.0f fps)", ms, ms > 0.0 ? 1000.0 / ms : 0.0);

    // What draws.
    if (ImGui::BeginCombo("implementation", impl_.c_str())) {
        for (const std::string& name : implementationNames()) {
            if (ImGui::Selectable(name.c_str(), name == impl_)) impl_ = name;
        }
        ImGui::EndCombo();
    }
    int path = path_ == RenderPath::GL ? 0 : 1;
    ImGui::RadioButton("GL", &path, 0);
    ImGui::SameLine();
    ImGui::RadioButton("software", &path, 1);
    path_ = path == 0 ? RenderPath::GL : RenderPath::Software;

    const bool haveOther = config_.hasModule(compareImpl_) && compareImpl_ != impl_;
    const char* compareNames[] = {"off", "two models", "submission | solution", "GL | software"};
    int compare = static_cast<int>(compare_);
    ImGui::Combo("side by side", &compare, compareNames, 4);
    if (compare == static_cast<int>(Compare::Implementations) && !haveOther) {
        compare = static_cast<int>(Compare::None);
    }
    compare_ = static_cast<Compare>(compare);
    if (compare_ == Compare::Implementations) ImGui::TextDisabled("right: %s", compareImpl_.c_str());
    if (compare_ == Compare::Models) {
        if (right_.empty()) startRight();
        // Each side its own material: the sliders, the model menu and M edit the side picked.
        int side = editRight_ ? 1 : 0;
        ImGui::TextUnformatted("edit:");
        ImGui::SameLine();
        ImGui::RadioButton("left", &side, 0);
        ImGui::SameLine();
        ImGui::RadioButton("right", &side, 1);
        editRight_ = side == 1;
        bool matchable = !selectedMaterials().empty();
        for (int i : selectedMaterials()) {
            matchable &= canMatch(scene_.materials[static_cast<size_t>(i)].model, right_[static_cast<size_t>(i)].model);
        }
        ImGui::SameLine();
        if (!matchable) ImGui::BeginDisabled();
        if (ImGui::Button("match left")) matchRight();
        if (!matchable) ImGui::EndDisabled();
        if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
            ImGui::SetTooltip(
                "The right side as the same physical material as the left, in its own model:\n"
                "the highlight's width, Beckmann m = sqrt(2/(n+2)) for Blinn-Phong's n (Walter et al. 2007,\n"
                "between the normalized distributions; a normalization scales a lobe's height, not its\n"
                "width, so blinn-phong and blinn-phong-normalized get the same m), and the specular albedo\n"
                "at normal incidence: Cook-Torrance gets ks = 1, k = 0 and the dielectric eta whose F0 is\n"
                "that albedo (ks for blinn-phong-normalized, ks / C(n) for blinn-phong).\n"
                "Known: blinn-phong, blinn-phong-normalized and cook-torrance among themselves.");
        }
    }

    // What is edited. Each object's entry says its own mode and model; "all objects"
    // says "mixed" where they differ, and then shows no one object's values as all's.
    ImGui::Separator();
    const std::vector<int> objects = selectedObjects();
    const std::vector<int> materials = selectedMaterials();
    std::vector<SceneMaterial>& edit = editedMaterials();
    const auto objectModel = [&](int i) {
        return edit[static_cast<size_t>(scene_.objects[static_cast<size_t>(i)].material)].model;
    };
    bool mixedModes = false, mixedModels = false;
    for (int i : objects) {
        mixedModes |= scene_.objects[static_cast<size_t>(i)].shading != scene_.objects[static_cast<size_t>(objects.front())].shading;
        mixedModels |= objectModel(i) != objectModel(objects.front());
    }
    const auto entry = [&](int i) {
        const SceneObject& o = scene_.objects[static_cast<size_t>(i)];
        return o.name + " (" + toString(o.shading) + " shading, " + toString(objectModel(i)) + ")";
    };
    std::string all = "all objects";
    if (selected_ < 0 && !objects.empty()) {
        all += mixedModes || mixedModels ? " (mixed)"
                                         : std::string(" (") + toString(scene_.objects[static_cast<size_t>(objects.front())].shading) +
                                               " shading, " + toString(objectModel(objects.front())) + ")";
    }
    const std::string current = selected_ < 0 ? all : entry(selected_);
    if (ImGui::BeginCombo("object", current.c_str())) {
        if (ImGui::Selectable(all.c_str(), selected_ < 0)) selected_ = -1;
        for (int i = 0; i < static_cast<int>(scene_.objects.size()); ++i) {
            if (ImGui::Selectable((entry(i) + "##" + std::to_string(i)).c_str(), selected_ == i)) selected_ = i;
        }
        ImGui::EndCombo();
    }
    if (!objects.empty()) {
        // Mixed: no button is on; pressing one sets every object's mode.
        int mode = mixedModes ? -1 : static_cast<int>(scene_.objects[static_cast<size_t>(objects.front())].shading);
        const int before = mode;
        ImGui::RadioButton("flat", &mode, 0);
        ImGui::SameLine();
        ImGui::RadioButton("Gouraud", &mode, 1);
        ImGui::SameLine();
        ImGui::RadioButton("Phong", &mode, 2);
        if (mixedModes) {
            ImGui::SameLine();
            ImGui::TextDisabled("(mixed)");
        }
        if (mode != before) setShading(static_cast<ShadingMode>(mode));
    }
    if (!materials.empty()) {
        // The first selected material is shown; an edit is written to every selected one:
        // the model alone from the model menu, the parameters from their sliders.
        SceneMaterial edited = edit[static_cast<size_t>(materials.front())];
        const bool modelChanged = modelCombo("model", edited.model, mixedModels ? "mixed" : nullptr);
        bool tableChanged = false, changed = false;
        Material& m = edited.params;
        const UsedParams used = usedParams(edited.model);
        std::string shown;  // the parameters offered, for the line on stdout
        if (mixedModels && !modelChanged) {
            // Their parameters mean different things: one model's sliders for all would lie.
            ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
            ImGui::TextWrapped("the objects' models differ: select one to edit its parameters");
            ImGui::PopStyleColor();
            shown = "none (mixed models)";
        } else {
            const std::pair<bool, const char*> names[] = {{used.table, "table"}, {used.kd, "kd"}, {used.ks, "ks"},
                                                          {used.shininess, "shininess"}, {used.microfacet, "roughness, eta, k"},
                                                          {used.alpha, "alpha"}};
            for (const auto& [use, name] : names) {
                if (use) shown += (shown.empty() ? "" : ", ") + std::string(name);
            }
            if (used.table) tableChanged = tableCombo(edited);
            if (used.kd) changed |= ImGui::ColorEdit3("kd", &m.kd.x, ImGuiColorEditFlags_Float);
            if (used.ks) changed |= ImGui::ColorEdit3("ks", &m.ks.x, ImGuiColorEditFlags_Float);
            if (used.shininess) {
                changed |= ImGui::SliderFloat("shininess", &m.shininess, 0.0f, 10000.0f, "%.1f", ImGuiSliderFlags_Logarithmic);
            }
            if (used.microfacet) {
                changed |= ImGui::SliderFloat("roughness", &m.roughness, 1e-3f, 1.0f, "%.3f", ImGuiSliderFlags_Logarithmic);
                changed |= ImGui::SliderFloat3("eta", &m.eta.x, 0.01f, 10.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
                changed |= ImGui::SliderFloat3("k", &m.k.x, 0.0f, 10.0f, "%.2f");
            }
            if (used.alpha) {
                changed |= ImGui::SliderFloat2("alpha", &m.alpha.x, 0.01f, 1.0f, "%.3f", ImGuiSliderFlags_Logarithmic);
            }
        }
        for (int i : materials) {
            SceneMaterial& target = edit[static_cast<size_t>(i)];
            if (modelChanged) target.model = edited.model;
            if (changed) target.params = m;
            if ((modelChanged || tableChanged) && edited.model == ReflectionModel::Tabulated) target.table = edited.table;
        }
        if (modelChanged || tableChanged || changed) attachTables(scene_);  // the right's: in views()
        // Once per change, so that a script (and the tests) can read what the panel offers.
        const std::string side = compare_ != Compare::Models ? "" : editRight_ ? "edit right; " : "edit left; ";
        const std::string line = "cg-view: panel: " + side + "object " + current + "; model " +
                                 (mixedModels ? std::string("mixed") : toString(edited.model)) + "; parameters " + shown;
        if (line != panelLine_) {
            panelLine_ = line;
            std::printf("%s\n", line.c_str());
            std::fflush(stdout);
        }
    }
    if (ImGui::Button("reset camera and light")) resetView();
    ImGui::SameLine();
    if (ImGui::Button("screenshot")) screenshotRequested_ = true;

    ImGui::Separator();
    drawPlots();
    ImGui::Separator();
    drawAssignment4();
    ImGui::Separator();
    if (ImGui::CollapsingHeader("keys")) ImGui::TextUnformatted(kKeys);
    ImGui::End();
}

void App::drawPlots() {
    const std::vector<int> materials = selectedMaterials();
    if (materials.empty()) return;
    const SceneMaterial& material = scene_.materials[static_cast<size_t>(materials.front())];
    ImGui::SliderFloat("light angle", &incidence_, 0.0f, 89.0f, "%.0f deg");

    // Which BRDFs: the left view's, and the right view's where it differs in the BRDF.
    struct Lobe {
        Implementation* impl;
        ReflectionModel model;
        Material params;  // side by side of two models: each side's own
        std::string label;
        unsigned colour;
    };
    std::vector<Lobe> lobes{{&implementation(impl_), material.model, material.params,
                             impl_ + ": " + toString(material.model), IM_COL32(235, 90, 80, 255)}};
    if (compare_ == Compare::Models && !right_.empty()) {
        const SceneMaterial& right = right_[static_cast<size_t>(materials.front())];
        lobes.push_back({&implementation(impl_), right.model, right.params, std::string("right: ") + toString(right.model),
                         IM_COL32(90, 170, 255, 255)});
    } else if (compare_ == Compare::Implementations) {
        lobes.push_back({&implementation(compareImpl_), material.model, material.params,
                         compareImpl_ + ": " + toString(material.model), IM_COL32(90, 170, 255, 255)});
    }
    // Recomputed only when what they show changes: the spheres cost ~10^4 BRDF calls each.
    std::string key = std::to_string(incidence_) + "," + std::to_string(scene_.ambient.x) + "," +
                      std::to_string(scene_.ambient.y) + "," + std::to_string(scene_.ambient.z);
    for (const Lobe& lobe : lobes) {
        key += "|" + lobe.impl->name() + ":" + toString(lobe.model);
        const Material& p = lobe.params;
        const float fields[] = {p.ka.x, p.ka.y, p.ka.z, p.kd.x, p.kd.y, p.kd.z, p.ks.x, p.ks.y, p.ks.z, p.shininess,
                                p.roughness, p.eta.x, p.eta.y, p.eta.z, p.k.x, p.k.y, p.k.z, p.alpha.x, p.alpha.y};
        for (float f : fields) key += "," + std::to_string(f);
        key += p.table ? "|table " + std::to_string(reinterpret_cast<std::uintptr_t>(p.table)) : "";
    }
    if (key != plotKey_) {
        plotKey_ = key;
        plotCurves_.clear();
        plotError_.clear();
        try {
            for (size_t i = 0; i < lobes.size(); ++i) {
                const CourseModule& course = lobes[i].impl->course();
                plotCurves_.push_back(
                    lobeCurve(course, lobes[i].model, lobes[i].params, incidence_, lobes[i].label, lobes[i].colour));
                spheres_[i].upload(litSphere(course, lobes[i].model, lobes[i].params, incidence_, scene_.ambient, 96));
            }
        } catch (const Error& e) {
            plotError_ = e.what();
        }
    }
    if (!plotError_.empty()) {
        ImGui::TextWrapped("plots: %s", plotError_.c_str());
        return;
    }
    ImGui::TextUnformatted("f_r cos theta_v in the plane of incidence");
    drawLobePlot(plotCurves_, incidence_, ImGui::GetContentRegionAvail().x);
    for (size_t i = 0; i < plotCurves_.size(); ++i) {
        if (i > 0) ImGui::SameLine();
        ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(spheres_[i].id())), ImVec2(96, 96));
    }
}

// The measured table of a tabulated material: data/'s files, the scene's and --table's.
bool App::tableCombo(SceneMaterial& material) {
    const std::vector<std::string>& files = tables_.files();
    const int current = material.table ? tables_.find(*material.table) : -1;
    const std::string shown = current >= 0 ? TableLibrary::name(files[static_cast<size_t>(current)]) : "(none)";
    bool changed = false;
    if (ImGui::BeginCombo("table", shown.c_str())) {
        for (int i = 0; i < static_cast<int>(files.size()); ++i) {
            if (!ImGui::Selectable(TableLibrary::name(files[static_cast<size_t>(i)]).c_str(), i == current)) continue;
            try {
                material.table = tables_.sceneTable(i);
                material.params.table = &material.table->view;
                changed = true;
            } catch (const Error& e) {
                report(0, e.what());
            }
        }
        ImGui::EndCombo();
    }
    if (files.empty()) ImGui::TextDisabled("no tables: data/ has no .cgbrdf file");
    return changed;
}

// Assignment 4's panels are windows of their own over the views: they need more room
// than the panel's column.
void App::drawAssignment4() {
    // The windows of the lecture's other views, reopened here once closed.
    ImGui::TextUnformatted("views:");
    ImGui::SameLine();
    ImGui::Checkbox("3D lobe", &lobe3d_.open);
    ImGui::SameLine();
    ImGui::Checkbox("Mach-band profile", &profile_.open);
    // Slide 59's perspective distortion: the rasterizer's interpolation (A toggles it).
    if (ImGui::Checkbox("affine interpolation (software path, A)", &affine_) && affine_) path_ = RenderPath::Software;
    ImGui::TextUnformatted("assignment 4:");
    ImGui::SameLine();
    ImGui::Checkbox("plane of incidence", &poi_.open);
    ImGui::SameLine();
    ImGui::Checkbox("SH", &sh_.open);
}

void App::drawA4Panels(int fbWidth) {
    // Side by side over the views, the SH panel at the left (about 360 pixels wide) and
    // the plane of incidence (about 450) after it, where the views are wide enough.
    const float scale = ImGui::GetIO().DisplayFramebufferScale.x;
    const float viewWidth = static_cast<float>(fbWidth - panelWidth(fbWidth)) / scale;
    const float poiX = sh_.open && viewWidth >= 376.0f + 450.0f ? 376.0f : 8.0f;
    // A module that does not load: the views say so too; the panel closes rather than
    // retrying every frame.
    try {
        if (poi_.open) poi_.draw(impl_, implementation(impl_).course(), poiX, 28.0f, options_.frames > 0);
    } catch (const Error& e) {
        poi_.open = false;
        std::fprintf(stderr, "cg-view: plane of incidence: %s\n", e.what());
    }
    try {
        if (sh_.open) sh_.draw(impl_, implementation(impl_).course(), 8.0f, 28.0f, options_.frames > 0);
    } catch (const Error& e) {
        sh_.open = false;
        std::fprintf(stderr, "cg-view: spherical harmonics: %s\n", e.what());
    }
}

}  // namespace cg::view
