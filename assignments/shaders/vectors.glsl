// Assignment 1 in GLSL: the same functions as a1_vectors/vectors.cpp (GLSL has a
// built-in reflect(), hence the name reflection). Read a1_vectors/HANDOUT.md.
// After an edit, just run the program again: shaders are read at run time.

// A1G1: reflection. The mirror direction of l about n; both point away from the surface.
vec3 reflection(vec3 l, vec3 n) {
    CG_TODO(A1G1);
    return vec3(0.0);
}

// A1G2: halfway. The unit vector halfway between l and v; vec3(0) when |l + v| < 1e-6.
vec3 halfway(vec3 l, vec3 v) {
    CG_TODO(A1G2);
    return vec3(0.0);
}
