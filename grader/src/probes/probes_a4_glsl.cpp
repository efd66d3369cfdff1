// The GLSL twin of assignment 4's tabulatedBrdf (A4G1, the student's measured.glsl): the
// same inputs and the same C++ references as the probe of A4T1 (probes_a4.cpp), the table
// each input names bound as the 3D texture uBrdfTable (cg/brdf_table.glsl) by the worker
// (worker/glsl.cpp: one draw per table), as the GL renderer binds a scene's table.
//
// What the texture filter costs in precision: GL's trilinear filter weighs the 8 texels
// with fractions of limited precision (8 bits on llvmpipe and on most GPUs), so
// texture() differs from the exact trilinear tableLookup by up to about 2^-9 of the
// difference between neighbouring nodes in each of the 3 coordinates; the rubric's
// tolerance for A4G1 says what was measured (grader/rubric.json).
#include "cg/error.h"
#include "probes/probes_a4.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace cg::grader {

namespace {

constexpr double kHalfPi = 1.57079632679489661923;
constexpr double kPi = 3.14159265358979323846;

// The table an input names: its first field, "table", as the C++ probe reads it
// (probes_a4.cpp; builtInTable reads a number outside the built-in ones as table 0).
BrdfTable inputTable(const float* in) {
    return a4::builtInTable(std::isfinite(in[0]) ? static_cast<int>(in[0]) : 0).view();
}

// Where GL reads node coordinate x (in [0, count − 1]) when the shader hands texture() the
// coordinate u = x / (count − 1) instead of the texel centre (x + 0.5) / count: the texel
// position u · count − 0.5, clamped to the edge texels.
double withoutHalfTexel(double x, int count) {
    const double texel = x / (count - 1) * count - 0.5;
    return std::clamp(texel, 0.0, static_cast<double>(count - 1));
}

// The mistake "no half-texel offset" at (n, l, v) of table `t`, as the angles the texture
// then reads, looked up by the staff's exact filter.
void noHalfTexel(const float* in, float* out) {
    const BrdfTable t = inputTable(in);
    const glm::vec3 n = vec(in + 1), l = vec(in + 4), v = vec(in + 7);
    double thetaI = 0.0, thetaO = 0.0, deltaPhi = 0.0;
    glm::dvec3 f(0.0);
    if (a4::referenceAngles(n, l, v, thetaI, thetaO, deltaPhi)) {
        const double thetaScale = (t.thetaCount - 1) / kHalfPi, phiScale = (t.phiCount - 1) / kPi;
        const double i = withoutHalfTexel(thetaI * thetaScale, t.thetaCount);
        const double o = withoutHalfTexel(thetaO * thetaScale, t.thetaCount);
        const double p = withoutHalfTexel(deltaPhi * phiScale, t.phiCount);
        f = a4::referenceLookup(t, i / thetaScale, o / thetaScale, p / phiScale);
    }
    out[0] = static_cast<float>(f.x);
    out[1] = static_cast<float>(f.y);
    out[2] = static_cast<float>(f.z);
}

}  // namespace

void describeA4GlslTwin(Probe& p) {
    if (p.function != "tabulatedBrdf") return;
    const bool layout = p.fields.size() == 4 && std::strcmp(p.fields[0].name, "table") == 0 &&
                        std::strcmp(p.fields[1].name, "n") == 0 && std::strcmp(p.fields[2].name, "l") == 0 &&
                        std::strcmp(p.fields[3].name, "v") == 0;
    if (!layout) {
        throw Error("probes_a4_glsl.cpp: tabulatedBrdf's inputs are not (table, n, l, v), which its GLSL twin reads");
    }
    p.glslFile = "measured.glsl";
    p.glslCall = "tabulatedBrdf(n, l, v)";
    p.glslTask = "A4G1";
    p.glslTable = inputTable;
    p.suspects.push_back({"no half-texel offset: the texture coordinate of node x of N is (x + 0.5) / N, the "
                          "centre of its texel, not x / (N - 1), which reads between the wrong nodes everywhere "
                          "but at the middle",
                          noHalfTexel});
}

}  // namespace cg::grader
