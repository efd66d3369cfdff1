#pragma once
// The virtual gonioreflectometer (cg-measure): it "measures" a virtual sample the way the
// lecture's instrument does (slides 12–14, 25), by lighting it from each incident
// direction and counting the light that leaves in each direction, but the sample is an
// explicit microsurface, so the measurement shows what the microfacet models of slides
// 43–52 leave out (multiple bounces, the real masking of a random surface).
//
// The sample: a random, periodic height field on a size × size grid of unit cells, each
// cell split into two planar triangles (the exact surface that is traced, no smoothing).
// Heights are white Gaussian noise blurred with a periodic Gaussian of `correlationCells`
// cells, then scaled so that the triangles' slopes have the RMS of Beckmann's m: the 2-D
// RMS slope sqrt(E[sx² + sy²]) is m, so each axis has standard deviation m/√2 (slopes
// are linear in the Gaussian heights, so they are Gaussian: Beckmann's slope
// distribution). The facets are perfect mirrors with the exact Fresnel reflectance of
// the sample's complex index (or F = 1). Rays reflect from facet to facet until they
// leave above the highest point or hit the bounce cap; what the cap stops is reported.
//
// The optional Lambertian substrate: the facet layer is a dielectric; at every facet hit
// the transmitted part (1 − F) of the ray's energy reaches a Lambertian base of albedo
// kd, and kd · (1 − F) of it leaves the sample diffusely (an ideal Lambertian emitter at
// the macro-surface, not traced against the facets again, no second Fresnel on the way
// out). So with eta = 1 (F = 0) the sample measures exactly kd/π, and with eta = 1.5 it is
// a glossy coat over a coloured base.
//
// What a table node holds: the average of f over its cell, weighted by cos θi cos θo.
// The cells are the nodes' neighbourhoods, θ in [θ_j − Δθ/2, θ_j + Δθ/2] and |Δφ| in
// [Δφ_k − Δφstep/2, Δφ_k + Δφstep/2], clipped to [0, π/2] and [0, π] (so the θ = 90°
// node's cell is the half cell [90° − Δθ/2, 90°], and 90° itself, which cannot be lit,
// is never needed). Incident directions are drawn in the incident node's cell with
// density ∝ cos θi (uniform over the cell's projected solid angle), azimuth uniform; the
// energy leaving into an outgoing cell, divided by the rays and the cell's projected
// solid angle ∫cos θo dω (the exact form of "cos θo(centre) · ΔΩ"), estimates that
// average. The average is symmetric in the two cells, so measuring every θi gives each
// stored node (i <= j) two estimates, incident cell i into outgoing cell j and incident
// cell j into outgoing cell i, which the table averages (MeasureResult::direct keeps
// them apart, to check reciprocity). Isotropy folds Δφ into |Δφ| in [0, π].
//
// Noise: each incident cell's rays are split into batches with their own seeds; a
// node's standard error is the spread of its batch estimates / √batches. The result is
// the same on any number of threads (each batch is a task writing only its own sums,
// added in batch order).
#include "cg/brdf_table.h"

#include <complex>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace cg::measure {

// The exact unpolarized Fresnel reflectance, in double, of an interface to the complex
// index eta + i k (k = 0: a dielectric, total internal reflection included for eta < 1),
// at the cosine cosTheta of the angle of incidence (clamped to [0, 1]). 0 at every angle
// for eta = 1, k = 0; 1 at grazing incidence otherwise.
double fresnel(double cosTheta, double eta, double k);

// The cell of node `index` of `count` nodes spread over [0, range] (both ends nodes): the
// node ± half a step, clipped to [0, range]. θ cells: range π/2; Δφ cells: range π.
struct CellRange {
    double lo, hi;
};
CellRange nodeCell(int index, int count, double range);

// ∫ cos θ dω over outgoing node (j, k)'s cell, both signs of Δφ (the fold through
// isotropy): what a node's energy is divided by.
double cellProjectedSolidAngle(int j, int k, int thetaCount, int phiCount);

// What is measured.
struct Sample {
    double roughness = 0.3;         // Beckmann's m: the height field's 2-D RMS slope
    glm::dvec3 eta{1.5};            // facets' index of refraction, per channel
    glm::dvec3 k{0.0};              // facets' extinction (0: a dielectric)
    bool perfectMirror = false;     // F = 1 at every facet (for energy checks)
    glm::dvec3 substrate{0.0};      // kd of the Lambertian base under a dielectric layer; 0: none
    std::string material = "custom";// what the index is ("gold", "eta 1.5"…), for the header
};

