#include "probes/probes.h"

#include "cg/error.h"
#include "probes/probes_a4.h"

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <set>

namespace cg::grader {

int Probe::inputWidth() const {
    int width = 0;
    for (const Field& field : fields) width += field.width;
    return width;
}

std::string formatVector(const float* values, int width) {
    std::string text = width > 1 ? "(" : "";
    for (int i = 0; i < width; ++i) {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.7g", static_cast<double>(values[i]));
        text += (i ? ", " : "") + std::string(buffer);
    }
    return text + (width > 1 ? ")" : "");
}

std::string Probe::describe(const float* in) const {
    const float* input = in;
    std::string text;
    for (const Field& field : fields) {
        if (field.shown && (!printed || printed(field, input))) {
            text += (text.empty() ? "" : ", ") + std::string(field.name) + "=" + formatVector(in, field.width);
        }
        in += field.width;
    }
    return text;
}

std::string Probe::describeOutput(const float* out) const {
    if (outputFields.empty()) return formatVector(out, outputWidth);
    std::string text;
    for (const Field& field : outputFields) {
        text += (text.empty() ? "" : ", ") + std::string(field.name) + "=" + formatVector(out, field.width);
        out += field.width;
    }
    return text;
}

const char* lastingName(const std::string& name) {
    static std::mutex mutex;
    static std::set<std::string> names;  // a set's elements stay where they are
    const std::lock_guard<std::mutex> lock(mutex);
    return names.insert(name).first->c_str();
}

std::vector<Field> materialFields(std::initializer_list<const char*> shown, const std::string& prefix) {
    std::vector<Field> fields = {{"ka", 3},        {"kd", 3},  {"ks", 3}, {"shininess", 1},
                                 {"roughness", 1}, {"eta", 3}, {"k", 3},  {"alpha", 2}};
    for (Field& f : fields) {
        bool printed = false;
        for (const char* name : shown) printed = printed || std::string(f.name) == name;
        f = {lastingName(prefix + f.name), f.width, printed};
    }
    return fields;
}

Material baseMaterial() {
    Material m;
    m.ka = glm::vec3(0.1f);
    m.kd = glm::vec3(0.5f, 0.4f, 0.3f);
    m.ks = glm::vec3(0.6f, 0.5f, 0.4f);
    m.shininess = 20.0f;
    m.roughness = 0.3f;
    m.eta = glm::vec3(1.5f);
    m.k = glm::vec3(0.0f);
    m.alpha = glm::vec2(0.2f, 0.3f);
    return m;
}

Material materialAt(const float* in) {
    Material m;
    m.ka = glm::vec3(in[0], in[1], in[2]);
    m.kd = glm::vec3(in[3], in[4], in[5]);
    m.ks = glm::vec3(in[6], in[7], in[8]);
    m.shininess = in[9];
    m.roughness = in[10];
    m.eta = glm::vec3(in[11], in[12], in[13]);
    m.k = glm::vec3(in[14], in[15], in[16]);
    m.alpha = glm::vec2(in[17], in[18]);
    return m;
}

void appendMaterial(const Material& m, std::vector<float>& out) {
    out.insert(out.end(), {m.ka.x, m.ka.y, m.ka.z, m.kd.x, m.kd.y, m.kd.z, m.ks.x, m.ks.y, m.ks.z, m.shininess,
                           m.roughness, m.eta.x, m.eta.y, m.eta.z, m.k.x, m.k.y, m.k.z, m.alpha.x, m.alpha.y});
}

BrdfInput unpackBrdf(const float* in, bool withTangent) {
    BrdfInput x;
    x.m = materialAt(in);
    const float* d = in + kMaterialWidth;
    x.n = vec(d);
    if (withTangent) {
        x.t = vec(d + 3);
        d += 3;
    }
    x.l = vec(d + 3);
    x.v = vec(d + 6);
    return x;
}

ProbeInput packBrdf(const BrdfInput& x, std::string label) {
    ProbeInput in;
    appendMaterial(x.m, in.values);
    std::vector<glm::vec3> directions = {x.n};
    if (x.t) directions.push_back(*x.t);
    directions.insert(directions.end(), {x.l, x.v});
    for (glm::vec3 d : directions) in.values.insert(in.values.end(), {d.x, d.y, d.z});
    in.label = std::move(label);
    return in;
}

void storeBrdf(const BrdfInput& x, float* out) {
    const std::vector<float> values = packBrdf(x).values;
    std::copy(values.begin(), values.end(), out);
}

const std::vector<Probe>& allProbes() {
    static const std::vector<Probe> probes = [] {
        std::vector<Probe> all = assignment1Probes();
        for (Probe& p : assignment2Probes()) all.push_back(std::move(p));
        for (Probe& p : assignment3Probes()) all.push_back(std::move(p));
        for (Probe& p : assignment4Probes()) all.push_back(std::move(p));
        for (Probe& p : all) describeA4GlslTwin(p);  // tabulatedBrdf's GLSL twin: probes_a4_glsl.cpp
        return all;
    }();
    return probes;
}

const Probe& findProbe(const std::string& function) {
    for (const Probe& probe : allProbes()) {
        if (probe.function == function) return probe;
    }
    std::string known;
    for (const Probe& probe : allProbes()) known += (known.empty() ? "" : ", ") + probe.function;
    throw Error("no contract function \"" + function + "\"; the grader knows: " + known);
}

}  // namespace cg::grader
