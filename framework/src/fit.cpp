// The Levenberg–Marquardt fit of a BRDF model to a measured table (cg/fit.h).
//
// Eigen's port of MINPACK's lmder (unsupported/Eigen/NonLinearOptimization) does the
// minimisation: a header-only solver that is a Debian package, for a dense problem of 7
// unknowns. Everything here is what the solver cannot know: which cells, the change of
// variables that keeps the parameters physical, the start, the Jacobian by differences
// (the residual is a C function in a loaded module: it has no derivatives to offer), and
// what to do when the student's residual returns something that is not a number.
#include "cg/fit.h"

#include "cg/error.h"
#include "cg/math.h"
#include "cg/measure.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <utility>

#include <Eigen/Core>
#include <unsupported/Eigen/NonLinearOptimization>
#include <glm/geometric.hpp>

namespace cg {

namespace {

constexpr float kMinRoughness = 1e-3f;
constexpr float kMaxRoughness = 1.0f;
constexpr float kMinReflectance = 1e-3f;  // the start of kd, ks: x = 0 would have no gradient

// ---------------------------------------------------------------------------------------
// The change of variables: the solver's x against the physical parameters.

double logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }

FitParameters physical(FitModel model, const double* x) {
    FitParameters p{};
    for (int c = 0; c < 6; ++c) p[c] = static_cast<float>(x[c] * x[c]);
    if (model == FitModel::CookTorrance) {
        p[6] = static_cast<float>(kMinRoughness + (kMaxRoughness - kMinRoughness) * logistic(x[6]));
    } else {
        // exp of more than ~88 overflows a float; the contract's shininess ends at 1e6 anyway.
        p[6] = static_cast<float>(std::exp(std::min(x[6], std::log(1e6))));
    }
    return p;
}

Eigen::VectorXd solverVariables(FitModel model, const FitParameters& p) {
    Eigen::VectorXd x(kFitParameterCount);
    for (int c = 0; c < 6; ++c) x[c] = std::sqrt(std::max(static_cast<double>(p[c]), 0.0));
    if (model == FitModel::CookTorrance) {
        const double span = kMaxRoughness - kMinRoughness;
        const double t = std::clamp((static_cast<double>(p[6]) - kMinRoughness) / span, 1e-6, 1.0 - 1e-6);
        x[6] = std::log(t / (1.0 - t));
    } else {
        x[6] = std::log(std::max(static_cast<double>(p[6]), 1e-3));
    }
    return x;
}

// ---------------------------------------------------------------------------------------
// The residual over all cells, guarded.

struct Evaluator {
    FitModel model;
    const Material& base;
    FitResidualFunction residual;
    const std::vector<FitCell>& cells;
    int evaluations = 0;
    bool nonFinite = false;
    std::string nonFiniteWhere;

    // Fills out (3 per cell); false (and the reason recorded) at the first NaN or Inf.
    bool operator()(const FitParameters& p, Eigen::VectorXd& out) {
        ++evaluations;
        out.resize(static_cast<Eigen::Index>(3 * cells.size()));
        for (std::size_t n = 0; n < cells.size(); ++n) {
            const glm::vec3 r = residual(model, base, p.data(), cells[n].sample);
            for (int c = 0; c < 3; ++c) {
                if (!std::isfinite(r[c])) {
                    nonFinite = true;
                    const FitCell& cell = cells[n];
                    char text[256];
                    std::snprintf(text, sizeof text,
                                  "fitResidual returned %g at the cell θi = %.1f°, θo = %.1f°, Δφ = %.1f° "
                                  "with kd = (%g, %g, %g), ks = (%g, %g, %g), shape = %g",
                                  static_cast<double>(r[c]), cell.thetaI / kRadiansPerDegree,
                                  cell.thetaO / kRadiansPerDegree, cell.deltaPhi / kRadiansPerDegree,
                                  static_cast<double>(p[0]), static_cast<double>(p[1]), static_cast<double>(p[2]),
                                  static_cast<double>(p[3]), static_cast<double>(p[4]), static_cast<double>(p[5]),
                                  static_cast<double>(p[6]));
                    nonFiniteWhere = text;
                    return false;
                }
                out[static_cast<Eigen::Index>(3 * n + c)] = r[c];
            }
        }
        return true;
    }
};

double rms(const Eigen::VectorXd& r) { return r.size() ? std::sqrt(r.squaredNorm() / r.size()) : 0.0; }

// What Eigen's LevenbergMarquardt calls: the residual of the solver's variables and its
// Jacobian by central differences (the residuals are floats: a step of ~float ε^(1/3)
// balances rounding against truncation).
struct SolverFunctor {
    using Scalar = double;
    enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
    using InputType = Eigen::VectorXd;
    using ValueType = Eigen::VectorXd;
    using JacobianType = Eigen::MatrixXd;

