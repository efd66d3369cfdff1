#include "sh_panel.h"

#include "cg/environment.h"
#include "cg/math.h"
#include "cg/parallel.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <imgui.h>

namespace cg::view {

namespace {

// 1.875° texels: fine enough for the sun's disc (about ten texels), coarse enough that
// brute-force irradiance (every sphere pixel against every texel) takes a fraction of a
// second once per environment.
constexpr int kMapWidth = 192, kMapHeight = 96;
constexpr int kSphereSize = 96;
constexpr float kAlbedo = 0.8f;  // the diffuse sphere's kd

// The sun: 3° in radius (six times the real one's, so that the map resolves it), as
// bright as the whole sky together at normal incidence.
constexpr float kSunRadiusDegrees = 3.0f;
const glm::vec3 kSunRadiance(250.0f, 235.0f, 210.0f);
const glm::vec3 kSunDirection = glm::normalize(glm::vec3(0.807f, 0.142f, 0.574f));  // azimuth 10°, elevation 35°

// The sphere is seen from the horizon at azimuth −30°, the map's +z up: the sky's glow
// lights it from the left, the sun from the right.
const glm::vec3 kToCamera(0.8660254f, -0.5f, 0.0f);
const glm::vec3 kCameraRight(0.5f, 0.8660254f, 0.0f);
const glm::vec3 kCameraUp(0.0f, 0.0f, 1.0f);

// The contract's map has its pole on +z; cg::environment has its sky on +y. The rotation
// (x, y, z) -> (x, z, −y) puts the sky's zenith at the map's top row.
glm::vec3 radiance(ShEnvironment environment, glm::vec3 d) {
    glm::vec3 L = cg::environment(glm::vec3(d.x, d.z, -d.y));
    if (environment == ShEnvironment::SkyAndSun &&
        glm::dot(d, kSunDirection) >= std::cos(kSunRadiusDegrees * kRadiansPerDegree)) {
        L += kSunRadiance;
    }
    return L;
}

double millisecondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

float mean(glm::vec3 c) { return (c.r + c.g + c.b) / 3.0f; }
bool finite(glm::vec3 c) { return std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b); }

// Magenta marks what a broken module returned as NaN or Inf, as the lobe panel's sphere does.
const glm::vec3 kBroken(1.0f, 0.0f, 1.0f);

}  // namespace

const char* toString(ShEnvironment environment) {
    return environment == ShEnvironment::Sky ? "sky" : "sun";
}

bool parseShEnvironment(const std::string& text, ShEnvironment& environment) {
    if (text == "sky") environment = ShEnvironment::Sky;
    else if (text == "sun") environment = ShEnvironment::SkyAndSun;
    else return false;
    return true;
}

struct ShPanel::Map {
    std::vector<glm::vec3> texels;      // the contract's EnvironmentMap, row-major from the top
    std::vector<glm::vec3> directions;  // each texel's centre
    std::vector<float> solidAngles;     // each texel's exact solid angle
    Image image;                        // the texels, to show
    std::vector<glm::vec3> normals;     // the sphere's, per pixel; zero outside its disc
    Image bruteSphere;                  // kd E(n)/π by quadrature of every texel
    double bruteMs = 0.0;
    // Both spheres are shown scaled by this, so that the brightest brute-force pixel is
    // just below white: the sun would otherwise clip the whole sphere.
    float sphereExposure = 1.0f;

    EnvironmentMap view() const { return {kMapWidth, kMapHeight, texels.data()}; }

