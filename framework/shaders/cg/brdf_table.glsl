// The measured table of a Tabulated material (assignment 4), as the framework binds it
// for your measured.glsl (framework/src/gl/renderer.cpp; the grader's A4G1 tests bind a
// table of their own the same way). Included by measured.glsl: do not redeclare these.
//
// uBrdfTable holds every node of the C++ cg::BrdfTable (assignments/include/cg/measured.h)
// as one texel of a 3D texture, linearly filtered, clamped at its edges:
//     texel (x, y, z) = node (i = z, j = y, k = x)
//     x: Δφ_k,  uBrdfPhiCount texels     (k = 0 … uBrdfPhiCount − 1 over [0, π])
//     y: θo_j,  uBrdfThetaCount texels   (j = 0 … uBrdfThetaCount − 1 over [0, π/2])
//     z: θi_i,  uBrdfThetaCount texels
// The i > j half is filled by reciprocity (f(θi, θo) = f(θo, θi)), so every texel is a
// real value and the filter may read any of them. texture() reads texel centres exactly:
// node k of N sits at the texture coordinate (k + 0.5) / N, not at k / (N − 1).
uniform sampler3D uBrdfTable;
uniform int uBrdfThetaCount;  // nodes in θi and in θo, >= 2
uniform int uBrdfPhiCount;    // nodes in Δφ, >= 2