    Evaluator& evaluate;
    int valueCount;

    int inputs() const { return kFitParameterCount; }
    int values() const { return valueCount; }

    int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
        return evaluate(physical(evaluate.model, x.data()), f) ? 0 : -1;
    }

    int df(const Eigen::VectorXd& x, Eigen::MatrixXd& jacobian) const {
        jacobian.resize(valueCount, kFitParameterCount);
        Eigen::VectorXd plus, minus;
        for (int j = 0; j < kFitParameterCount; ++j) {
            const double h = 5e-3 * std::max(1.0, std::abs(x[j]));
            Eigen::VectorXd xp = x, xm = x;
            xp[j] += h;
            xm[j] -= h;
            if (!evaluate(physical(evaluate.model, xp.data()), plus)) return -1;
            if (!evaluate(physical(evaluate.model, xm.data()), minus)) return -1;
            jacobian.col(j) = (plus - minus) / (xp[j] - xm[j]);
        }
        // The driver counts the evaluations itself; 0 tells Eigen this was a Jacobian.
        return 0;
    }
};

// ---------------------------------------------------------------------------------------
// The start: a coarse search over the shape, with kd and ks by linear least squares.

struct Guess {
    FitParameters params{};
    double rms = std::numeric_limits<double>::infinity();
};

// The residual of either model is r = r0 + kd_c a_c + ks_c b_c per channel c, with r0 the
// residual at kd = ks = 0, a and b the changes for kd = 1 and ks = 1. Minimising ‖r‖² over
// kd_c, ks_c >= kMinReflectance is a 2 × 2 problem per channel.
Guess linearGuess(const FitParameters& shapeOnly, const Eigen::VectorXd& r0, const Eigen::VectorXd& rd,
                  const Eigen::VectorXd& rs) {
    Guess g;
    g.params = shapeOnly;
    double sum = 0.0;
    const Eigen::Index cells = r0.size() / 3;
    for (int c = 0; c < 3; ++c) {
        double aa = 0, ab = 0, bb = 0, ar = 0, br = 0, rr = 0;
        for (Eigen::Index n = 0; n < cells; ++n) {
            const Eigen::Index q = 3 * n + c;
            const double a = rd[q] - r0[q], b = rs[q] - r0[q], r = r0[q];
            aa += a * a, ab += a * b, bb += b * b, ar += a * r, br += b * r, rr += r * r;
        }
        auto cost = [&](double kd, double ks) {
            return rr + kd * kd * aa + ks * ks * bb + 2 * kd * ks * ab + 2 * kd * ar + 2 * ks * br;
        };
        const double lo = kMinReflectance;
        double kd = lo, ks = lo;
        const double det = aa * bb - ab * ab;
        if (det > 1e-12 * aa * bb && aa > 0 && bb > 0) {
            kd = (-ar * bb + br * ab) / det;
            ks = (-br * aa + ar * ab) / det;
        }
        // Outside the box, the best point is on one of its two lower edges.
        if (!(kd >= lo && ks >= lo)) {
            const double ksAlone = bb > 0 ? std::max(lo, -(br + lo * ab) / bb) : lo;
            const double kdAlone = aa > 0 ? std::max(lo, -(ar + lo * ab) / aa) : lo;
            if (cost(lo, ksAlone) <= cost(kdAlone, lo)) {
                kd = lo, ks = ksAlone;
            } else {
                kd = kdAlone, ks = lo;
            }
        }
        g.params[c] = static_cast<float>(kd);
        g.params[3 + c] = static_cast<float>(ks);
        sum += std::max(0.0, cost(kd, ks));
    }
    g.rms = std::sqrt(sum / std::max<Eigen::Index>(1, r0.size()));
    return g;
}

