// Assignment 4 in GLSL (staff solution): tabulatedBrdf of a4_measured/measured.cpp, the
// table a 3D texture filtered by the hardware.
#include "cg/constants.glsl"
#include "cg/brdf_table.glsl"

// Where a node index x in [0, count − 1] lands in the texture: on its texel's centre.
float cgNodeCoordinate(float x, int count) {
    return (x + 0.5) / float(count);
}

vec3 tabulatedBrdf(vec3 n, vec3 l, vec3 v) {
    float nl = dot(n, l), nv = dot(n, v);
    if (!(nl > 0.0 && nv > 0.0)) return vec3(0.0);
    float thetaI = acos(min(nl, 1.0));
    float thetaO = acos(min(nv, 1.0));
    vec3 lp = l - nl * n, vp = v - nv * n;
    float ll = length(lp), lv = length(vp);
    float deltaPhi = 0.0;
    if (ll >= 1e-6 && lv >= 1e-6) deltaPhi = acos(clamp(dot(lp, vp) / (ll * lv), -1.0, 1.0));
    float thetaScale = float(uBrdfThetaCount - 1) / (0.5 * PI);
    float phiScale = float(uBrdfPhiCount - 1) / PI;
    vec3 at = vec3(cgNodeCoordinate(deltaPhi * phiScale, uBrdfPhiCount),
                   cgNodeCoordinate(thetaO * thetaScale, uBrdfThetaCount),
                   cgNodeCoordinate(thetaI * thetaScale, uBrdfThetaCount));
    return texture(uBrdfTable, at).rgb;
}
