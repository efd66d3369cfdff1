// The material, as the C++ struct cg::Material (assignments/include/cg/material.h).
struct Material {
    vec3 ka;          // ambient reflectance
    vec3 kd;          // diffuse reflectance
    vec3 ks;          // specular reflectance
    float shininess;  // Phong / Blinn-Phong exponent s
    float roughness;  // Beckmann RMS slope m
    vec3 eta;         // index of refraction n_t / n_i, per channel
    vec3 k;           // extinction coefficient (0 for dielectrics)
    vec2 alpha;       // Ward's (alpha_x, alpha_y)
};