std::vector<float> shapeGrid(FitModel model) {
    std::vector<float> grid;
    if (model == FitModel::CookTorrance) {
        for (int e = 0; e <= 12; ++e) grid.push_back(static_cast<float>(0.02 * std::pow(50.0, e / 12.0)));  // 0.02 … 1
    } else {
        for (int e = 0; e <= 16; ++e) grid.push_back(static_cast<float>(std::pow(10.0, e / 4.0)));  // 1 … 1e4
    }
    return grid;
}

// ---------------------------------------------------------------------------------------
// The framework's own closed forms of the two models, in double, for syntheticFitTable.

glm::dvec3 closedForm(FitModel model, const Material& m, double thetaI, double thetaO, double deltaPhi) {
    const glm::dvec3 l(std::sin(thetaI), 0.0, std::cos(thetaI));
    const glm::dvec3 v(std::sin(thetaO) * std::cos(deltaPhi), std::sin(thetaO) * std::sin(deltaPhi), std::cos(thetaO));
    const double nl = l.z, nv = v.z;
    const glm::dvec3 kd(m.kd), ks(m.ks);
    if (!(nl > 1e-12 && nv > 1e-12)) return glm::dvec3(0.0);
    const glm::dvec3 sum = l + v;
    const double len = glm::length(sum);
    if (!(len > 0.0)) return kd / kPi;
    const glm::dvec3 h = sum / len;
    const double nh = h.z;
    if (model == FitModel::BlinnPhongNormalized) {
        const double s = m.shininess;
        const double c = (s + 2.0) * (s + 4.0) / (8.0 * kPi * (std::exp2(-0.5 * s) + s));
        return kd / kPi + ks * (c * std::pow(std::max(nh, 0.0), s));
    }
    const double r2 = static_cast<double>(m.roughness) * m.roughness;
    const double cos2 = nh * nh;
    const double d = nh > 0.0 ? std::exp(-(1.0 - cos2) / (cos2 * r2)) / (kPi * r2 * cos2 * cos2) : 0.0;
    const double vh = glm::dot(v, h);
    const double g = vh > 0.0 ? std::min({1.0, 2.0 * nh * nv / vh, 2.0 * nh * nl / vh}) : 0.0;
    glm::dvec3 f;
    for (int c = 0; c < 3; ++c) f[c] = measure::fresnel(vh, m.eta[c], m.k[c]);  // the gonioreflectometer's, in double
    return kd / kPi + ks * f * (d * g / (4.0 * nl * nv));
}

// A standard normal number from two 32-bit draws of mt19937 (whose output the C++ standard
// fixes), by Box–Muller: std::normal_distribution differs between standard libraries.
double standardNormal(std::mt19937& rng) {
    const double u1 = (static_cast<double>(rng()) + 0.5) / 4294967296.0;
    const double u2 = (static_cast<double>(rng()) + 0.5) / 4294967296.0;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

}  // namespace

const char* fitModelName(FitModel model) {
    return model == FitModel::CookTorrance ? "cook-torrance" : "blinn-phong";
}

FitModel parseFitModel(const std::string& name) {
    if (name == "cook-torrance") return FitModel::CookTorrance;
    if (name == "blinn-phong") return FitModel::BlinnPhongNormalized;
    throw Error("unknown fit model '" + name + "': use cook-torrance or blinn-phong");
}

namespace {
constexpr std::pair<FitOutcome, const char*> kOutcomeNames[] = {
    {FitOutcome::Converged, "converged"},
    {FitOutcome::AtPrecisionLimit, "precision_limit"},
    {FitOutcome::TooManyEvaluations, "too_many_evaluations"},
    {FitOutcome::BadInput, "bad_input"},
    {FitOutcome::NonFinite, "non_finite"},
    {FitOutcome::NotImplemented, "not_implemented"},
};
}  // namespace

const char* fitOutcomeName(FitOutcome outcome) {
    for (const auto& [o, name] : kOutcomeNames) {
        if (o == outcome) return name;
    }
    return "bad_input";
}

