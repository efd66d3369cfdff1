// The environment light (cg/environment_light.h): the framework's term, added to what the
// student's stage wrote, only in a scene with "environment" (CG_ENVIRONMENT). The GLSL
// twin of cg::environmentTerm (framework/src/environment_light.cpp; keep the two in step);
// the maps are the C++ bake, uploaded: uEnvSharp's layers are levels 0 (the mirror) and 1,
// uEnvBlurred's levels 2 to 5. Sampled with texelFetch and cg::LatLongMap::sample's
// own bilinear arithmetic (columns are cells of the azimuth, repeating; rows nodes of
// theta, the poles included) rather than GL_LINEAR, which has no such rows and whose
// weights a driver may round. Vertex stages call it too.
#include "cg/common.glsl"

uniform sampler2DArray uEnvSharp;    // levels 0 and 1 (cg::EnvironmentLight::kSharpLevels)
uniform sampler2DArray uEnvBlurred;  // levels 2 to 5
uniform int uEnvKind;     // cg::EnvironmentKind: 1 diffuse, 2 lobe, 3 Fresnel, 4 glass
uniform float uEnvLevel;  // the glossy lobe's level, 0 (mirror) to 5

vec2 cgEnvDirectionToUv(vec3 d) {
    return vec2(atan(d.z, d.x) / (2.0 * PI) + 0.5, acos(clamp(d.y, -1.0, 1.0)) / PI);
}

vec3 cgEnvTexel(int level, int i, int j) {
    if (level < 2) return texelFetch(uEnvSharp, ivec3(i, j, level), 0).rgb;
    return texelFetch(uEnvBlurred, ivec3(i, j, level - 2), 0).rgb;
}

vec3 cgEnvLevel(int level, vec2 uv) {
    ivec2 size = level < 2 ? textureSize(uEnvSharp, 0).xy : textureSize(uEnvBlurred, 0).xy;
    float x = uv.x * float(size.x) - 0.5, y = uv.y * float(size.y - 1);
    float fx0 = floor(x);
    float fx = x - fx0;
    // fx0 is in [-1, width - 1] (GLSL's % is undefined for negative operands).
    int i0 = int(fx0) < 0 ? int(fx0) + size.x : int(fx0);
    int i1 = i0 + 1 == size.x ? 0 : i0 + 1;
    int j0 = clamp(int(floor(y)), 0, size.y - 2), j1 = j0 + 1;
    float fy = y - float(j0);
    return mix(mix(cgEnvTexel(level, i0, j0), cgEnvTexel(level, i1, j0), fx),
               mix(cgEnvTexel(level, i0, j1), cgEnvTexel(level, i1, j1), fx), fy);
}

vec3 cgEnvSample(vec3 d, float level) {
    vec2 uv = cgEnvDirectionToUv(d);
    float l = clamp(level, 0.0, 5.0);
    int lower = min(int(l), 4);
    float f = l - float(lower);
    return mix(cgEnvLevel(lower, uv), cgEnvLevel(lower + 1, uv), f);
}

// cg::measure::fresnel in float: the exact unpolarized reflectance of an interface to the
// complex index eta + i k, complex numbers as vec2 (re, im).
vec2 cgCmul(vec2 a, vec2 b) { return vec2(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x); }
vec2 cgCdiv(vec2 a, vec2 b) { return vec2(a.x * b.x + a.y * b.y, a.y * b.x - a.x * b.y) / dot(b, b); }
vec2 cgCsqrt(vec2 z) {
    float r = length(z);
    float re = sqrt(max(0.5 * (r + z.x), 0.0));
    float im = sqrt(max(0.5 * (r - z.x), 0.0));
    return vec2(re, z.y < 0.0 ? -im : im);
}
float cgEnvFresnel1(float cosTheta, float eta, float k) {
    if (eta == 1.0 && k == 0.0) return 0.0;
    float c = clamp(cosTheta, 0.0, 1.0);
    if (c <= 0.0) return 1.0;
    vec2 n = vec2(eta, k);
    vec2 cosT = cgCsqrt(vec2(1.0, 0.0) - cgCdiv(vec2(1.0 - c * c, 0.0), cgCmul(n, n)));
    vec2 nCosT = cgCmul(n, cosT);
    vec2 rs = cgCdiv(vec2(c, 0.0) - nCosT, vec2(c, 0.0) + nCosT);
    vec2 rp = cgCdiv(n * c - cosT, n * c + cosT);
    return min(1.0, 0.5 * (dot(rs, rs) + dot(rp, rp)));
}
vec3 cgEnvFresnel(float cosTheta, vec3 eta, vec3 k) {
    return vec3(cgEnvFresnel1(cosTheta, eta.r, k.r), cgEnvFresnel1(cosTheta, eta.g, k.g),
                cgEnvFresnel1(cosTheta, eta.b, k.b));
}

vec3 cgEnvironmentTerm(vec3 p, vec3 n) {
    if (uEnvKind == 0) return vec3(0.0);
    float len = length(n);
    if (!(len > 0.0)) return vec3(0.0);
    n /= len;
    vec3 diffuse = uMaterial.kd * cgEnvSample(n, 5.0);
    if (uEnvKind == 1) return diffuse;
    vec3 v = normalize(uCameraPosition - p);
    float cosTheta = dot(n, v);
    vec3 mirrored = cgEnvSample(reflect(-v, n), uEnvLevel);
    if (uEnvKind == 2) return uMaterial.ks * mirrored + diffuse;
    vec3 f = cgEnvFresnel(cosTheta, uMaterial.eta, uMaterial.k);
    if (uEnvKind == 3) return uMaterial.ks * f * mirrored + diffuse;
    // Glass: through the object as if it were a ball (cg::environmentTerm says why).
    float eta = uMaterial.eta.g;
    vec3 through = vec3(0.0);
    vec3 t = refract(-v, n, 1.0 / eta);
    if (dot(t, t) > 0.0) {
        vec3 farNormal = n - 2.0 * dot(n, t) * t;
        vec3 o = refract(t, -farNormal, eta);
        if (!(dot(o, o) > 0.0)) o = reflect(t, -farNormal);
        through = cgEnvSample(normalize(o), uEnvLevel);
    }
    return uMaterial.ks * f * mirrored + (vec3(1.0) - f) * through;
}
