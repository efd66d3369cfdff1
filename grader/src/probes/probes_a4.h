#pragma once
// What the probes of assignment 4 share (private to grader/src/probes/): the tables,
// environment maps and coefficient sets that the inputs name by number (an input record
// is floats, so a table of 19 × 19 × 19 nodes travels as its number and the worker and
// the parent build the same one in code), and the staff's reference formulas in double,
// with the switches that make the suspects' mistakes. probes_a4.cpp holds these and the
// probes of A4T1 and A4T2; probes_a4_sh.cpp those of A4T3.
#include "cg/brdf_table.h"
#include "cg/measured.h"
#include "probes/probes.h"

#include <array>
#include <string>
#include <vector>

namespace cg::grader::a4 {

// --- tables (A4T1) -------------------------------------------------------------------

// The built-in tables, by number: 0 a smooth analytic one at 7 θ × 9 Δφ nodes, not symmetric
// in θi and θo within the stored half; 1 the minimal 2 × 2; 2 a delta-like one (one bright
// node, at (3, 5, 6) of 9 × 9); 3 a larger one, 19 × 19, a glossy lobe about the mirror
// direction. Numbers outside [0, kTableCount) read as table 0 (a worker never crashes on
// an input).
inline constexpr int kTableCount = 4;
const MeasuredBrdf& builtInTable(int number);
const char* tableName(int number);

// The staff's look-up in double, with the mistakes the suspects make.
struct LookupMistakes {
    bool lowerPlusOne = false;   // the cell's lower node is floor(x) + 1
    bool scaleByCount = false;   // x = θ · N / (π/2) instead of θ · (N − 1) / (π/2)
    bool noWrap = false;         // Δφ only |Δφ| (then clamped to [0, π])
    bool wrapNoMirror = false;   // Δφ = fmod(|Δφ|, 2π), never 2π − Δφ (then clamped)
    bool noReciprocity = false;  // node (i, j) read as stored, NaN where i > j
    bool pastTheEnd = false;     // the lower node is floor(x) even at the far edge: NaN there
    bool nearest = false;        // the nearest node instead of the trilinear filter
};
glm::dvec3 referenceLookup(const BrdfTable& table, double thetaI, double thetaO, double deltaPhi,
                           const LookupMistakes& mistakes = {});
// The angles of tabulatedBrdf (θi, θo, Δφ), in double; false where it answers 0.
bool referenceAngles(glm::vec3 n, glm::vec3 l, glm::vec3 v, double& thetaI, double& thetaO, double& deltaPhi);

// The mistakes of one suspect: the switch `which` of LookupMistakes or ShMistakes on.
template <class M>
M mistake(bool M::*which) {
    M m;
    m.*which = true;
    return m;
}

// --- environment maps (A4T3) ---------------------------------------------------------

// The built-in maps, by kind (and a seed for the random ones):
enum MapKind : int {
    kRandomSmall = 0,  // 16 × 8, every texel drawn in [0, 2) per channel
    kRandomLarge = 1,  // 32 × 16, the same
    kConstant = 2,     // 16 × 8, (1, 0.5, 0.25) everywhere
    kPoleTexel = 3,    // 16 × 8, one bright texel (50) at the north pole, the rest 0
    kSmoothSky = 4,    // 32 × 16, a sky: ambient plus a few wide lobes, random, non-negative
    kSideTexel = 5,    // 32 × 16, one bright texel (50) near the equator, the rest 0
    kMapKindCount = 6,
};
struct OwnedMap {
    int width = 0, height = 0;
    std::vector<glm::vec3> texels;
    EnvironmentMap view() const { return {width, height, texels.data()}; }
};
OwnedMap builtInMap(int kind, int seed);
const char* mapName(int kind);

// The coefficient sets of shEvaluate's and shIrradiance's inputs, by number:
//   [0, kUnitSets): random, l-th band drawn with a spread of 1/(1 + l), like a real
//                    environment's decaying spectrum;
//   kUnitSets + k:  (1, 1, 1) at index k (0 … 80), 0 elsewhere: one basis function alone;
//   kMapSets + 1000 kind + seed: the order-8 projection (in double) of that built-in map.
inline constexpr int kUnitSets = 100000;
inline constexpr int kMapSets = 200000;
using Coefficients = std::array<glm::vec3, shCoefficientCount(kShMaxOrder)>;
const Coefficients& coefficientSet(int number);

// The staff's SH in double, with the mistakes the suspects make.
struct ShMistakes {
    bool noSqrt2 = false;          // m != 0 without √2
    bool condonShortley = false;   // with the phase (−1)^m
    bool noFactorials = false;     // K_lm = √((2l + 1)/(4π)), without (l − m)!/(l + m)!
    bool cosSinSwapped = false;    // cos(|m|φ) for m < 0 and sin(mφ) for m > 0
    bool signedSine = false;       // sin(mφ) with m < 0 itself: Y_l−m's sign flipped
};
double referenceBasis(int l, int m, glm::dvec3 dir, const ShMistakes& mistakes = {});
// How a projection is weighted, for its suspects.
enum class Weight { Exact, SinApprox, NoSin, None, MeanOverSphere, CornerDirection, RowsFromBottom };
Coefficients referenceProject(const EnvironmentMap& env, int order, Weight weight = Weight::Exact);
// Â_l of the clamped cosine (measured.h), and its mistakes.
double cosineLobe(int l);
// Σ_lm a_l coeffs Y_lm(n), l <= order, with a_l = lobe[l].
glm::dvec3 referenceConvolve(const Coefficients& coeffs, int order, glm::dvec3 n,
                             const std::array<double, kShMaxOrder + 1>& lobe);

// --- the probes ----------------------------------------------------------------------

std::vector<Probe> tableProbes();  // tableLookup, tabulatedBrdf (A4T1)
Probe fitResidualProbe();          // A4T2
std::vector<Probe> shProbes();     // shBasis, shProject, shEvaluate, shIrradiance (A4T3)

}  // namespace cg::grader::a4

namespace cg::grader {
// Assignment 4's probes in task order (probes_a4.cpp), as probes.cpp lists them.
std::vector<Probe> assignment4Probes();
}  // namespace cg::grader