bool parseFitOutcome(const std::string& name, FitOutcome& outcome) {
    for (const auto& [o, word] : kOutcomeNames) {
        if (name == word) {
            outcome = o;
            return true;
        }
    }
    return false;
}

std::vector<FitCell> fitCells(const MeasuredBrdf& table, float maxThetaDegrees, int count) {
    std::vector<FitCell> cells;
    const float cut = maxThetaDegrees * kRadiansPerDegree;
    for (int i = 0; i < table.thetaCount(); ++i) {
        const float thetaI = table.thetaAt(i);
        if (!(thetaI < cut)) break;
        for (int j = i; j < table.thetaCount(); ++j) {
            const float thetaO = table.thetaAt(j);
            if (!(thetaO < cut)) break;
            const int phiNodes = (i == 0 || j == 0) ? 1 : table.phiCount();
            for (int k = 0; k < phiNodes; ++k) {
                FitCell cell;
                cell.i = i, cell.j = j, cell.k = k;
                cell.thetaI = thetaI, cell.thetaO = thetaO, cell.deltaPhi = table.phiAt(k);
                cell.sample.l = glm::vec3(std::sin(thetaI), 0.0f, std::cos(thetaI));
                cell.sample.v = glm::vec3(std::sin(thetaO) * std::cos(cell.deltaPhi),
                                          std::sin(thetaO) * std::sin(cell.deltaPhi), std::cos(thetaO));
                cell.sample.measured = table.value(i, j, k);
                cells.push_back(cell);
            }
        }
    }
    if (count > 0 && static_cast<std::size_t>(count) < cells.size()) {
        // A partial Fisher–Yates shuffle of the indices with a fixed seed, then node order.
        std::vector<std::size_t> order(cells.size());
        for (std::size_t n = 0; n < order.size(); ++n) order[n] = n;
        std::mt19937 rng(20261218u);
        for (std::size_t n = 0; n < static_cast<std::size_t>(count); ++n) {
            const std::size_t pick = n + rng() % (order.size() - n);
            std::swap(order[n], order[pick]);
        }
        order.resize(static_cast<std::size_t>(count));
        std::sort(order.begin(), order.end());
        std::vector<FitCell> kept;
        kept.reserve(order.size());
        for (std::size_t n : order) kept.push_back(cells[n]);
        cells.swap(kept);
    }
    return cells;
}

std::string describeSolverStatus(int s) {
    namespace LM = Eigen::LevenbergMarquardtSpace;
    switch (s) {
        case LM::NotStarted: return "not started";
        case LM::Running: return "running";
        case LM::ImproperInputParameters: return "improper input parameters";
        case LM::RelativeReductionTooSmall: return "converged: the relative reduction of the sum of squares is below ftol";
        case LM::RelativeErrorTooSmall: return "converged: the relative change of the parameters is below xtol";
        case LM::RelativeErrorAndReductionTooSmall:
            return "converged: the relative reduction of the sum of squares and the parameters' change are below tolerance";
        case LM::CosinusTooSmall: return "converged: the residual is orthogonal to the Jacobian's columns";
        case LM::TooManyFunctionEvaluation: return "stopped: too many evaluations of the residual";
        case LM::FtolTooSmall: return "at the precision limit: no further reduction of the sum of squares is possible";
        case LM::XtolTooSmall: return "at the precision limit: no further improvement of the parameters is possible";
        case LM::GtolTooSmall: return "at the precision limit: the residual is orthogonal to the Jacobian to machine precision";
        case LM::UserAsked: return "stopped by the driver";
        default: return "unknown solver status " + std::to_string(s);
    }
}

FitResult fitBrdf(const MeasuredBrdf& table, FitModel model, const CourseApi& api, const FitOptions& options) {
    return fitBrdf(table, model, api.fitResidual, options);
}

