#pragma once
// The grader's random numbers: PCG32 (O'Neill 2014), so that a seed gives the same
// inputs on every platform and standard library (std::uniform_real_distribution
// does not promise that).
#include <cmath>
#include <cstdint>
#include <glm/vec3.hpp>

namespace cg::grader {

class Rng {
public:
    explicit Rng(uint64_t seed, uint64_t stream = 54u) : increment_((stream << 1u) | 1u) {
        next();
        state_ += seed;
        next();
    }

    uint32_t next() {
        const uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + increment_;
        const uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
        const uint32_t rot = static_cast<uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }

    // Uniform in [0, 1), 24 bits: exactly representable as a float.
    float uniform() { return static_cast<float>(next() >> 8) * (1.0f / 16777216.0f); }
    float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }

    // Uniform on the unit sphere (Archimedes: z uniform in [-1, 1]).
    glm::vec3 unitVector() {
        const float z = uniform(-1.0f, 1.0f);
        const float phi = 6.2831853071795864f * uniform();
        const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        return glm::vec3(r * std::cos(phi), r * std::sin(phi), z);
    }

    // A unit vector in the hemisphere around n (n unit).
    glm::vec3 hemisphere(glm::vec3 n) {
        glm::vec3 d = unitVector();
        return (d.x * n.x + d.y * n.y + d.z * n.z) < 0.0f ? -d : d;
    }

private:
    uint64_t state_ = 0;
    uint64_t increment_;
};

}  // namespace cg::grader
