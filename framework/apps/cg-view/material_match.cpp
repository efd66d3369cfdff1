#include "material_match.h"

#include "cg/error.h"
#include "cg/scene.h"  // toString(ReflectionModel)

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <sstream>
#include <vector>

namespace cg::view {

namespace {

// The scene files' ranges (framework/src/scene.cpp), so that what --right or a match sets
// is what a scene file could say.
constexpr float kMaxShininess = 1e6f;
constexpr float kMinRoughness = 1e-4f;
constexpr float kMinEta = 1e-3f, kMaxEta = 1e3f, kMaxK = 1e3f;
constexpr float kPi = 3.14159265358979f;

bool isBlinnPhong(ReflectionModel model) {
    return model == ReflectionModel::BlinnPhong || model == ReflectionModel::BlinnPhongNormalized;
}

// The specular albedo at normal incidence that a Blinn-Phong material stands for.
glm::vec3 blinnPhongAlbedo(ReflectionModel model, const Material& m) {
    return model == ReflectionModel::BlinnPhongNormalized ? m.ks : m.ks / blinnPhongNormalization(m.shininess);
}

// "0.2" where the channels agree, "0.9/0.6/0.2" where they differ.
std::string format(float value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", static_cast<double>(value));
    return text;
}

std::string format(glm::vec3 v) {
    if (v.x == v.y && v.y == v.z) return format(v.x);
    return format(v.x) + "/" + format(v.y) + "/" + format(v.z);
}

// One number of --right's values within [lo, hi]; what is wrong is named with the item.
float number(const std::string& text, const std::string& item, float lo, float hi) {
    char* end = nullptr;
    const float value = std::strtof(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value) || value < lo || value > hi) {
        throw Error("--right " + item + ": expected numbers in [" + format(lo) + ", " + format(hi) + "]");
    }
    return value;
}

std::vector<std::string> split(const std::string& text, char separator) {
    std::vector<std::string> parts;
    std::istringstream in(text);
    for (std::string part; std::getline(in, part, separator);) parts.push_back(part);
    if (!text.empty() && text.back() == separator) parts.emplace_back();
    return parts;
}

glm::vec3 colour(const std::string& text, const std::string& item, float lo, float hi) {
    const std::vector<std::string> parts = split(text, ':');
    if (parts.size() == 1) return glm::vec3(number(parts[0], item, lo, hi));
    if (parts.size() != 3) throw Error("--right " + item + ": expected one number or three (r:g:b)");
    return {number(parts[0], item, lo, hi), number(parts[1], item, lo, hi), number(parts[2], item, lo, hi)};
}

}  // namespace

UsedParams usedParams(ReflectionModel model) {
    UsedParams p;
    switch (model) {
        case ReflectionModel::Lambert: p.kd = true; break;
        case ReflectionModel::Phong:
        case ReflectionModel::PhongNormalized:
        case ReflectionModel::BlinnPhong:
        case ReflectionModel::BlinnPhongNormalized: p.kd = p.ks = p.shininess = true; break;
        case ReflectionModel::CookTorrance: p.kd = p.ks = p.microfacet = true; break;
        case ReflectionModel::Ward: p.kd = p.ks = p.alpha = true; break;
        case ReflectionModel::Tabulated: p.table = true; break;
        case ReflectionModel::Mirror: p.kd = p.ks = true; break;  // ks: the mirror's colour
    }
    return p;
}

float beckmannFromShininess(float n) {
    return std::clamp(std::sqrt(2.0f / (std::max(n, 0.0f) + 2.0f)), kMinRoughness, 1.0f);
}

float shininessFromBeckmann(float m) {
    const float clamped = std::clamp(m, kMinRoughness, 1.0f);
    return std::clamp(2.0f / (clamped * clamped) - 2.0f, 0.0f, kMaxShininess);
}

float blinnPhongNormalization(float s) {
    return (s + 2.0f) * (s + 4.0f) / (8.0f * kPi * (std::exp2(-s / 2.0f) + s));
}

glm::vec3 fresnelAtNormal(glm::vec3 eta, glm::vec3 k) {
    const glm::vec3 minus = eta - 1.0f, plus = eta + 1.0f, k2 = k * k;
    return (minus * minus + k2) / (plus * plus + k2);
}

glm::vec3 etaFromF0(glm::vec3 f0) {
    const glm::vec3 root = glm::sqrt(glm::clamp(f0, glm::vec3(0.0f), glm::vec3(1.0f)));
    // 1 − √F0 reaches 0 at F0 = 1: the clamp to the scene files' largest η comes first.
    const glm::vec3 eta = (1.0f + root) / glm::max(1.0f - root, glm::vec3(1e-6f));
    return glm::clamp(eta, glm::vec3(1.0f), glm::vec3(kMaxEta));
}

