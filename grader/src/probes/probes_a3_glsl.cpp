// The GLSL twins of assignment 3's probes (probes_a3.cpp): the same packed inputs and the
// same C++ references, read by the student's shading.glsl, flat.vert, gouraud.vert,
// phong.vert and phong.frag through the stage harness (glsl_stage.h). Each C++ field
// of the packed ShadingUniforms becomes the uniform of cg/common.glsl that carries it.
#include "cg/error.h"
#include "probes/probes_a3.h"

#include <cstring>
#include <glm/glm.hpp>

namespace cg::grader {

namespace {

// The uniforms' GLSL fields, in the probe's order (probes_a3.h's table); throws when the
// probe's fields are not that layout.
std::vector<GlslField> glslUniformFields(const Probe& probe) {
    const std::vector<UniformField>& layout = uniformLayout();
    std::vector<GlslField> fields;
    int width = 0;
    for (size_t i = 0; i < probe.fields.size() && width < kUniformWidth; ++i) {
        const Field& f = probe.fields[i];
        const bool same = i < layout.size() && std::strcmp(layout[i].field.name, f.name) == 0 &&
                          layout[i].field.width == f.width && layout[i].glsl.width() == f.width;
        if (!same) {
            throw Error("probes_a3_glsl.cpp: " + probe.function + "'s field " + f.name +
                        " has no GLSL uniform of its width");
        }
        fields.push_back(layout[i].glsl);
        width += f.width;
    }
    if (width != kUniformWidth) {
        throw Error("probes_a3_glsl.cpp: " + probe.function + "'s uniforms are not " + std::to_string(kUniformWidth) +
                    " floats");
    }
    return fields;
}

// flat.vert reads its triangle as the framework feeds it (framework/src/gl/renderer.cpp):
// a corner, the unit face normal (0 without area) and the centroid, each in object space.
void flatAttributes(const float* in, float* out) {
    std::memcpy(out, in, kUniformWidth * sizeof(float));
    const glm::vec3 p0 = vec(in + kUniformWidth), p1 = vec(in + kUniformWidth + 3), p2 = vec(in + kUniformWidth + 6);
    const glm::vec3 c = glm::cross(p1 - p0, p2 - p0);
    const float length = glm::length(c);
    const glm::vec3 n = length > 0.0f ? c / length : glm::vec3(0.0f);
    const glm::vec3 centroid = (p0 + p1 + p2) / 3.0f;
    const float attributes[9] = {p0.x, p0.y, p0.z, n.x, n.y, n.z, centroid.x, centroid.y, centroid.z};
    std::memcpy(out + kUniformWidth, attributes, sizeof attributes);
}

// phongVertex's output holds worldNormal's direction: the shader's vWorldNormal made unit.
void unitWorldNormal(float* out) {
    const glm::vec3 n = vec(out + 7);
    const float length = glm::length(n);
    const glm::vec3 unit = length > 0.0f ? n / length : glm::vec3(0.0f);
    out[7] = unit.x;
    out[8] = unit.y;
    out[9] = unit.z;
}

void setTwin(Probe& p, GlslStage stage, const char* file, const char* task, std::vector<GlslField> arguments) {
    p.glslStage = stage;
    p.glslFile = file;
    p.glslTask = task;
    p.glslFields = glslUniformFields(p);
    p.glslFields.insert(p.glslFields.end(), arguments.begin(), arguments.end());
}

}  // namespace

void describeA3GlslTwin(Probe& p) {
    if (p.function == "illuminate") {
        setTwin(p, GlslStage::Uniforms, "shading.glsl", "A3G1",
                {{"position", "vec3", GlslField::Local}, {"n", "vec3", GlslField::Local}});
        p.glslCall = "illuminate(position, n)";
    } else if (p.function == "flatColour") {
        setTwin(p, GlslStage::Vertex, "flat.vert", "A3G2",
                {{"aPosition", "vec3", GlslField::Attribute},
                 {"aFaceNormal", "vec3", GlslField::Attribute},
                 {"aCentroid", "vec3", GlslField::Attribute}});
        p.glslInputs = flatAttributes;
        p.glslOutputs = {{"vColour", 3}};
    } else if (p.function == "gouraudVertex") {
        setTwin(p, GlslStage::Vertex, "gouraud.vert", "A3G3",
                {{"aPosition", "vec3", GlslField::Attribute}, {"aNormal", "vec3", GlslField::Attribute}});
        p.glslOutputs = {{"gl_Position", 4}, {"vColour", 3}};
    } else if (p.function == "phongVertex") {
        setTwin(p, GlslStage::Vertex, "phong.vert", "A3G4",
                {{"aPosition", "vec3", GlslField::Attribute}, {"aNormal", "vec3", GlslField::Attribute}});
        p.glslOutputs = {{"gl_Position", 4}, {"vWorldPosition", 3}, {"vWorldNormal", 3}};
        p.glslAnswer = unitWorldNormal;
    } else if (p.function == "phongFragment") {
        // in.colour is Gouraud's vColour: a phong.frag that reads it gets it, and the
        // suspect "in.colour is handed on" can name that.
        setTwin(p, GlslStage::Fragment, "phong.frag", "A3G4",
                {{"vWorldPosition", "vec3", GlslField::Varying},
                 {"vWorldNormal", "vec3", GlslField::Varying},
                 {"vColour", "vec3", GlslField::Varying}});
    } else {
        return;
    }
    int width = 0;
    for (const GlslField& f : p.glslFields) width += f.width();
    if (width != p.inputWidth()) {
        throw Error("probes_a3_glsl.cpp: the GLSL fields of " + p.function + " do not match its inputs");
    }
}

}  // namespace cg::grader
