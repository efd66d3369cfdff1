#pragma once
// Fitting a parametric BRDF to a measured table (assignment 4, A4T2): the framework's
// Levenberg–Marquardt driver around the student's fitResidual (assignments/include/cg/
// measured.h). The driver picks the cells, keeps the parameters in range, starts from a
// documented guess, stops cleanly on a residual that misbehaves, and reports the error per
// angle. It takes the residual as a function pointer, so the same driver fits with the
// solution, with a submission (inside cg-grade-worker) or with any course module.
#include "cg/brdf_table.h"
#include "cg/course_api.h"
#include "cg/material.h"
#include "cg/measured.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace cg {

using FitResidualFunction = glm::vec3 (*)(FitModel model, const Material& base, const float* params,
                                          const FitSample& sample);
using FitParameters = std::array<float, kFitParameterCount>;

// "blinn-phong" / "cook-torrance", as cg-fit and the rubric name them.
const char* fitModelName(FitModel model);
// Throws cg::Error listing the names when `name` is neither.
FitModel parseFitModel(const std::string& name);

// One table cell handed to the residual, with where it came from.
struct FitCell {
    int i = 0, j = 0, k = 0;   // the node: θi index, θo index, Δφ index (i <= j)
    float thetaI = 0.0f;       // radians
    float thetaO = 0.0f;
    float deltaPhi = 0.0f;     // the contract's Δφ: 0 back-scattering, π the mirror side
    FitSample sample;          // l, v with n = +z, and the table's value
};

// The cells a fit uses: every stored node (i <= j) with θi and θo below maxThetaDegrees
// (the grazing cells are the noisiest and where every model departs), one cell only where
// θi or θo is 0 (Δφ means nothing there, so the other Δφ nodes repeat it). l is in the xz
// plane (φi = 0), v at φo = Δφ, so Δφ = 0 puts V on the light's side and Δφ = π on the
// mirror side, the contract's convention. count > 0 keeps that many of them, chosen by a
// fixed-seed shuffle (the same cells on every run), in node order; count <= 0 keeps all.
std::vector<FitCell> fitCells(const MeasuredBrdf& table, float maxThetaDegrees = 80.0f, int count = 0);

struct FitOptions {
    float maxThetaDegrees = 80.0f;  // see fitCells
    int cells = 0;                  // see fitCells: 0 for all cells under the cut
    // The material the residual starts from: Cook-Torrance takes its eta and k (the
    // Fresnel term is not fitted); kd, ks and the shape are replaced by the parameters.
    Material base{};
    // The start of the solver; without it, the guess of fitBrdf's comment.
    std::optional<FitParameters> initial;
    int maxEvaluations = 3000;      // calls of the residual over all cells, Jacobians included
    double tolerance = 1e-7;        // Eigen's ftol and xtol (relative reduction, relative step)
};

// Why the fit stopped. The first four are the solver's own (Eigen's
// LevenbergMarquardtSpace::Status, worded in FitResult::status); the others are the
// driver's guards.
enum class FitOutcome {
    Converged,          // a relative-reduction, relative-step or orthogonality test held
    AtPrecisionLimit,   // a tolerance was too small for float residuals: no better point exists
    TooManyEvaluations, // maxEvaluations reached before convergence
    BadInput,           // no cells, or fewer residuals than parameters
    NonFinite,          // the residual returned NaN or Inf: the fit stopped there
    NotImplemented,     // the residual is 0 for every cell at two different parameter sets
};

// A word for each outcome, as the worker's answer and the reports carry it: "converged",
// "precision_limit", "too_many_evaluations", "bad_input", "non_finite", "not_implemented".
const char* fitOutcomeName(FitOutcome outcome);
// The outcome of a word fitOutcomeName gives; false for any other word.
bool parseFitOutcome(const std::string& name, FitOutcome& outcome);

// The fitted model against the table at one cell.
struct FitCellError {
    FitCell cell;
    glm::vec3 fitted{0.0f};      // the model's f at the fitted parameters (through the residual)
    // |fitted − measured| / max(|measured|, floor) (RGB norms), the floor 1% of the RMS of
    // |measured| over the fitted cells: where a table holds (nearly) 0, far from a narrow
    // lobe, a plain ratio would say nothing but "large".
    float relativeError = 0.0f;
};

// The error summed up per θi node.
struct FitThetaSummary {
    int i = 0;
    float thetaIDegrees = 0.0f;
    int cells = 0;
    float rmsRelativeError = 0.0f;
    float maxRelativeError = 0.0f;
};

struct FitResult {
    FitModel model = FitModel::CookTorrance;
    FitOutcome outcome = FitOutcome::BadInput;
    int solverStatus = -2;       // Eigen's LevenbergMarquardtSpace::Status as an int (-2: not started)
    std::string status;          // one sentence: what stopped the fit, for people
    FitParameters initial{};     // where the solver started (physical values)
    FitParameters params{};      // the fitted parameters (physical values): kd RGB, ks RGB, shape
    double rmsResidual = 0.0;    // sqrt(mean over cells and channels of the residual²) at params
    double initialRmsResidual = 0.0;
    int iterations = 0;
    int evaluations = 0;         // calls of the residual over all cells (guess, Jacobians included)
    double seconds = 0.0;
    int cellCount = 0;           // the cells fitted (fitCells), also when the fit stopped early
    std::vector<FitCellError> cells;         // empty unless the fit ran to an end with finite values
    std::vector<FitThetaSummary> perThetaI;  // one row per θi node that has cells

    bool converged() const { return outcome == FitOutcome::Converged || outcome == FitOutcome::AtPrecisionLimit; }
};

// Fits `model` to the table by Levenberg–Marquardt (Eigen, unsupported/Eigen/
// NonLinearOptimization) on the residual `residual` at fitCells(table, options...), with a
// central-difference Jacobian. The solver sees kd = x², ks = x² per channel, Blinn-Phong's
// s = exp(x) and Beckmann's m = 0.001 + 0.999 · logistic(x); the residual sees the physical
// values. The initial guess, unless options.initial gives one: for each shape of a coarse
// logarithmic grid (m from 0.02 to 1, s from 1 to 10⁴), kd and ks per channel by linear
// least squares (the residual of either model is affine in kd and ks), kept >= 1e-3; the
// shape with the smallest residual wins. Single-threaded and deterministic: the same
// table, residual and options give the same result bit for bit.
FitResult fitBrdf(const MeasuredBrdf& table, FitModel model, FitResidualFunction residual,
                  const FitOptions& options = {});
// The same with a course module's fitResidual.
FitResult fitBrdf(const MeasuredBrdf& table, FitModel model, const CourseApi& api, const FitOptions& options = {});

// The word for an Eigen LevenbergMarquardtSpace::Status value.
std::string describeSolverStatus(int solverStatus);

// A table with known parameters for tests, benches and the grader's fit test (which must
// not read files): `model` with the material's kd, ks, shininess or roughness, eta and k,
// evaluated by the framework's own closed forms (double precision: Lambert plus the
// contract's normalized Blinn-Phong, or Cook-Torrance with Beckmann's D, the V-cavity G and
// the exact Fresnel of the complex index eta − i k), then each stored node multiplied by
// (1 + noise · g), g standard normal from a fixed-seed generator of its own (the same
// numbers on every platform).
MeasuredBrdf syntheticFitTable(FitModel model, const Material& material, int thetaCount, int phiCount,
                               float noise = 0.0f, std::uint32_t seed = 1);

}  // namespace cg
