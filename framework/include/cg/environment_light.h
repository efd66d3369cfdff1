#pragma once
// An environment light: a procedural sky and ground that surrounds the scene, so that a
// mirror-like conductor has something to reflect and glass something to show through it.
// It is OUTSIDE the assignments' local-illumination model: the student's functions never
// see it; the framework adds its term to what the student's stages return, and only in a
// scene that asks for it ("environment" in the scene file, meshes/scenes/README.md), so no
// graded scene changes.
//
// One implementation of the baking, here: the sky is baked into a lat-long map (the mirror
// level) and pre-filtered levels for glossy lobes and diffuse irradiance. The software
// path samples these arrays (EnvironmentLight::sample), the GL path the same arrays
// uploaded as textures (cg/environment_light.glsl, the same bilinear arithmetic), so both
// paths agree.
#include "cg/material.h"
#include "cg/shading.h"

#include <glm/vec3.hpp>
#include <memory>
#include <vector>

namespace cg {

// The procedural sky (unbaked): a gradient from the horizon to the zenith, a sun disc with
// a glow, a grey-brown ground with a soft checker that fades towards the horizon.
// Deterministic; radiance in the direction d (unit), before the scene's intensity.
glm::vec3 skyRadiance(glm::vec3 d);

// A lat-long map. Columns are cells of the azimuth (column 0 from -pi, atan2(d.z, d.x));
// rows are nodes of theta from 0 (row 0: the zenith) to pi (the last row: the nadir), so
// that a pole is one row of equal texels and a look-up near it does not depend on the
// azimuth, which is ill-conditioned there (the two paths' atan of a normal that is up but
// for rounding would disagree).
struct LatLongMap {
    int width = 0, height = 0;
    std::vector<glm::vec3> texels;  // row-major, width * height
    // Bilinear: across the azimuth between column centres (i + 0.5) / W, repeating; in
    // theta between rows j / (H - 1). cg/environment_light.glsl does the same arithmetic
    // on texelFetch.
    glm::vec3 sample(glm::vec3 direction) const;
    // The same at lat-long coordinates (environmentUv): a look-up that blends two levels
    // works them out once.
    glm::vec3 sampleUv(float u, float v) const;
};

// The lat-long coordinates in [0, 1]^2 of a unit direction (the GLSL twin is
// cgEnvDirectionToUv).
void environmentUv(glm::vec3 direction, float& u, float& v);

class EnvironmentLight {
public:
    // Level 0 is the mirror map; levels 1 to 5 are filtered with a cosine-power lobe
    // max(0, cos)^p about the look-up direction, p = kLevelExponents[level]; the last
    // (p = 1) is the cosine-weighted hemisphere, i.e. irradiance / pi. The mirror level and
    // the sharpest filtered one (a lobe of about 1/sqrt(256) rad, 3.6 degrees) are 128 x 64
    // (2.8-degree texels); the wider lobes need no more than 64 x 32.
    static constexpr int kLevels = 6;
    static constexpr int kSharpLevels = 2;
    static constexpr int kSharpWidth = 128, kSharpHeight = 64;
    static constexpr int kBlurredWidth = 64, kBlurredHeight = 32;
    static constexpr float kLevelExponents[kLevels] = {1024.0f, 256.0f, 64.0f, 16.0f, 4.0f, 1.0f};

    // Bakes the procedural sky scaled by `intensity` (deterministic: the same arrays on any
    // machine and thread count).
    explicit EnvironmentLight(float intensity);

    float intensity() const { return intensity_; }
    const LatLongMap& level(int i) const { return levels_[i]; }
    const LatLongMap& mirror() const { return levels_[0]; }

    // The radiance seen through a lobe of level `level` (0 to kLevels - 1, fractional:
    // linear between the two levels around it) about `direction`.
    glm::vec3 sample(glm::vec3 direction, float level) const;
    // What a Lambertian surface of albedo 1 reflects: irradiance(n) / pi.
    glm::vec3 diffuse(glm::vec3 n) const { return sample(n, float(kLevels - 1)); }

private:
    float intensity_;
    LatLongMap levels_[kLevels];
};

// The sky at `intensity`, baked once per process while anyone holds it: scenes that ask
// for the same one share it (cg-view loads a scene again on every demo step and reload;
// a bake takes a few hundred milliseconds).
std::shared_ptr<const EnvironmentLight> bakedSky(float intensity);

// The level whose lobe matches a Phong lobe cos^p about the reflected direction.
float environmentLevel(float phongExponent);

// How a material answers the environment, decided once per object (both paths read it;
// the GL path as uEnvKind and uEnvLevel).
enum class EnvironmentKind {
    None = 0,       // the mirror of assignment 1 (its own environment), a measured table
    Diffuse = 1,    // Lambert: kd * irradiance / pi
    Lobe = 2,       // Phong, Blinn-Phong (and normalized), Ward: ks * env(R) + kd * irradiance / pi
    Fresnel = 3,    // Cook-Torrance, opaque: ks F(v.n) env(R) + kd * irradiance / pi
    Glass = 4,      // Cook-Torrance dielectric with kd = 0: F env(R) + (1 - F) env(through the ball)
};
struct EnvironmentResponse {
    EnvironmentKind kind = EnvironmentKind::None;
    float level = 0.0f;  // the glossy lobe's level (EnvironmentLight::sample)
};
EnvironmentResponse environmentResponse(ReflectionModel model, const Material& material);

// The framework's Fresnel per channel (cg::measure::fresnel, the exact complex equations),
// not the student's.
glm::vec3 environmentFresnel(float cosTheta, glm::vec3 eta, glm::vec3 k);

// The term the framework adds at world position p with normal n (not necessarily unit; a
// zero normal adds nothing), seen from `eye`.
glm::vec3 environmentTerm(const EnvironmentLight& light, const EnvironmentResponse& response,
                          const Material& material, glm::vec3 p, glm::vec3 n, glm::vec3 eye);

}  // namespace cg
