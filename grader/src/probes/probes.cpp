#include "probes/probes.h"

#include "cg/error.h"

#include <cstdio>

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

std::vector<Field> materialFields(std::initializer_list<const char*> shown) {
    std::vector<Field> fields = {{"m.ka", 3},        {"m.kd", 3},        {"m.ks", 3}, {"m.shininess", 1},
                                 {"m.roughness", 1}, {"m.eta", 3},       {"m.k", 3},  {"m.alpha", 2}};
    for (Field& f : fields) {
        f.shown = false;
        for (const char* name : shown) f.shown = f.shown || std::string(f.name) == std::string("m.") + name;
    }
    return fields;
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

const std::vector<Probe>& allProbes() {
    static const std::vector<Probe> probes = [] {
        std::vector<Probe> all = assignment1Probes();
        for (Probe& p : assignment2Probes()) all.push_back(std::move(p));
        for (Probe& p : assignment3Probes()) all.push_back(std::move(p));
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