FitResult fitBrdf(const MeasuredBrdf& table, FitModel model, FitResidualFunction residual, const FitOptions& options) {
    namespace LM = Eigen::LevenbergMarquardtSpace;
    const auto start = std::chrono::steady_clock::now();
    FitResult result;
    result.model = model;
    auto finish = [&]() -> FitResult& {
        result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return result;
    };

    const std::vector<FitCell> cells = fitCells(table, options.maxThetaDegrees, options.cells);
    result.cellCount = static_cast<int>(cells.size());
    if (3 * cells.size() < static_cast<std::size_t>(kFitParameterCount) || residual == nullptr) {
        result.outcome = FitOutcome::BadInput;
        result.status = residual == nullptr ? "no residual function to fit with"
                                            : "only " + std::to_string(cells.size()) +
                                                  " cells under the θ cut: a fit of 7 parameters needs at least 3";
        return finish();
    }
    Evaluator evaluate{model, options.base, residual, cells};
    auto stopNonFinite = [&]() -> FitResult& {
        result.outcome = FitOutcome::NonFinite;
        result.solverStatus = LM::UserAsked;
        result.status = "the fit stopped: " + evaluate.nonFiniteWhere;
        result.evaluations = evaluate.evaluations;
        return finish();
    };

    // The start.
    if (options.initial) {
        result.initial = *options.initial;
    } else {
        Guess best;
        bool first = true;
        for (float shape : shapeGrid(model)) {
            FitParameters p{};
            p[6] = shape;
            Eigen::VectorXd r0, rd, rs;
            if (!evaluate(p, r0)) return stopNonFinite();
            for (int c = 0; c < 3; ++c) p[c] = 1.0f;
            if (!evaluate(p, rd)) return stopNonFinite();
            for (int c = 0; c < 3; ++c) p[c] = 0.0f, p[3 + c] = 1.0f;
            if (!evaluate(p, rs)) return stopNonFinite();
            // A residual that is 0 at kd = ks = 0 and at kd = 1 on a table that is not 0
            // everywhere computes nothing: the stub's "return 0".
            if (first && r0.isZero(0.0) && rd.isZero(0.0)) {
                bool tableIsZero = true;
                for (const FitCell& cell : cells) tableIsZero = tableIsZero && cell.sample.measured == glm::vec3(0.0f);
                if (!tableIsZero) {
                    result.outcome = FitOutcome::NotImplemented;
                    // Worded by what it does: the grader adds "not implemented" only where
                    // a CG_TODO is still there.
                    result.status = "fitResidual returns 0 at every cell for two different parameter sets "
                                    "(kd = ks = 0, and kd = 1): it does not depend on the model or the table, "
                                    "so there is nothing to fit";
                    result.evaluations = evaluate.evaluations;
                    return finish();
                }
            }
            first = false;
            FitParameters shapeOnly{};
            shapeOnly[6] = shape;
            const Guess g = linearGuess(shapeOnly, r0, rd, rs);
            if (g.rms < best.rms) best = g;
        }
        result.initial = best.params;
    }

    // The solve.
    Eigen::VectorXd x = solverVariables(model, result.initial);
    result.initial = physical(model, x.data());
    SolverFunctor functor{evaluate, static_cast<int>(3 * cells.size())};
    Eigen::LevenbergMarquardt<SolverFunctor> lm(functor);
    lm.parameters.ftol = options.tolerance;
    lm.parameters.xtol = options.tolerance;
    // Eigen counts a Jacobian as one call of df; the budget here is the driver's own count
    // of residual passes, so the solver's limit is only a backstop.
    lm.parameters.maxfev = std::max(1, options.maxEvaluations);
    Eigen::VectorXd r;
    if (!evaluate(result.initial, r)) return stopNonFinite();
    result.initialRmsResidual = rms(r);

    LM::Status status = lm.minimizeInit(x);
    if (status == LM::ImproperInputParameters) {
        result.outcome = FitOutcome::BadInput;
        result.solverStatus = status;
        result.status = describeSolverStatus(status);
        return finish();
    }
    do {
        status = lm.minimizeOneStep(x);
        if (status == LM::Running && evaluate.evaluations >= options.maxEvaluations) {
            status = LM::TooManyFunctionEvaluation;
        }
    } while (status == LM::Running);
    result.iterations = static_cast<int>(lm.iter);
    result.solverStatus = status;
    if (evaluate.nonFinite) return stopNonFinite();

    result.params = physical(model, x.data());
    if (!evaluate(result.params, r)) return stopNonFinite();
    result.rmsResidual = rms(r);
    result.evaluations = evaluate.evaluations;
    switch (status) {
        case LM::RelativeReductionTooSmall:
        case LM::RelativeErrorTooSmall:
        case LM::RelativeErrorAndReductionTooSmall:
        case LM::CosinusTooSmall: result.outcome = FitOutcome::Converged; break;
        case LM::FtolTooSmall:
        case LM::XtolTooSmall:
        case LM::GtolTooSmall: result.outcome = FitOutcome::AtPrecisionLimit; break;
        case LM::TooManyFunctionEvaluation: result.outcome = FitOutcome::TooManyEvaluations; break;
        default: result.outcome = FitOutcome::BadInput; break;
    }
    result.status = describeSolverStatus(status);

    // The error per angle, with the model's value recovered from the residual itself.
    double measuredSquares = 0.0;
    for (const FitCell& cell : cells) measuredSquares += glm::dot(cell.sample.measured, cell.sample.measured);
    const float floor = static_cast<float>(0.01 * std::sqrt(measuredSquares / static_cast<double>(cells.size())));
    result.cells.reserve(cells.size());
    for (std::size_t n = 0; n < cells.size(); ++n) {
        FitCellError e;
        e.cell = cells[n];
        const glm::vec3 res(r[static_cast<Eigen::Index>(3 * n)], r[static_cast<Eigen::Index>(3 * n + 1)],
                            r[static_cast<Eigen::Index>(3 * n + 2)]);
        e.fitted = e.cell.sample.measured + res / e.cell.sample.l.z;
        const float measured = glm::length(e.cell.sample.measured);
        const float diff = glm::length(e.fitted - e.cell.sample.measured);
        const float scale = std::max(measured, floor);
        e.relativeError = scale > 0.0f ? diff / scale : diff;
        result.cells.push_back(e);
    }
    for (const FitCellError& e : result.cells) {
        if (result.perThetaI.empty() || result.perThetaI.back().i != e.cell.i) {
            FitThetaSummary row;
            row.i = e.cell.i;
            row.thetaIDegrees = e.cell.thetaI / kRadiansPerDegree;
            result.perThetaI.push_back(row);
        }
        FitThetaSummary& row = result.perThetaI.back();
        ++row.cells;
        row.rmsRelativeError += e.relativeError * e.relativeError;
        row.maxRelativeError = std::max(row.maxRelativeError, e.relativeError);
    }
    for (FitThetaSummary& row : result.perThetaI) row.rmsRelativeError = std::sqrt(row.rmsRelativeError / row.cells);
    return finish();
}

