// Assignment 4 in GLSL: the tabulated BRDF of a4_measured/measured.cpp on the GPU, with
// the table as a 3D texture that the hardware filters (read a4_measured/HANDOUT.md).
// Shaders are read at run time: after an edit, render or grade again, no rebuild.
#include "cg/constants.glsl"
#include "cg/brdf_table.glsl"

// A4G1: tabulatedBrdf (A4T1 in GLSL), f_r in 1/sr of the table bound as uBrdfTable
// (cg/brdf_table.glsl says how its texels hold the nodes).
//   - 0 unless N·L > 0 and N·V > 0, like every BRDF;
//   - θi = angle(n, l), θo = angle(n, v), Δφ the angle between the projections of l and
//     v on the plane orthogonal to n (0 where either is shorter than 1e-6), as the C++
//     tabulatedBrdf (assignments/include/cg/measured.h);
//   - the texture coordinate of an angle x over [0, xMax] with N nodes is the node index
//     x / xMax · (N − 1) moved onto the texel centres: (x / xMax · (N − 1) + 0.5) / N,
//     so that node 0 is read at 0.5 / N and the last node at 1 − 0.5 / N;
//   - then texture(uBrdfTable, vec3(Δφ's, θo's, θi's coordinate)).rgb: the filter is the
//     trilinear interpolation of tableLookup, reciprocity is already in the texture.
vec3 tabulatedBrdf(vec3 n, vec3 l, vec3 v) {
    CG_TODO(A4G1);
    return vec3(0.0);
}
