#pragma once
// The 3D lobe: f_r·cos θv over the whole hemisphere of view directions for one incoming
// direction, as the gonioreflectometer of slides 12–14 measures it, drawn as a shaded
// surface with ImGui's draw list. The plane-of-incidence plot (lobe_plot.h) is one slice
// of it; this view shows what the slice cannot, e.g. Ward's anisotropy.
#include "cg/course.h"
#include "cg/fit.h"
#include "cg/scene.h"

#include <future>
#include <glm/vec3.hpp>
#include <memory>
#include <string>
#include <vector>

namespace cg::view {

// The frame of cg/lobe.h: n = +z, the light in the xz plane from −x at `incidenceDegrees`
// (l = (−sin θi, 0, cos θi)), its mirror direction R(L) = (sin θi, 0, cos θi). Ward's
// tangent for this n is +y (module_glue/dispatch.cpp), so its two roughnesses stretch the
// lobe along y and along x: the view samples the module's BRDF, it reinterprets nothing.
glm::vec3 lobeLightDirection(float incidenceDegrees);
glm::vec3 lobeMirrorDirection(float incidenceDegrees);

// f_r·cos θv (the mean of the channels, as the 2D plot) on a grid of view directions:
// rows θv = 90°·t/(thetaSteps−1), t = 0..thetaSteps−1 (row 0 is N itself), columns
// φ = 360°·p/phiSteps from +x towards +y. Non-finite or negative values are stored as 0,
// as the 2D plot does, so one broken sample cannot wreck the scale.
struct LobeHemisphere {
    int thetaSteps = 0, phiSteps = 0;
    std::vector<float> values;  // row-major: values[t * phiSteps + p]
    float maximum = 0.0f;
    float at(int t, int p) const { return values[static_cast<size_t>(t * phiSteps + p)]; }
    static glm::vec3 direction(int t, int p, int thetaSteps, int phiSteps);
};

LobeHemisphere lobeHemisphere(const CourseModule& course, ReflectionModel model, const Material& material,
                              float incidenceDegrees, int thetaSteps = 31, int phiSteps = 72);

// Assignment 4: the model a fit of a measured table gives, as a material and the
// reflection model that evaluates it as the module's fitResidual does (Lambert plus
// normalized Blinn-Phong, or Cook-Torrance alone): `base` keeps eta and k, which are not fitted.
struct FittedLobeModel {
    ReflectionModel model;
    Material material;
};
FittedLobeModel fittedLobeModel(const FitResult& fit, const Material& base);
// The base of a fit of `table`: `material` with the Fresnel term (eta, k) of the sample the
// table's header names (cg-measure writes it; a gold table is a conductor), where it does.
Material fitBase(const MeasuredBrdf& table, const Material& material);

// The window that shows it. The samples are recomputed only when the module, the model,
// the material or the incoming direction change (a key of all of them); the rotation is
// the lecturer's, by the sliders or by dragging in the view.
class Lobe3dPanel {
public:
    bool open = false;
    // Draws the window at (x, y) of the given width; `incidenceDegrees` is the plots'
    // shared light angle, which the window's own slider edits too.
    // A tabulated material with a table also shows the model fitted to that table
    // (Cook-Torrance, fitted once per module and table in the background) as a wire
    // over the measured lobe.
    void draw(const std::string& implementation, const CourseModule& course, const SceneMaterial& material,
              float& incidenceDegrees, float x, float y, float width);

private:
    std::string key_, error_;
    LobeHemisphere samples_, fitted_;
    std::string fitKey_, fitStatus_;
    std::shared_future<FitResult> fit_;
    bool fitReady_ = false;
    Material fitBase_;
    float yawDegrees_ = -35.0f, pitchDegrees_ = 25.0f;
};

}  // namespace cg::view
