// alt_correct's A4G1 (README.md): tabulatedBrdf written apart from solutions/shaders. The
// angles by atan(|a × b|, a · b), which keeps its digits near 0 and π where acos of a dot
// product does not; the node counts from the texture itself (textureSize), not from the
// uniforms; the texel centres by mix() between the first and the last centre.
#include "cg/constants.glsl"
#include "cg/brdf_table.glsl"

float altAngle(vec3 a, vec3 b) {
    return atan(length(cross(a, b)), dot(a, b));
}

// x in [0, range] onto the centres of `count` texels: 0.5 / count at 0, 1 − 0.5 / count
// at range.
float altCentre(float x, float range, int count) {
    float edge = 0.5 / float(count);
    return mix(edge, 1.0 - edge, clamp(x / range, 0.0, 1.0));
}

vec3 tabulatedBrdf(vec3 n, vec3 l, vec3 v) {
    if (dot(n, l) <= 0.0 || dot(n, v) <= 0.0) return vec3(0.0);
    vec3 lt = l - dot(n, l) * n;
    vec3 vt = v - dot(n, v) * n;
    float phi = 0.0;
    if (length(lt) >= 1e-6 && length(vt) >= 1e-6) phi = altAngle(lt, vt);
    ivec3 size = textureSize(uBrdfTable, 0);  // (Δφ, θo, θi) nodes
    return texture(uBrdfTable, vec3(altCentre(phi, PI, size.x), altCentre(altAngle(n, v), 0.5 * PI, size.y),
                                    altCentre(altAngle(n, l), 0.5 * PI, size.z))).rgb;
}