    explicit Map(ShEnvironment environment) : image(kMapWidth, kMapHeight), bruteSphere(kSphereSize, kSphereSize) {
        for (int r = 0; r < kMapHeight; ++r) {
            const float top = kPiF * static_cast<float>(r) / kMapHeight;
            const float bottom = kPiF * static_cast<float>(r + 1) / kMapHeight;
            const float theta = 0.5f * (top + bottom);
            const float omega = (2.0f * kPiF / kMapWidth) * (std::cos(top) - std::cos(bottom));
            for (int c = 0; c < kMapWidth; ++c) {
                const float phi = 2.0f * kPiF * (static_cast<float>(c) + 0.5f) / kMapWidth;
                const glm::vec3 d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
                directions.push_back(d);
                solidAngles.push_back(omega);
                texels.push_back(radiance(environment, d));
                image.at(c, r) = texels.back();
            }
        }
        normals.assign(static_cast<size_t>(kSphereSize) * kSphereSize, glm::vec3(0.0f));
        for (int y = 0; y < kSphereSize; ++y) {
            for (int x = 0; x < kSphereSize; ++x) {
                const float px = 2.0f * (static_cast<float>(x) + 0.5f) / kSphereSize - 1.0f;
                const float py = 1.0f - 2.0f * (static_cast<float>(y) + 0.5f) / kSphereSize;
                const float r2 = px * px + py * py;
                if (r2 > 1.0f) continue;
                normals[static_cast<size_t>(y) * kSphereSize + x] =
                    glm::normalize(px * kCameraRight + py * kCameraUp + std::sqrt(1.0f - r2) * kToCamera);
            }
        }
        // Brute force: E(n) = Σ_t L_t max(n·ω_t, 0) ΔΩ_t over all texels, the reference the
        // SH irradiance converges to as the order grows (the same map, the same texels).
        const auto start = std::chrono::steady_clock::now();
        parallelFor(static_cast<size_t>(kSphereSize) * kSphereSize, [&](size_t p) {
            const glm::vec3 n = normals[p];
            if (n == glm::vec3(0.0f)) {
                bruteSphere.pixels[p] = glm::vec3(0.0f);
                return;
            }
            glm::vec3 E(0.0f);
            for (size_t t = 0; t < texels.size(); ++t) {
                const float c = glm::dot(n, directions[t]);
                if (c > 0.0f) E += texels[t] * (c * solidAngles[t]);
            }
            bruteSphere.pixels[p] = kAlbedo * E / kPiF;
        });
        bruteMs = millisecondsSince(start);
        float top = 0.0f;
        for (const glm::vec3& c : bruteSphere.pixels) top = std::max({top, c.r, c.g, c.b});
        sphereExposure = top > 0.0f ? 0.9f / top : 1.0f;
    }
};

ShPanel::ShPanel() = default;
ShPanel::~ShPanel() = default;

// One order of one module on one map: what a background job of the panel computes.
ShResult ShPanel::compute(const Map& m, const CourseApi& api, int order) {
    ShResult r;
    r.coeffs.assign(static_cast<size_t>(shCoefficientCount(order)), glm::vec3(0.0f));
    r.reconstruction = Image(kMapWidth, kMapHeight);
    r.sphere = Image(kSphereSize, kSphereSize);

    auto start = std::chrono::steady_clock::now();
    api.shProject(m.view(), order, r.coeffs.data());
    r.projectMs = millisecondsSince(start);

    const glm::vec3* coeffs = r.coeffs.data();
    const int L = order;
    start = std::chrono::steady_clock::now();
    parallelFor(m.texels.size(), [&](size_t t) { r.reconstruction.pixels[t] = api.shEvaluate(coeffs, L, m.directions[t]); });
    r.evaluateMs = millisecondsSince(start);

    start = std::chrono::steady_clock::now();
    parallelFor(m.normals.size(), [&](size_t p) {
        const glm::vec3 n = m.normals[p];
        r.sphere.pixels[p] = n == glm::vec3(0.0f) ? glm::vec3(0.0f) : kAlbedo * api.shIrradiance(coeffs, L, n) / kPiF;
    });
    r.irradianceMs = millisecondsSince(start);

    // Relative RMS errors (0 is exact, 1 is as far off as black). A NaN or Inf is left out
    // of them and counted, and drawn magenta.
    double num = 0.0, den = 0.0;
    for (size_t t = 0; t < m.texels.size(); ++t) {
        glm::vec3& got = r.reconstruction.pixels[t];
        if (!finite(got)) {
            ++r.nonFinite;
            got = kBroken;
            continue;
        }
        const glm::vec3 e = got - m.texels[t];
        num += m.solidAngles[t] * mean(e * e);
        den += m.solidAngles[t] * mean(m.texels[t] * m.texels[t]);
    }
    r.reconstructionRms = den > 0.0 ? std::sqrt(num / den) : 0.0;
    num = den = 0.0;
    for (size_t p = 0; p < m.normals.size(); ++p) {
        if (m.normals[p] == glm::vec3(0.0f)) continue;
        glm::vec3& got = r.sphere.pixels[p];
        if (!finite(got)) {
            ++r.nonFinite;
            got = kBroken;
            continue;
        }
        const glm::vec3 want = m.bruteSphere.pixels[p];
        const glm::vec3 e = got - want;
        num += mean(e * e);
        den += mean(want * want);
    }
    r.irradianceRms = den > 0.0 ? std::sqrt(num / den) : 0.0;

    return r;
}