struct Settings {
    int thetaCount = 19;            // table nodes in θ (the contract's layout, measured.h)
    int phiCount = 19;              // table nodes in Δφ
    long long raysPerTheta = 200000;// rays per incident θ node
    int batches = 16;               // independent batches per incident node (standard errors)
    int threads = 0;                // 0: one per hardware thread
    int maxBounces = 32;            // a ray still on the surface after this many reflections is lost
    int fieldSize = 256;            // height field: size × size cells, periodic
    double correlationCells = 4.0;  // standard deviation of the height field's Gaussian blur, in cells
    std::uint64_t seed = 1;         // the height field and every batch's rays
};

// The explicit microsurface. Vertex (x, y) has height(x, y), both periodic with size().
class HeightField {
public:
    HeightField(int size, double roughness, double correlationCells, std::uint64_t seed);

    int size() const { return size_; }
    double height(int x, int y) const;  // any integers: wraps
    double maxHeight() const { return maxHeight_; }

    // The slopes (∂z/∂x, ∂z/∂y) of both triangles of every cell (2 · size² of each).
    void triangleSlopes(std::vector<double>& sx, std::vector<double>& sy) const;

    struct Hit {
        bool found = false;     // false: the ray left (rose above the highest point)
        bool stuck = false;     // false too, but the ray crossed more cells than a ray can (lost)
        double t = 0.0;
        glm::dvec3 point{0.0};  // wrapped into [0, size)²
        glm::dvec3 normal{0.0}; // the facet's unit normal, z > 0
        long long facet = -1;   // which triangle: 2 · cell + 0/1
    };
    // The first facet the ray o + t d (t > 0) hits from above, skipping facet `skip`
    // (the one the ray leaves). o must be on or above the surface, o.xy anywhere.
    Hit intersect(glm::dvec3 o, glm::dvec3 d, long long skip) const;

private:
    int size_;
    double maxHeight_ = 0.0;
    std::vector<double> heights_;  // size²
    std::vector<double> cellMax_;  // highest corner of each cell, to skip cells the ray passes over
};

struct MeasureResult {
    MeasuredBrdf table;  // nodes i <= j; header filled in (sample, measurement)
    // Before the reciprocity fold: the estimate of incident cell i into outgoing cell j,
    // for every i, j (index (i · N + j) · P + k), and its standard error.
    std::vector<glm::dvec3> direct, directError;
    std::vector<glm::dvec3> albedo;        // per incident node: all the energy that left
    std::vector<glm::dvec3> singleAlbedo;  // per incident node: what left after exactly one reflection
    std::vector<glm::dvec3> substrateAlbedo;  // per incident node: what left the Lambertian base
    double capLoss = 0.0;    // fraction of the incident energy (mean of RGB) stopped by the bounce cap
    double stuckLoss = 0.0;  // fraction lost by rays that crossed too many cells (grazing, rare)
    long long rays = 0;      // rays traced
    double seconds = 0.0;
    int threads = 1;
    double meanError = 0.0, maxError = 0.0;  // over the stored nodes' RGB standard errors (1/sr)
    double meanRelativeError = 0.0;          // mean of SE / value over the nodes with a value
};

MeasureResult measureTable(const Sample& sample, const Settings& settings);

// The plane-of-incidence curve of slides 12–14: light at exactly thetaIDeg, the viewer in
// the plane of incidence, θo from −90° to 90° in steps of stepDeg; θo > 0 on the mirror
// side (Δφ = π), θo < 0 on the light's side (Δφ = 0). A point's value is the average of
// f over θo ± step/2 (clipped to [0, 90°]) and |Δφ − π| (or |Δφ|) < step/2; the θo = 0
// point takes every azimuth. settings.raysPerTheta rays, settings.batches batches.
struct Curve {
    double thetaIDeg = 0.0;
    std::vector<double> thetaODeg;
    std::vector<glm::dvec3> value, error;
    long long rays = 0;
    double seconds = 0.0;
};
Curve measureCurve(const Sample& sample, const Settings& settings, double thetaIDeg, double stepDeg = 2.0);
// CSV: theta_o_deg,f_r,f_g,f_b,se_r,se_g,se_b, one line per point; throws cg::Error
// naming the file when it cannot be written.
void writeCurveCsv(const Curve& curve, const std::string& path);

// The header object MeasuredBrdf::save writes: the sample and how it was measured.
nlohmann::json describe(const Sample& sample, const Settings& settings, const MeasureResult& result);

}  // namespace cg::measure
