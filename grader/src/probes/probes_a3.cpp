// Probes of assignment 3 (assignments/include/cg/shading.h): the illumination sum and the
// stages of flat, Gouraud and Phong shading, each fed a packed ShadingUniforms (the same
// layout for all five, so that the GLSL twins can read the same references) and its own
// arguments.
//
// The suspects recompute the illumination in the parent with one mistake each, so the
// materials are those whose BRDF is a line here: Lambert, Phong and Blinn-Phong (with
// their Lambertian part, as evaluateBrdf gives them). Cook-Torrance is left to the image
// tests (A3.metals): what these tests check, the sum over the lights and the stages
// around it, does not depend on the model.
#include "probes/probes_a3.h"
#include "cg/math.h"

#include <algorithm>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace cg::grader {

namespace {

// --- the packed uniforms (probes_a3.h) ------------------------------------------

// What a probe prints of the uniforms: only what the function reads.
struct Shown {
    bool transform;  // model and normalMatrix
    bool clip;       // viewProjection
    bool lighting;   // eye, model, material, ambient, lights
};

std::vector<Field> uniformFields(Shown shown) {
    std::vector<Field> fields;
    for (const UniformField& u : uniformLayout()) {
        const bool printed = u.part == UniformField::Transform ? shown.transform
                             : u.part == UniformField::Clip    ? shown.clip
                             : u.part == UniformField::Lighting ? shown.lighting
                                                                : false;
        fields.push_back({u.field.name, u.field.width, printed});
    }
    return fields;
}

void put4(float* out, glm::vec4 v) {
    for (int i = 0; i < 4; ++i) out[i] = v[i];
}
void append(std::vector<float>& out, const float* values, int count) { out.insert(out.end(), values, values + count); }
void append(std::vector<float>& out, glm::vec3 v) { out.insert(out.end(), {v.x, v.y, v.z}); }

// The uniforms with their lights; uniforms() points into this object, so take it from
// the copy that is used.
struct Packed {
    glm::mat4 model{1.0f};
    glm::mat3 normalMatrix{1.0f};
    glm::mat4 viewProjection{1.0f};
    glm::vec3 eye{0.0f, 0.0f, 5.0f};
    ReflectionModel reflectionModel = ReflectionModel::Lambert;
    Material material;
    glm::vec3 ambient{0.0f};
    int pointLightCount = 0;
    PointLight pointLights[kPointLights] = {};
    int directionalLightCount = 0;
    DirectionalLight directionalLights[kDirectionalLights] = {};

    ShadingUniforms uniforms() const {
        ShadingUniforms u;
        u.model = model;
        u.normalMatrix = normalMatrix;
        u.viewProjection = viewProjection;
        u.eye = eye;
        u.reflectionModel = reflectionModel;
        u.material = material;
        u.ambient = ambient;
        u.pointLights = pointLights;
        u.pointLightCount = pointLightCount;
        u.directionalLights = directionalLights;
        u.directionalLightCount = directionalLightCount;
        return u;
    }
    void setModel(const glm::mat4& m) {
        model = m;
        normalMatrix = glm::transpose(glm::inverse(glm::mat3(m)));
    }
};

int count(float value, int most) { return std::clamp(static_cast<int>(value), 0, most); }

Packed unpackUniforms(const float* in) {
    Packed p;
    p.model = glm::mat4(1.0f);
    for (int i = 0; i < 16; ++i) p.model[i / 4][i % 4] = in[i];
    for (int i = 0; i < 9; ++i) p.normalMatrix[i / 3][i % 3] = in[16 + i];
    for (int i = 0; i < 16; ++i) p.viewProjection[i / 4][i % 4] = in[25 + i];
    p.eye = vec(in + 41);
    p.reflectionModel = static_cast<ReflectionModel>(count(in[44], static_cast<int>(ReflectionModel::Mirror)));
    p.material = materialAt(in + 45);
    const float* rest = in + 45 + kMaterialWidth;
    p.ambient = vec(rest);
    p.pointLightCount = count(rest[3], kPointLights);
    for (int i = 0; i < kPointLights; ++i) p.pointLights[i] = {vec(rest + 4 + 6 * i), vec(rest + 7 + 6 * i)};
    const float* dir = rest + 4 + 6 * kPointLights;
    p.directionalLightCount = count(dir[0], kDirectionalLights);
    for (int i = 0; i < kDirectionalLights; ++i) p.directionalLights[i] = {vec(dir + 1 + 6 * i), vec(dir + 4 + 6 * i)};
    return p;
}

void appendUniforms(const Packed& p, std::vector<float>& out) {
    const glm::mat4 model = p.model, clip = p.viewProjection;
    const glm::mat3 normal = p.normalMatrix;
    append(out, &model[0][0], 16);
    append(out, &normal[0][0], 9);
    append(out, &clip[0][0], 16);
    append(out, p.eye);
    out.push_back(static_cast<float>(static_cast<int>(p.reflectionModel)));
    appendMaterial(p.material, out);
    append(out, p.ambient);
    out.push_back(static_cast<float>(p.pointLightCount));
    for (const PointLight& l : p.pointLights) append(out, l.position), append(out, l.intensity);
    out.push_back(static_cast<float>(p.directionalLightCount));
    for (const DirectionalLight& l : p.directionalLights) append(out, l.direction), append(out, l.irradiance);
}

ProbeInput packInput(const Packed& p, std::initializer_list<glm::vec3> arguments, std::string label) {
    ProbeInput in;
    appendUniforms(p, in.values);
    for (glm::vec3 a : arguments) append(in.values, a);
    in.label = std::move(label);
    return in;
}

// "Blinn-Phong, 2 point lights, 1 directional light": what a random input is, at a glance.
std::string describeLights(const Packed& p) {
    const char* model = p.reflectionModel == ReflectionModel::Lambert ? "Lambert"
                        : p.reflectionModel == ReflectionModel::Phong ? "Phong"
                                                                      : "Blinn-Phong";
    auto lights = [](int n, const char* kind) {
        return std::to_string(n) + " " + kind + (n == 1 ? " light" : " lights");
    };
    return std::string(model) + ", " + lights(p.pointLightCount, "point") + ", " +
           lights(p.directionalLightCount, "directional");
}

// --- seeded random uniforms ---------------------------------------------------

float logUniform(Rng& rng, float lo, float hi) { return lo * std::pow(hi / lo, rng.uniform()); }
glm::vec3 uniform3(Rng& rng, float lo, float hi) {
    return glm::vec3(rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi));
}

