#pragma once
// A measured isotropic BRDF table as the framework owns it: the nodes of the student
// contract's cg::BrdfTable (assignments/include/cg/measured.h: θi, θo in [0, π/2], Δφ in
// [0, π], nodes at both ends, only i <= j stored, NaN where i > j), the standard error of
// each node, and where the table came from. Its file format (.cgbrdf) is documented in
// data/README.md: a text header, then the nodes as little-endian float32.
#include "cg/measured.h"

#include <functional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

namespace cg {

class MeasuredBrdf {
public:
    MeasuredBrdf() = default;
    // A table of the given resolution, every stored node 0, every i > j node NaN.
    MeasuredBrdf(int thetaCount, int phiCount);

    // Samples f(θi, θo, Δφ) at every stored node (i <= j); the standard errors are 0.
    static MeasuredBrdf fromFunction(int thetaCount, int phiCount,
                                     const std::function<glm::vec3(float thetaI, float thetaO, float deltaPhi)>& f);

    // Reads a .cgbrdf file; throws cg::Error naming the file, the header line or the byte
    // offset, and what is wrong (a truncated file, a resolution out of range, a NaN in a
    // stored node, a number where i > j).
    static MeasuredBrdf load(const std::string& path);
    void save(const std::string& path) const;

    int thetaCount() const { return thetaCount_; }
    int phiCount() const { return phiCount_; }
    float thetaAt(int i) const;  // radians
    float phiAt(int k) const;    // radians
    std::size_t index(int i, int j, int k) const {
        return (static_cast<std::size_t>(i) * thetaCount_ + j) * phiCount_ + k;
    }

    // Stored nodes (i <= j); the setters ignore i > j.
    glm::vec3 value(int i, int j, int k) const { return values_[index(i, j, k)]; }
    glm::vec3 standardError(int i, int j, int k) const { return errors_[index(i, j, k)]; }
    void set(int i, int j, int k, glm::vec3 value, glm::vec3 standardError = glm::vec3(0.0f));

    // The node at (i, j, k) read through reciprocity, for any i, j.
    glm::vec3 symmetric(int i, int j, int k) const { return i <= j ? value(i, j, k) : value(j, i, k); }

    // The student contract's view (no copy; valid while this table lives).
    BrdfTable view() const { return {thetaCount_, phiCount_, values_.data()}; }

    const std::vector<glm::vec3>& values() const { return values_; }

    // Free-form description: "name", "sample" (what was measured: the microsurface's RMS
    // slope, the Fresnel preset, the substrate…), "measurement" (rays, seconds, threads,
    // seed, the tool's version), "units" ("1/sr").
    nlohmann::json header = nlohmann::json::object();

    static constexpr int kMaxThetaCount = 181;  // 0.5° steps
    static constexpr int kMaxPhiCount = 361;

private:
    int thetaCount_ = 0;
    int phiCount_ = 0;
    std::vector<glm::vec3> values_;
    std::vector<glm::vec3> errors_;
};

}  // namespace cg