MeasuredBrdf syntheticFitTable(FitModel model, const Material& material, int thetaCount, int phiCount, float noise,
                               std::uint32_t seed) {
    MeasuredBrdf table = MeasuredBrdf::fromFunction(thetaCount, phiCount, [&](float ti, float to, float dp) {
        return glm::vec3(closedForm(model, material, ti, to, dp));
    });
    std::mt19937 rng(seed);
    for (int i = 0; i < thetaCount; ++i) {
        for (int j = i; j < thetaCount; ++j) {
            for (int k = 0; k < phiCount; ++k) {
                glm::vec3 f = table.value(i, j, k);
                glm::vec3 error(0.0f);
                if (noise > 0.0f) {
                    for (int c = 0; c < 3; ++c) {
                        const double g = standardNormal(rng);
                        error[c] = static_cast<float>(noise * f[c]);
                        f[c] = static_cast<float>(f[c] * (1.0 + noise * g));
                    }
                }
                table.set(i, j, k, f, error);
            }
        }
    }
    table.header["name"] = std::string("synthetic ") + fitModelName(model);
    table.header["sample"] = {{"model", fitModelName(model)},
                              {"kd", {material.kd.x, material.kd.y, material.kd.z}},
                              {"ks", {material.ks.x, material.ks.y, material.ks.z}},
                              {"shininess", material.shininess},
                              {"roughness", material.roughness},
                              {"eta", {material.eta.x, material.eta.y, material.eta.z}},
                              {"k", {material.k.x, material.k.y, material.k.z}},
                              {"noise", noise},
                              {"seed", seed}};
    return table;
}

}  // namespace cg