void ShPanel::start(const std::string& key, const CourseModule& course) {
    // On a thread of its own: order 8 costs the solution about a second of shProject and
    // shEvaluate, and brute force as much again for a new environment; the frames go on
    // meanwhile. The module outlives the job (the App keeps its modules to the end, and
    // this panel, destroyed first, waits for the job).
    pendingKey_ = key;
    std::shared_ptr<const Map> map = maps_[static_cast<int>(environment)];
    const ShEnvironment which = environment;
    const int L = order;
    const CourseApi* api = &course.api();
    pending_ = std::async(std::launch::async, [map, which, L, api]() mutable {
        if (!map) map = std::make_shared<const Map>(which);
        return Entry{map, compute(*map, *api, L)};
    });
}

void ShPanel::collect(bool block) {
    if (!pending_.valid()) return;
    if (!block && pending_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
    try {
        Entry e = pending_.get();
        const ShResult& r = e.result;
        // The key is "module|environment|order".
        const std::string name = pendingKey_.substr(0, pendingKey_.find('|'));
        const std::string rest = pendingKey_.substr(name.size() + 1);
        const std::string env = rest.substr(0, rest.find('|'));
        const std::string ord = rest.substr(env.size() + 1);
        std::printf("cg-view: SH %s, order %s (%s): shProject %.2f ms, shEvaluate %dx%d %.2f ms, shIrradiance %dx%d "
                    "%.2f ms, brute force %.1f ms; reconstruction RMS %.2f%%, irradiance RMS %.3f%%%s\n",
                    env.c_str(), ord.c_str(), name.c_str(), r.projectMs, kMapWidth, kMapHeight, r.evaluateMs,
                    kSphereSize, kSphereSize, r.irradianceMs, e.map->bruteMs, 100.0 * r.reconstructionRms,
                    100.0 * r.irradianceRms, r.nonFinite > 0 ? ", with NaN or Inf" : "");
        std::fflush(stdout);
        ShEnvironment which;
        if (parseShEnvironment(env, which)) maps_[static_cast<int>(which)] = e.map;
        results_[pendingKey_] = std::move(e);
        error_.clear();
    } catch (const std::exception& e) {
        error_ = e.what();
        std::fprintf(stderr, "cg-view: spherical harmonics: %s\n", e.what());
    }
}

void ShPanel::draw(const std::string& name, const CourseModule& course, float x, float y, bool wait) {
    if (!open) return;
    ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("spherical harmonics (A4T3)", &open, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::End();
        return;
    }
    int env = static_cast<int>(environment);
    ImGui::RadioButton("sky", &env, 0);
    ImGui::SameLine();
    ImGui::RadioButton("sky and a small sun", &env, 1);
    environment = static_cast<ShEnvironment>(env);
    ImGui::SetNextItemWidth(150.0f);
    ImGui::SliderInt("order", &order, 0, kShMaxOrder);
    order = std::clamp(order, 0, kShMaxOrder);
    ImGui::SameLine();
    ImGui::TextDisabled("%d coefficients", shCoefficientCount(order));

    // The newest request is started once the one before it is done: dragging the slider
    // across several orders computes the last, not each one on the way.
    const std::string key = name + "|" + toString(environment) + "|" + std::to_string(order);
    collect(wait);
    if (results_.find(key) == results_.end() && !pending_.valid()) start(key, course);
    if (wait) collect(true);
    const bool ready = results_.find(key) != results_.end();
    const std::string showKey = ready ? key : shownKey_;
    auto shown = results_.find(showKey);
    if (!error_.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", error_.c_str());
    if (shown == results_.end()) {
        ImGui::TextDisabled("computing order %d ...", order);
        ImGui::End();
        return;
    }
    if (!ready) ImGui::TextDisabled("computing order %d ...; showing the last result", order);
    const Map& m = *shown->second.map;
    const ShResult& r = shown->second.result;
    if (showKey != shownKey_) {
        shownKey_ = showKey;
        envTexture_.upload(m.image);
        reconstructionTexture_.upload(r.reconstruction);
        auto exposed = [&](Image image) {
            for (glm::vec3& c : image.pixels) {
                if (c != kBroken) c *= m.sphereExposure;
            }
            return image;
        };
        shSphereTexture_.upload(exposed(r.sphere));
        bruteSphereTexture_.upload(exposed(m.bruteSphere));
    }
    auto texture = [](const ImageTexture& t) { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(t.id())); };
    const ImVec2 latLong(160.0f, 80.0f);  // the 192 x 96 map, a little smaller: the panel fits beside the other
    ImGui::BeginGroup();
    ImGui::TextUnformatted("environment, lat-long");
    ImGui::Image(texture(envTexture_), latLong);
    ImGui::EndGroup();
    ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::Text("shEvaluate, order %d", static_cast<int>(std::sqrt(static_cast<double>(r.coeffs.size()))) - 1);
    ImGui::Image(texture(reconstructionTexture_), latLong);
    ImGui::EndGroup();
    ImGui::Text("shProject %.2f ms; shEvaluate %.2f ms", r.projectMs, r.evaluateMs);
    ImGui::Text("reconstruction RMS %.2f%% (clamped to 0..1)", 100.0 * r.reconstructionRms);

    const ImVec2 sphere(kSphereSize, kSphereSize);
    ImGui::BeginGroup();
    ImGui::TextUnformatted("shIrradiance kd E/pi");
    ImGui::Image(texture(shSphereTexture_), sphere);
    ImGui::Text("%.2f ms", r.irradianceMs);
    ImGui::EndGroup();
    ImGui::SameLine(0.0f, 32.0f);
    ImGui::BeginGroup();
    ImGui::TextUnformatted("brute force");
    ImGui::Image(texture(bruteSphereTexture_), sphere);
    ImGui::Text("%.0f ms, %d threads", m.bruteMs, parallelism());
    ImGui::EndGroup();
    ImGui::Text("irradiance RMS %.3f%% of brute force", 100.0 * r.irradianceRms);
    ImGui::TextDisabled("kd = %.1f, both at exposure x%.2f", static_cast<double>(kAlbedo),
                        static_cast<double>(m.sphereExposure));
    if (r.nonFinite > 0) {
        ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.4f, 1.0f), "%d values NaN or Inf (magenta)", r.nonFinite);
    }
    // The stubs return zeros: the images are black, and this says why.
    for (const TodoHit& todo : course.todos()) {
        if (todo.tag != "A4T3") continue;
        ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 150, 90, 255));
        ImGui::PushTextWrapPos(ImGui::GetCursorPos().x + 2.0f * latLong.x + 8.0f);
        ImGui::TextWrapped("%s", describeTodo(todo).c_str());
        ImGui::PopTextWrapPos();
        ImGui::PopStyleColor();
    }
    ImGui::End();
}

}  // namespace cg::view