bool canMatch(ReflectionModel from, ReflectionModel to) {
    if (from == to) return true;
    const bool fromKnown = isBlinnPhong(from) || from == ReflectionModel::CookTorrance;
    const bool toKnown = isBlinnPhong(to) || to == ReflectionModel::CookTorrance;
    return fromKnown && toKnown;
}

Material matchMaterial(ReflectionModel from, const Material& m, ReflectionModel to) {
    if (!canMatch(from, to)) {
        throw Error(std::string("no \"same physical material\" from ") + toString(from) + " to " + toString(to) +
                    ": matched are blinn-phong, blinn-phong-normalized and cook-torrance among themselves");
    }
    Material out = m;
    if (from == to) return out;
    // The width and the albedo, in the models' common terms first.
    float shininess;
    glm::vec3 albedo;
    if (from == ReflectionModel::CookTorrance) {
        shininess = shininessFromBeckmann(m.roughness);
        albedo = m.ks * fresnelAtNormal(m.eta, m.k);
    } else {
        shininess = m.shininess;
        albedo = blinnPhongAlbedo(from, m);
    }
    if (to == ReflectionModel::CookTorrance) {
        out.roughness = beckmannFromShininess(shininess);
        out.ks = glm::vec3(1.0f);
        out.eta = etaFromF0(albedo);
        out.k = glm::vec3(0.0f);
    } else {
        out.shininess = shininess;
        const glm::vec3 ks = to == ReflectionModel::BlinnPhongNormalized ? albedo : albedo * blinnPhongNormalization(shininess);
        out.ks = glm::clamp(ks, glm::vec3(0.0f), glm::vec3(1.0f));
    }
    return out;
}

void applyParams(const std::string& text, Material& m) {
    Material out = m;
    for (const std::string& item : split(text, ',')) {
        const size_t equals = item.find('=');
        if (equals == std::string::npos) throw Error("--right " + item + ": expected key=value, e.g. ks=0.8");
        const std::string key = item.substr(0, equals), value = item.substr(equals + 1);
        if (key == "ka") out.ka = colour(value, item, 0.0f, 1.0f);
        else if (key == "kd") out.kd = colour(value, item, 0.0f, 1.0f);
        else if (key == "ks") out.ks = colour(value, item, 0.0f, 1.0f);
        else if (key == "eta") out.eta = colour(value, item, kMinEta, kMaxEta);
        else if (key == "k") out.k = colour(value, item, 0.0f, kMaxK);
        else if (key == "shininess" || key == "n") out.shininess = number(value, item, 0.0f, kMaxShininess);
        else if (key == "roughness" || key == "m") out.roughness = number(value, item, kMinRoughness, 1.0f);
        else if (key == "alpha") {
            const std::vector<std::string> parts = split(value, ':');
            if (parts.size() == 1) out.alpha = glm::vec2(number(parts[0], item, kMinRoughness, 1.0f));
            else if (parts.size() == 2) out.alpha = {number(parts[0], item, kMinRoughness, 1.0f), number(parts[1], item, kMinRoughness, 1.0f)};
            else throw Error("--right " + item + ": expected one number or two (x:y)");
        } else {
            throw Error("--right " + item + ": no such parameter (ka, kd, ks, shininess or n, roughness or m, eta, k, alpha)");
        }
    }
    m = out;
}

std::string differingParams(ReflectionModel model, const Material& m, ReflectionModel other, const Material& o) {
    const UsedParams mine = usedParams(model), theirs = usedParams(other);
    std::string text;
    const auto add = [&](bool used, bool otherUses, bool same, const std::string& name, const std::string& value) {
        if (!used || (otherUses && same)) return;
        text += (text.empty() ? "" : "  ") + name + " " + value;
    };
    add(mine.kd, theirs.kd, m.kd == o.kd, "kd", format(m.kd));
    add(mine.ks, theirs.ks, m.ks == o.ks, "ks", format(m.ks));
    add(mine.shininess, theirs.shininess, m.shininess == o.shininess, "n", format(m.shininess));
    add(mine.microfacet, theirs.microfacet, m.roughness == o.roughness, "m", format(m.roughness));
    add(mine.microfacet, theirs.microfacet, m.eta == o.eta, "eta", format(m.eta));
    add(mine.microfacet, theirs.microfacet, m.k == o.k, "k", format(m.k));
    add(mine.alpha, theirs.alpha, m.alpha == o.alpha, "alpha", format(m.alpha.x) + "/" + format(m.alpha.y));
    return text;
}

}  // namespace cg::view
