#pragma once
// The worker's GLSL evaluator: a probe's function in the module's shaders, one fragment
// per input (inputs in a float texture, outputs read back from a float framebuffer).
#include "cg/gl/shader.h"
#include "probes/probes.h"

#include <vector>

namespace cg::grader {

// The generated fragment shader that calls probe.glslCall (exposed for tests).
std::string glslProbeSource(const Probe& probe);

// Needs a current GL context. Throws gl::ShaderError when the shaders do not compile;
// `todos` receives the CG_TODO markers of the student files involved.
std::vector<float> evaluateGlsl(const Probe& probe, const float* inputs, size_t count,
                                const gl::ShaderLibrary& library, std::vector<TodoHit>& todos);

}  // namespace cg::grader