// Rotation about a random axis, a scale that is non-uniform four times in five (so that
// the normal matrix differs from the model matrix), a translation.
glm::mat4 randomModel(Rng& rng) {
    glm::vec3 scale = uniform3(rng, 0.4f, 2.5f);
    if (rng.uniform() < 0.2f) scale = glm::vec3(scale.x);
    const glm::mat4 r = glm::rotate(glm::mat4(1.0f), rng.uniform(0.3f, 6.0f), rng.unitVector());
    const glm::mat4 t = glm::translate(glm::mat4(1.0f), uniform3(rng, -1.5f, 1.5f));
    return t * r * glm::scale(glm::mat4(1.0f), scale);
}

glm::mat4 cameraAt(glm::vec3 eye) {
    return glm::perspective(glm::radians(45.0f), 4.0f / 3.0f, 0.1f, 100.0f) *
           glm::lookAt(eye, glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
}

Packed randomUniforms(Rng& rng) {
    Packed p;
    p.setModel(randomModel(rng));
    p.eye = rng.unitVector() * rng.uniform(3.0f, 8.0f);
    if (std::fabs(p.eye.x) + std::fabs(p.eye.z) < 0.5f) p.eye.x += 1.0f;  // lookAt needs eye - centre off the y axis
    p.viewProjection = cameraAt(p.eye);
    const float model = rng.uniform();
    p.reflectionModel = model < 0.35f ? ReflectionModel::Lambert
                        : model < 0.55f ? ReflectionModel::Phong
                                        : ReflectionModel::BlinnPhong;
    Material& m = p.material;
    m.ka = uniform3(rng, 0.0f, 1.0f);
    m.kd = uniform3(rng, 0.0f, 1.0f);
    m.ks = uniform3(rng, 0.0f, 1.0f);
    m.shininess = logUniform(rng, 1.0f, 200.0f);
    m.roughness = logUniform(rng, 0.05f, 1.0f);
    m.eta = uniform3(rng, 0.2f, 3.0f);
    m.k = uniform3(rng, 0.0f, 4.0f);
    m.alpha = glm::vec2(0.2f);
    p.ambient = rng.uniform() < 0.1f ? glm::vec3(0.0f) : uniform3(rng, 0.0f, 0.3f);
    const float u = rng.uniform();
    p.pointLightCount = u < 0.1f ? 0 : u < 0.55f ? 1 : 2;
    for (PointLight& l : p.pointLights) {
        l.position = rng.unitVector() * rng.uniform(3.0f, 10.0f);  // d >= 1.2 from every surface point
        l.intensity = uniform3(rng, 0.0f, 20.0f);
    }
    p.directionalLightCount = rng.uniform() < 0.6f ? 1 : 0;
    if (p.pointLightCount == 0) p.directionalLightCount = 1;
    for (DirectionalLight& l : p.directionalLights) {
        l.direction = rng.unitVector();
        l.irradiance = uniform3(rng, 0.0f, 2.0f);
    }
    return p;
}

// A surface point near the origin and a normal that mostly faces the eye (a surface seen
// from behind reflects nothing but the ambient term), tilted towards the first light now
// and then so that highlights occur.
void randomSurface(Rng& rng, const Packed& p, glm::vec3& position, glm::vec3& n) {
    position = uniform3(rng, -1.0f, 1.0f);
    const glm::vec3 toEye = glm::normalize(p.eye - position);
    n = rng.uniform() < 0.9f ? rng.hemisphere(toEye) : rng.unitVector();
    if (p.pointLightCount > 0 && rng.uniform() < 0.3f) {
        const glm::vec3 h = glm::normalize(glm::normalize(p.pointLights[0].position - position) + toEye);
        if (std::isfinite(h.x)) n = glm::normalize(h + 0.1f * rng.unitVector());
    }
}

// --- the illumination in the parent, with or without one mistake ----------------

struct Mistake {
    bool lightNotNormalized = false;
    bool noInverseSquare = false;
    bool noClamp = false;        // and a BRDF that is not 0 below the surface
    bool noCosine = false;
    bool noAmbient = false;
    bool ambientPerLight = false;
    bool directionalBackwards = false;
    bool viewBackwards = false;
    bool viewFromOrigin = false;  // the camera taken to be at the origin
};

glm::vec3 halfVector(glm::vec3 l, glm::vec3 v) {
    const glm::vec3 s = l + v;
    const float length = glm::length(s);
    return length >= 1e-6f ? s / length : glm::vec3(0.0f);
}

// The framework's evaluateBrdf with the solution's A2 functions, for the models the
// random inputs use (see the top of the file).
glm::vec3 brdf(const Packed& p, glm::vec3 n, glm::vec3 l, glm::vec3 v, bool guarded) {
    if (guarded && !aboveSurface(n, l, v)) return glm::vec3(0.0f);
    const Material& m = p.material;
    const glm::vec3 diffuse = m.kd / kPiF;
    if (p.reflectionModel == ReflectionModel::Lambert) return diffuse;
    const float c = p.reflectionModel == ReflectionModel::Phong ? glm::dot(2.0f * glm::dot(l, n) * n - l, v)
                                                                : glm::dot(n, halfVector(l, v));
    return diffuse + m.ks * std::pow(std::max(c, 0.0f), m.shininess);
}

glm::vec3 shade(const Packed& p, glm::vec3 position, glm::vec3 n, const Mistake& k = {}) {
    const Material& m = p.material;
    glm::vec3 v = k.viewFromOrigin ? glm::normalize(-position) : glm::normalize(p.eye - position);
    if (k.viewBackwards) v = -v;
    const glm::vec3 ambient = m.ka * p.ambient;
    glm::vec3 radiance = k.noAmbient || k.ambientPerLight ? glm::vec3(0.0f) : ambient;
    auto add = [&](glm::vec3 l, glm::vec3 irradiance) {
        if (k.ambientPerLight) radiance += ambient;
        const float cosine = glm::dot(n, l);
        if (!k.noClamp && cosine <= 0.0f) return;
        radiance += brdf(p, n, l, v, !k.noClamp) * irradiance * (k.noCosine ? 1.0f : cosine);
    };
    for (int i = 0; i < p.pointLightCount; ++i) {
        const glm::vec3 toLight = p.pointLights[i].position - position;
        const float d2 = glm::dot(toLight, toLight);
        if (!(d2 > 0.0f)) continue;
        const glm::vec3 l = k.lightNotNormalized ? toLight : toLight / std::sqrt(d2);
        add(l, k.noInverseSquare ? p.pointLights[i].intensity : p.pointLights[i].intensity / d2);
    }
    for (int i = 0; i < p.directionalLightCount; ++i) {
        const glm::vec3 l = p.directionalLights[i].direction;
        add(k.directionalBackwards ? -l : l, p.directionalLights[i].irradiance);
    }
    return radiance;
}

glm::vec3 transformPoint(const glm::mat4& m, glm::vec3 p) { return glm::vec3(m * glm::vec4(p, 1.0f)); }

// --- illuminate -------------------------------------------------------------------

// n random settings, each a surface point and normal that `arguments` makes into the
// function's own arguments (false: try another).
template <typename Arguments>
std::vector<ProbeInput> randomInputs(Rng& rng, int n, Arguments arguments) {
    std::vector<ProbeInput> inputs;
    while (static_cast<int>(inputs.size()) < n) {
        const Packed p = randomUniforms(rng);
        glm::vec3 position, normal;
        randomSurface(rng, p, position, normal);
        std::vector<glm::vec3> args;
        if (!arguments(rng, p, position, normal, args)) continue;
        ProbeInput in;
        appendUniforms(p, in.values);
        for (glm::vec3 a : args) append(in.values, a);
        in.label = describeLights(p);
        inputs.push_back(std::move(in));
    }
    return inputs;
}

std::vector<ProbeInput> illuminateRandom(Rng& rng, int n) {
    return randomInputs(rng, n, [](Rng&, const Packed&, glm::vec3 position, glm::vec3 normal, std::vector<glm::vec3>& args) {
        args = {position, normal};
        return true;
    });
}

// A plain setting for the extreme cases: Lambert or Blinn-Phong, no lights, eye above
// the surface point (0.25, -0.5, 0) with n = +z.
Packed basePacked(ReflectionModel model) {
    Packed p;
    p.eye = glm::vec3(0.25f, -0.5f, 4.0f);
    p.viewProjection = cameraAt(glm::vec3(1.0f, 2.0f, 5.0f));
    p.reflectionModel = model;
    p.material.ka = glm::vec3(0.2f, 0.3f, 0.4f);
    p.material.kd = glm::vec3(0.6f, 0.5f, 0.4f);
    p.material.ks = glm::vec3(0.5f);
    p.material.shininess = 20.0f;
    p.ambient = glm::vec3(0.1f, 0.2f, 0.3f);
    return p;
}
Packed withPoint(Packed p, glm::vec3 position, glm::vec3 intensity = glm::vec3(2.0f, 3.0f, 4.0f)) {
    p.pointLights[p.pointLightCount++] = {position, intensity};
    return p;
}
Packed withModel(Packed p, const glm::mat4& model) {
    p.setModel(model);
    return p;
}
Packed withDirectional(Packed p, glm::vec3 direction, glm::vec3 irradiance = glm::vec3(1.0f, 0.8f, 0.6f)) {
    p.directionalLights[p.directionalLightCount++] = {direction, irradiance};
    return p;
}

std::vector<ProbeInput> illuminateExtreme() {
    const glm::vec3 x(0.25f, -0.5f, 0.0f), z(0.0f, 0.0f, 1.0f);
    const Packed lambert = basePacked(ReflectionModel::Lambert), blinn = basePacked(ReflectionModel::BlinnPhong);
    const glm::vec3 grazing = glm::normalize(glm::vec3(1.0f, 0.0f, 1e-7f));
    Packed dark = withPoint(lambert, x + glm::vec3(1, 2, 2));
    dark.ambient = glm::vec3(0.0f);
    return {
        packInput(lambert, {x, z}, "no lights: the ambient term alone"),
        packInput(dark, {x, z}, "u.ambient = 0: the light alone"),
        packInput(withDirectional(lambert, grazing), {x, z}, "grazing directional light: N.L = 1e-7"),
        packInput(withPoint(lambert, x + glm::vec3(3.0f, 0.0f, 3e-7f)), {x, z}, "grazing point light: N.L = 1e-7"),
        packInput(withPoint(lambert, x + glm::vec3(0.5f, 1.0f, -2.0f)), {x, z}, "point light behind the surface"),
        packInput(withDirectional(blinn, glm::vec3(0.6f, 0.0f, -0.8f)), {x, z}, "directional light behind the surface"),
        packInput(withPoint(withDirectional(lambert, glm::vec3(0.6f, 0.0f, 0.8f)), x), {x, z},
                  "a point light exactly at the surface point (d = 0) lights nothing"),
        packInput(withPoint(lambert, x + glm::vec3(0.0f, 0.0f, 1e-3f), glm::vec3(1e-6f, 2e-6f, 3e-6f)), {x, z},
                  "point light at distance d = 1e-3 along n"),
        packInput(withPoint(lambert, x + glm::vec3(600.0f, 0.0f, 800.0f), glm::vec3(1e6f, 2e6f, 3e6f)), {x, z},
                  "point light at distance d = 1e3"),
        packInput(withPoint(blinn, x + glm::vec3(0.0f, 0.0f, 2.0f)), {x, z}, "Blinn-Phong: L = V = N"),
        packInput(withPoint(blinn, x + glm::vec3(0.0f, 3.0f, 4.0f)), {x, z}, "Blinn-Phong: light at 37 degrees"),
        packInput(withDirectional(withPoint(blinn, x + glm::vec3(-1.0f, 1.0f, 1.0f)), glm::vec3(0.0f, 0.6f, 0.8f)),
                  {x, z}, "Blinn-Phong: a point and a directional light"),
        packInput(withPoint(blinn, x + glm::vec3(0.0f, 3.0f, 4.0f)), {x, -z}, "n = -z: facing away from the eye and the light"),
    };
}

// --- flatColour -----------------------------------------------------------------

glm::vec3 flatWith(const Packed& p, glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, bool atCorner, bool objectSpace) {
    const glm::vec3 w0 = objectSpace ? p0 : transformPoint(p.model, p0);
    const glm::vec3 w1 = objectSpace ? p1 : transformPoint(p.model, p1);
    const glm::vec3 w2 = objectSpace ? p2 : transformPoint(p.model, p2);
    const glm::vec3 c = glm::cross(w1 - w0, w2 - w0);
    const float length = glm::length(c);
    if (!(length > 0.0f)) return p.material.ka * p.ambient;
    return shade(p, atCorner ? w0 : (w0 + w1 + w2) / 3.0f, c / length);
}

// A triangle of the object whose centroid lies in the random surface's place.
std::vector<ProbeInput> flatRandom(Rng& rng, int n) {
    return randomInputs(rng, n, [](Rng& r, const Packed& p, glm::vec3 centre, glm::vec3 normal, std::vector<glm::vec3>& args) {
        // Counter-clockwise around the world normal, then back to object space.
        glm::vec3 t = glm::normalize(glm::cross(normal, std::fabs(normal.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
        const glm::vec3 b = glm::cross(normal, t);
        const float size = logUniform(r, 0.05f, 0.8f);
        const glm::mat4 toObject = glm::inverse(p.model);
        glm::vec3 corners[3];
        for (int k = 0; k < 3; ++k) {
            const float a = 2.0944f * static_cast<float>(k) + r.uniform(-0.4f, 0.4f);
            corners[k] = transformPoint(toObject, centre + size * (std::cos(a) * t + std::sin(a) * b));
        }
        args = {corners[0], corners[1], corners[2]};
        return glm::length(glm::cross(corners[1] - corners[0], corners[2] - corners[0])) >= 1e-4f;  // no slivers
    });
}

std::vector<ProbeInput> flatExtreme() {
    const Packed lambert = withPoint(basePacked(ReflectionModel::Lambert), glm::vec3(1.0f, 0.5f, 3.0f));
    const Packed stretched = withModel(lambert, glm::scale(glm::mat4(1.0f), glm::vec3(4.0f, 1.0f, 0.25f)));
    const Packed turned = withModel(lambert, glm::rotate(glm::mat4(1.0f), 1.2f, glm::vec3(1.0f, 0.0f, 0.0f)));
    const glm::vec3 a(0.0f, 0.0f, 0.0f), b(1.0f, 0.0f, 0.0f), c(0.0f, 1.0f, 0.0f), d(0.5f, 0.5f, 1.0f);
    return {
        packInput(lambert, {a, b, c}, "a triangle in z = 0, counter-clockwise seen from the light"),
        packInput(lambert, {a, c, b}, "the same triangle clockwise: it faces away from the light"),
        packInput(stretched, {a, b, d}, "non-uniform scale (4, 1, 0.25): the face normal of the world corners"),
        packInput(turned, {a, b, c}, "a rotated model"),
        packInput(lambert, {d, d, d}, "all three corners equal (no face normal): the ambient term alone"),
        packInput(lambert, {a, b, 2.0f * b}, "collinear corners (no face normal): the ambient term alone"),
        packInput(basePacked(ReflectionModel::Lambert), {a, b, c}, "no lights"),
    };
}

// --- the vertex stages -------------------------------------------------------------

// A vertex of the object whose world position and normal are a random surface's.
std::vector<ProbeInput> vertexRandom(Rng& rng, int n) {
    return randomInputs(rng, n, [](Rng&, const Packed& p, glm::vec3 position, glm::vec3 normal, std::vector<glm::vec3>& args) {
        // The object-space normal n_o with normalMatrix n_o parallel to the world normal.
        args = {transformPoint(glm::inverse(p.model), position), glm::normalize(glm::transpose(glm::mat3(p.model)) * normal)};
        return true;
    });
}

std::vector<ProbeInput> gouraudExtreme() {
    const Packed lit = withPoint(basePacked(ReflectionModel::BlinnPhong), glm::vec3(1.0f, 0.5f, 3.0f));
    const Packed stretched = withModel(lit, glm::scale(glm::mat4(1.0f), glm::vec3(10.0f, 1.0f, 0.1f)));
    const Packed moved = withModel(lit, glm::translate(glm::mat4(1.0f), glm::vec3(0.25f, -0.5f, 0.0f)) *
                                            glm::rotate(glm::mat4(1.0f), 0.5f, glm::vec3(0.0f, 1.0f, 0.0f)));
    Packed dark = lit;
    dark.ambient = glm::vec3(0.0f);
    const glm::vec3 o(0.0f), z(0.0f, 0.0f, 1.0f), slanted = glm::normalize(glm::vec3(1.0f, 0.0f, 1.0f));
    return {
        packInput(lit, {o, z}, "identity model"),
        packInput(stretched, {o, slanted}, "non-uniform scale (10, 1, 0.1): u.normalMatrix is not u.model"),
        packInput(moved, {glm::vec3(0.5f, 0.0f, 0.0f), slanted}, "a translated, rotated model"),
        packInput(dark, {o, z}, "u.ambient = 0"),
        packInput(basePacked(ReflectionModel::BlinnPhong), {o, z}, "no lights: the ambient term alone"),
        packInput(lit, {o, -z}, "the light behind the vertex"),
    };
}

std::vector<ProbeInput> phongVertexExtreme() {
    std::vector<ProbeInput> cases = gouraudExtreme();
    cases.resize(3);  // what phongVertex reads: the transforms
    return cases;
}

struct VertexArgs {
    Packed p;
    glm::vec3 position, normal;
};
VertexArgs unpackVertex(const float* in) { return {unpackUniforms(in), vec(in + kUniformWidth), vec(in + kUniformWidth + 3)}; }
glm::vec4 clipOf(const VertexArgs& x) { return x.p.viewProjection * x.p.model * glm::vec4(x.position, 1.0f); }

// Gouraud's outputs: clipPosition (4), colour (3).
void putGouraud(float* out, const Packed& p, glm::vec3 objectPosition, glm::vec3 lightAt, glm::vec3 normal,
                bool clipWithModel = true) {
    put4(out, p.viewProjection * (clipWithModel ? p.model * glm::vec4(objectPosition, 1.0f) : glm::vec4(objectPosition, 1.0f)));
    put(out + 4, shade(p, lightAt, normal));
}

// Phong's vertex outputs: clipPosition (4), worldPosition (3), the direction of
// worldNormal (3: its length is free, the fragment stage normalizes).
void putPhongVertex(float* out, glm::vec4 clip, glm::vec3 worldPosition, glm::vec3 normal) {
    put4(out, clip);
    put(out + 4, worldPosition);
    const float length = glm::length(normal);
    put(out + 7, length > 0.0f ? normal / length : glm::vec3(0.0f));
}

// --- phongFragment ------------------------------------------------------------------

struct FragmentArgs {
    Packed p;
    glm::vec3 worldPosition, worldNormal, colour;
};
FragmentArgs unpackFragment(const float* in) {
    return {unpackUniforms(in), vec(in + kUniformWidth), vec(in + kUniformWidth + 3), vec(in + kUniformWidth + 6)};
}

// An interpolated normal is shorter than 1 between the vertices; the colour a Gouraud
// vertex stage would have handed on is there too, for the mistake of reading it.
std::vector<ProbeInput> fragmentRandom(Rng& rng, int n) {
    return randomInputs(rng, n, [](Rng& r, const Packed&, glm::vec3 position, glm::vec3 normal, std::vector<glm::vec3>& args) {
        const float length = r.uniform(0.5f, 1.0f);
        args = {position, normal * length, uniform3(r, 0.0f, 1.0f)};
        return true;
    });
}

std::vector<ProbeInput> fragmentExtreme() {
    const Packed lit = withPoint(basePacked(ReflectionModel::BlinnPhong), glm::vec3(1.0f, 0.5f, 3.0f));
    const glm::vec3 x(0.25f, -0.5f, 0.0f), z(0.0f, 0.0f, 1.0f), grey(0.5f);
    return {
        packInput(lit, {x, z, grey}, "in.worldNormal of length 1"),
        packInput(lit, {x, 0.5f * z, grey}, "in.worldNormal of length 0.5"),
        packInput(lit, {x, 1e-3f * z, grey}, "in.worldNormal of length 1e-3"),
        packInput(lit, {x, 4.0f * z, grey}, "in.worldNormal of length 4"),
        packInput(lit, {x, glm::vec3(0.0f), grey}, "zero-length in.worldNormal (opposite normals cancelled): ka * L_a"),
        packInput(lit, {x, -0.5f * z, grey}, "in.worldNormal facing away from the light and the eye"),
        packInput(basePacked(ReflectionModel::BlinnPhong), {x, z, grey}, "no lights: the ambient term alone"),
    };
}

// --- probe construction -------------------------------------------------------------

// A light slot beyond its count is not printed: "u.pointLights[1]..." only with two point
// lights (the counts are at fixed places of the packed uniforms).
bool lightInUse(const Field& field, const float* in) {
    const std::string name = field.name;
    for (const auto& [prefix, countAt] : {std::pair<std::string, int>{"u.pointLights[", 67},
                                          std::pair<std::string, int>{"u.directionalLights[", 80}}) {
        if (name.rfind(prefix, 0) == 0) return name[prefix.size()] - '0' < count(in[countAt], 9);
    }
    return true;
}

Probe shadingProbe(const char* function, const char* task, Shown shown, std::initializer_list<Field> arguments) {
    Probe p;
    p.function = function;
    p.task = task;
    p.fields = uniformFields(shown);
    p.fields.insert(p.fields.end(), arguments);
    p.printed = lightInUse;
    p.outputWidth = 3;
    return p;
}

}  // namespace

const std::vector<UniformField>& uniformLayout() {
    static const std::vector<UniformField> layout = [] {
        using U = UniformField;
        std::vector<U> rows = {
            {{"u.model", 16}, {"uModel", "mat4"}, U::Transform},
            {{"u.normalMatrix", 9}, {"uNormalMatrix", "mat3"}, U::Transform},
            {{"u.viewProjection", 16}, {"uViewProjection", "mat4"}, U::Clip},
            {{"u.eye", 3}, {"uCameraPosition", "vec3"}, U::Lighting},
            {{"u.reflectionModel", 1}, {"uReflectionModel", "int"}, U::Lighting},
        };
        // cg::Material as everywhere (probes.h); the illumination reads ka, kd, ks and shininess.
        const std::string prefix = "u.material.";
        for (const Field& f : materialFields({"ka", "kd", "ks", "shininess"}, prefix)) {
            const std::string glsl = "uMaterial." + std::string(f.name).substr(prefix.size());
            const char* type = f.width == 1 ? "float" : f.width == 2 ? "vec2" : "vec3";
            rows.push_back({{f.name, f.width}, {lastingName(glsl), type}, f.shown ? U::Lighting : U::Unread});
        }
        // A light array as cg/common.glsl declares it: two vec3 arrays, uPointLightPosition[i] and
        // uPointLightIntensity[i] for the C++ u.pointLights[i].position and .intensity.
        auto lights = [&rows](int count, const std::string& cpp, const char* first, const char* second,
                              const std::string& glsl, const char* glslFirst, const char* glslSecond) {
            for (int i = 0; i < count; ++i) {
                const std::string at = "[" + std::to_string(i) + "]";
                for (const auto& [member, glslArray] : {std::pair{first, glslFirst}, std::pair{second, glslSecond}}) {
                    rows.push_back({{lastingName(cpp + at + "." + member), 3},
                                    {lastingName(glsl + glslArray + at), "vec3"},
                                    U::Lighting});
                }
            }
        };
        rows.push_back({{"u.ambient", 3}, {"uAmbient", "vec3"}, U::Lighting});
        rows.push_back({{"u.pointLightCount", 1}, {"uPointLightCount", "int"}, U::Lighting});
        lights(kPointLights, "u.pointLights", "position", "intensity", "uPointLight", "Position", "Intensity");
        rows.push_back({{"u.directionalLightCount", 1}, {"uDirLightCount", "int"}, U::Lighting});
        lights(kDirectionalLights, "u.directionalLights", "direction", "irradiance", "uDirLight", "Direction",
               "Irradiance");
        return rows;
    }();
    return layout;
}

std::vector<Probe> assignment3Probes() {
    std::vector<Probe> probes;

    Probe illuminate = shadingProbe("illuminate", "A3T1", {false, false, true}, {{"position", 3}, {"n", 3}});
    illuminate.evaluate = [](const CourseApi& api, const float* in, float* out) {
        const Packed p = unpackUniforms(in);
        put(out, api.illuminate(p.uniforms(), vec(in + kUniformWidth), vec(in + kUniformWidth + 3)));
    };
    illuminate.random = illuminateRandom;
    illuminate.extreme = illuminateExtreme;
    illuminate.dependsOn = {"lambert", "phong", "blinnPhong", "reflection", "halfway"};
#define CG_ILLUMINATE_SUSPECT(hint, field)                                                         \
    Suspect {                                                                                      \
        hint, [](const float* in, float* out) {                                                    \
            Mistake k;                                                                             \
            k.field = true;                                                                        \
            put(out, shade(unpackUniforms(in), vec(in + kUniformWidth), vec(in + kUniformWidth + 3), k)); \
        }                                                                                          \
    }
    illuminate.suspects = {
        CG_ILLUMINATE_SUSPECT("the light vector is not normalized: divide the vector to the light by its length d",
                              lightNotNormalized),
        CG_ILLUMINATE_SUSPECT("a point light's irradiance is I / d^2: the 1/d^2 is missing", noInverseSquare),
        CG_ILLUMINATE_SUSPECT("lights behind the surface (N.L < 0) subtract light: clamp with max(N.L, 0) "
                              "(and your BRDF should be 0 there too)",
                              noClamp),
        CG_ILLUMINATE_SUSPECT("the cosine max(N.L, 0) is missing from each light's term", noCosine),
        CG_ILLUMINATE_SUSPECT("the ambient term ka * L_a is missing", noAmbient),
        CG_ILLUMINATE_SUSPECT("the ambient term ka * L_a is added once per light: add it once, before the lights",
                              ambientPerLight),
        CG_ILLUMINATE_SUSPECT("the directional light points the wrong way: u.directionalLights[i].direction is "
                              "already L, towards the light",
                              directionalBackwards),
        CG_ILLUMINATE_SUSPECT("the view vector points the wrong way: v = normalize(u.eye - position), from the "
                              "surface towards the eye",
                              viewBackwards),
        CG_ILLUMINATE_SUSPECT("the view vector points towards the origin: the eye is at u.eye, v = normalize(u.eye "
                              "- position)",
                              viewFromOrigin),
    };
#undef CG_ILLUMINATE_SUSPECT
    probes.push_back(illuminate);

    Probe flat = shadingProbe("flatColour", "A3T2", {true, false, true}, {{"p0", 3}, {"p1", 3}, {"p2", 3}});
    flat.evaluate = [](const CourseApi& api, const float* in, float* out) {
        const Packed p = unpackUniforms(in);
        const float* a = in + kUniformWidth;
        put(out, api.flatColour(p.uniforms(), vec(a), vec(a + 3), vec(a + 6)));
    };
    flat.random = flatRandom;
    flat.extreme = flatExtreme;
    flat.dependsOn = {"faceNormal", "illuminate"};
#define CG_FLAT_SUSPECT(hint, atCorner, objectSpace)                                                      \
    Suspect {                                                                                             \
        hint, [](const float* in, float* out) {                                                           \
            const float* a = in + kUniformWidth;                                                          \
            put(out, flatWith(unpackUniforms(in), vec(a), vec(a + 3), vec(a + 6), atCorner, objectSpace)); \
        }                                                                                                 \
    }
    flat.suspects = {
        CG_FLAT_SUSPECT("the triangle is lit at its corner p0: the lecture also allows lighting a triangle at one "
                        "of its vertices (as OpenGL's provoking vertex does); the contract asks for the centroid "
                        "(p0 + p1 + p2) / 3, in world space",
                        true, false),
        CG_FLAT_SUSPECT("the corners are used in object space: transform them by u.model first (the lights and the "
                        "eye are in world space)",
                        false, true),
    };
#undef CG_FLAT_SUSPECT
    probes.push_back(flat);

    Probe gouraud = shadingProbe("gouraudVertex", "A3T3", {true, true, true}, {{"in.position", 3}, {"in.normal", 3}});
    gouraud.outputWidth = 7;  // clipPosition, colour: what Gouraud hands on
    gouraud.outputFields = {{"clipPosition", 4}, {"colour", 3}};
    gouraud.evaluate = [](const CourseApi& api, const float* in, float* out) {
        const VertexArgs x = unpackVertex(in);
        const Varyings v = api.gouraudVertex(x.p.uniforms(), VertexInput{x.position, x.normal});
        put4(out, v.clipPosition);
        put(out + 4, v.colour);
    };
    gouraud.random = vertexRandom;
    gouraud.extreme = gouraudExtreme;
    gouraud.dependsOn = {"illuminate"};
    gouraud.suspects = {
        {"the normal is not transformed: in.normal is in object space; use normalize(u.normalMatrix * in.normal)",
         [](const float* in, float* out) {
             const VertexArgs x = unpackVertex(in);
             putGouraud(out, x.p, x.position, transformPoint(x.p.model, x.position), glm::normalize(x.normal));
         }},
        {"the normal is transformed by u.model; normals take u.normalMatrix (the inverse transpose), which keeps "
         "them perpendicular under non-uniform scaling",
         [](const float* in, float* out) {
             const VertexArgs x = unpackVertex(in);
             putGouraud(out, x.p, x.position, transformPoint(x.p.model, x.position),
                        glm::normalize(glm::mat3(x.p.model) * x.normal));
         }},
        {"the transformed normal is not made unit again: u.normalMatrix * in.normal is not unit under scaling",
         [](const float* in, float* out) {
             const VertexArgs x = unpackVertex(in);
             putGouraud(out, x.p, x.position, transformPoint(x.p.model, x.position), x.p.normalMatrix * x.normal);
         }},
        {"the vertex is lit at its object-space position: illuminate takes the world position u.model * in.position",
         [](const float* in, float* out) {
             const VertexArgs x = unpackVertex(in);
             putGouraud(out, x.p, x.position, x.position, glm::normalize(x.p.normalMatrix * x.normal));
         }},
        {"clipPosition misses the model matrix: u.viewProjection * u.model * (in.position, 1)",
         [](const float* in, float* out) {
             const VertexArgs x = unpackVertex(in);
             putGouraud(out, x.p, x.position, transformPoint(x.p.model, x.position),
                        glm::normalize(x.p.normalMatrix * x.normal), false);
         }},
        {"colour is left 0: Gouraud lights the vertex and hands on its colour (filling worldPosition and "
         "worldNormal instead is Phong's vertex stage)",
         [](const float* in, float* out) {
             const VertexArgs x = unpackVertex(in);
             put4(out, clipOf(x));
             put(out + 4, glm::vec3(0.0f));
         }},
    };
    probes.push_back(gouraud);

    Probe phongV = shadingProbe("phongVertex", "A3T4", {true, true, false}, {{"in.position", 3}, {"in.normal", 3}});
    phongV.outputWidth = 10;  // clipPosition, worldPosition, the direction of worldNormal
    phongV.outputFields = {{"clipPosition", 4}, {"worldPosition", 3}, {"worldNormal (its direction)", 3}};
    phongV.evaluate = [](const CourseApi& api, const float* in, float* out) {
        const VertexArgs x = unpackVertex(in);
        const Varyings v = api.phongVertex(x.p.uniforms(), VertexInput{x.position, x.normal});
        putPhongVertex(out, v.clipPosition, v.worldPosition, v.worldNormal);
    };
    phongV.random = vertexRandom;
    phongV.extreme = phongVertexExtreme;
    phongV.suspects = {
        {"worldNormal is not transformed: in.normal is in object space; use u.normalMatrix * in.normal",
         [](const float* in, float* out) {
             const VertexArgs x = unpackVertex(in);
             putPhongVertex(out, clipOf(x), transformPoint(x.p.model, x.position), x.normal);
         }},
        {"worldNormal is transformed by u.model; normals take u.normalMatrix (the inverse transpose), which keeps "
         "them perpendicular under non-uniform scaling",
         [](const float* in, float* out) {
             const VertexArgs x = unpackVertex(in);
             putPhongVertex(out, clipOf(x), transformPoint(x.p.model, x.position), glm::mat3(x.p.model) * x.normal);
         }},
        {"worldPosition is the object-space position: hand on u.model * in.position",
         [](const float* in, float* out) {
             const VertexArgs x = unpackVertex(in);
             putPhongVertex(out, clipOf(x), x.position, x.p.normalMatrix * x.normal);
         }},
        {"worldPosition and worldNormal are left 0: Phong's vertex stage hands them on for the fragment stage to "
         "light (lighting the vertex is Gouraud's)",
         [](const float* in, float* out) {
             const VertexArgs x = unpackVertex(in);
             putPhongVertex(out, clipOf(x), glm::vec3(0.0f), glm::vec3(0.0f));
         }},
    };
    probes.push_back(phongV);

    Probe phongF = shadingProbe("phongFragment", "A3T4", {false, false, true},
                                {{"in.worldPosition", 3}, {"in.worldNormal", 3}, {"in.colour", 3, false}});
    phongF.evaluate = [](const CourseApi& api, const float* in, float* out) {
        const FragmentArgs x = unpackFragment(in);
        Varyings v;
        v.worldPosition = x.worldPosition;
        v.worldNormal = x.worldNormal;
        v.colour = x.colour;
        put(out, api.phongFragment(x.p.uniforms(), v));
    };
    phongF.random = fragmentRandom;
    phongF.extreme = fragmentExtreme;
    phongF.dependsOn = {"illuminate"};
    phongF.suspects = {
        {"the interpolated normal is not made unit again: in.worldNormal is shorter than 1 between the vertices; "
         "normalize it",
         [](const float* in, float* out) {
             const FragmentArgs x = unpackFragment(in);
             put(out, shade(x.p, x.worldPosition, x.worldNormal));
         }},
        {"in.colour is handed on: that is Gouraud's fragment stage; Phong's lights the pixel with "
         "illuminate(u, in.worldPosition, normalize(in.worldNormal))",
         [](const float* in, float* out) { put(out, unpackFragment(in).colour); }},
    };
    probes.push_back(phongF);

    for (Probe& p : probes) describeA3GlslTwin(p);  // their GLSL twins: probes_a3_glsl.cpp
    return probes;
}

}  // namespace cg::grader
