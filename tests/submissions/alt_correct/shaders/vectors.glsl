// Assignment 1 in GLSL, written on purpose unlike the obvious solution
// (tests/submissions/alt_correct/README.md).

// A1G1: R(L) = 2(L·N)N − L. GLSL's reflect() mirrors an incident direction,
// reflect(I, N) = I − 2(N·I)N, so the lecture's R(L) is its negation.
vec3 reflection(vec3 l, vec3 n) {
    return -reflect(l, n);
}

// A1G2: the squared length decides (‖L+V‖ < 1e-6 ⇔ ‖L+V‖² < 1e-12), and only a
// vector that passed is scaled by the inverse square root.
vec3 halfway(vec3 l, vec3 v) {
    vec3 sum = l + v;
    float length2 = dot(sum, sum);
    if (!(length2 >= 1e-12)) return vec3(0.0);
    return sum * inversesqrt(length2);
}
