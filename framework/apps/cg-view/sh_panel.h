#pragma once
// The spherical-harmonics panel (assignment 4, A4T3): an environment sampled into a
// lat-long map, projected on SH with the module's shProject, and at a live order
// (0 … kShMaxOrder) its reconstruction (shEvaluate) and a diffuse sphere lit by
// shIrradiance, beside the same sphere lit by brute-force quadrature of the map, with the
// RMS errors and the milliseconds of each.
#include "cg/course.h"
#include "cg/image.h"
#include "display.h"

#include <future>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace cg::view {

// The panel's environments: the framework's procedural sky (cg/environment.h), and the
// same sky with a small bright sun, whose sharp edge shows SH's ringing at low orders.
enum class ShEnvironment { Sky = 0, SkyAndSun = 1 };
inline constexpr int kShEnvironmentCount = 2;
const char* toString(ShEnvironment environment);
// "sky" or "sun"; false for any other text.
bool parseShEnvironment(const std::string& text, ShEnvironment& environment);

// What one order of one module gives, computed once (the panel caches it by module,
// environment and order, so dragging the slider back and forth costs nothing).
struct ShResult {
    std::vector<glm::vec3> coeffs;  // shCoefficientCount(order)
    Image reconstruction;           // shEvaluate at every texel of the map
    Image sphere;                   // kd E(n)/π, E from shIrradiance
    double projectMs = 0.0, evaluateMs = 0.0, irradianceMs = 0.0;
    double reconstructionRms = 0.0;  // against the map, solid-angle weighted, relative to the map's RMS
    double irradianceRms = 0.0;      // against brute force over the sphere's pixels, relative
    int nonFinite = 0;               // NaN or Inf values the module returned (drawn magenta)
};

class ShPanel {
public:
    ShPanel();
    ~ShPanel();  // in sh_panel.cpp, where Map is complete
    ShPanel(const ShPanel&) = delete;
    ShPanel& operator=(const ShPanel&) = delete;

    bool open = false;
    int order = 2;
    ShEnvironment environment = ShEnvironment::Sky;

    // Draws the panel's window, when open, at (x, y) the first time, for the module of the
    // implementation `name`. Computes only when the order, the environment or the module
    // changed, in the background (the last result stays on screen meanwhile), and then
    // prints the figures on stdout (one line, for scripts). `wait` (scripted runs,
    // --frames) waits for the computation, so the frame shows its result.
    void draw(const std::string& name, const CourseModule& course, float x, float y, bool wait);

private:
    struct Map;  // an environment sampled, with its brute-force sphere
    struct Entry {
        std::shared_ptr<const Map> map;
        ShResult result;
    };
    static ShResult compute(const Map& map, const CourseApi& api, int order);
    void start(const std::string& key, const CourseModule& course);
    void collect(bool block);

    std::shared_ptr<const Map> maps_[kShEnvironmentCount];
    std::map<std::string, Entry> results_;  // by module, environment and order
    std::string pendingKey_;
    std::future<Entry> pending_;  // one computation at a time
    std::string error_;           // the last computation threw: why
    std::string shownKey_;        // the result the textures hold
    ImageTexture envTexture_, reconstructionTexture_, shSphereTexture_, bruteSphereTexture_;
};

}  // namespace cg::view
