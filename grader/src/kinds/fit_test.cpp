// Fit tests (A4T2): the framework's Levenberg–Marquardt driver (cg/fit.h) fits a model to
// a built-in table with the submission's fitResidual, in the worker; the fitted
// parameters and the residual are scored against the solution's fit of the same table,
// stored by bless. A wrong residual shows in one of three ways, each its own message: the
// fit does not converge (or stops on a NaN), it converges to other parameters (a wrong
// model: a missing term, another normalization), or it reaches the solution's parameters
// with a different residual (the cos θi weight missing or doubled).
#include "cg/error.h"
#include "cg/fit.h"
#include "cg/json_util.h"
#include "cg/material_presets.h"
#include "kinds/kinds.h"
#include "worker/client.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace cg::grader {

namespace fs = std::filesystem;

namespace {

// The built-in tables: known parameters, the resolution of the bundled measured tables
// (5° in θ and Δφ), 2% multiplicative noise from a fixed seed: about the noise of a
// measured table, so the fit has a residual to minimise but one clear optimum.
constexpr int kThetaCount = 19, kPhiCount = 37;
constexpr float kNoise = 0.02f;

Material fitTruth(FitModel model) {
    Material m;
    if (model == FitModel::CookTorrance) {
        m.kd = {0.08f, 0.06f, 0.04f};
        m.ks = {0.95f, 0.75f, 0.35f};
        m.roughness = 0.3f;
        // Gold's optical constants for the Fresnel term, which the fit keeps fixed.
        if (const MaterialPreset* gold = findMaterialPreset("gold")) m.eta = gold->eta, m.k = gold->k;
    } else {
        m.kd = {0.30f, 0.20f, 0.10f};
        m.ks = {0.60f, 0.55f, 0.50f};
        m.shininess = 80.0f;
    }
    return m;
}

std::uint32_t fitSeed(FitModel model) { return model == FitModel::CookTorrance ? 2026u : 2027u; }

const char* const kParameterNames[kFitParameterCount] = {"kd.r", "kd.g", "kd.b", "ks.r", "ks.g", "ks.b", ""};

std::string parameterName(FitModel model, int i) {
    if (i < 6) return kParameterNames[i];
    return model == FitModel::CookTorrance ? "m" : "s";
}

struct FitReference {
    std::vector<double> params;
    double rmsResidual = 0.0;
    int iterations = 0;
};

FitReference readFitReference(const std::string& path) {
    const nlohmann::json document = json::parseFile(path);
    const json::Node root(document, path);
    FitReference r;
    const json::Node params = root.get("params");
    if (params.size() != kFitParameterCount) params.error("expected 7 parameters");
    for (size_t i = 0; i < params.size(); ++i) r.params.push_back(params[i].number());
    r.rmsResidual = root.get("rms_residual").number(0.0, 1e6);
    r.iterations = static_cast<int>(root.number("iterations", 0.0, 0.0, 1e9));
    return r;
}

std::string number(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.5g", x);
    return text;
}

// The table of the three parameter sets, for the details.
std::string parameterTable(FitModel model, const std::vector<double>& yours, const FitReference& reference,
                           const RubricTest& test) {
    const Material truth = fitTruth(model);
    const float made[kFitParameterCount] = {truth.kd.x, truth.kd.y, truth.kd.z, truth.ks.x, truth.ks.y, truth.ks.z,
                                            model == FitModel::CookTorrance ? truth.roughness : truth.shininess};
    std::string text = "parameter   yours       solution's fit   the table was made with\n";
    for (int i = 0; i < kFitParameterCount; ++i) {
        char line[128];
        const double tolerance = test.tolerance.abs + test.tolerance.rel * std::abs(reference.params[i]);
        std::snprintf(line, sizeof line, "%-11s %-11s %-16s %s%s\n", parameterName(model, i).c_str(),
                      i < static_cast<int>(yours.size()) ? number(yours[i]).c_str() : "-",
                      number(reference.params[i]).c_str(), number(made[i]).c_str(),
                      i < static_cast<int>(yours.size()) && std::abs(yours[i] - reference.params[i]) > tolerance
                          ? "   <- off"
                          : "");
        text += line;
    }
    return text;
}

}  // namespace

MeasuredBrdf fitGradingTable(FitModel model) {
    return syntheticFitTable(model, fitTruth(model), kThetaCount, kPhiCount, kNoise, fitSeed(model));
}

FitOptions fitGradingOptions(FitModel model) {
    FitOptions options;
    options.base = fitTruth(model);  // eta and k: the Fresnel term is not fitted
    return options;
}

void gradeFit(const RubricTest& test, const GradeOptions& options, TestResult& result) {
    const FitModel model = parseFitModel(test.model);
    FitReference reference;
    try {
        reference = readFitReference(test.reference);
    } catch (const Error& e) {
        result.status = Status::Error;
        result.summary = std::string(e.what()) + " (make it with cg-grade bless --only " + test.id + ")";
        return;
    }
    WorkerRun run;
    FitAnswer answer;
    if (!runFit(test, options, run, answer, result)) {
        markNotImplemented(run.response, test, result);
        return;
    }
    result.metrics["outcome"] = answer.outcome;
    result.metrics["iterations"] = answer.iterations;
    result.metrics["evaluations"] = answer.evaluations;
    if (!answer.params.empty()) {
        result.metrics["params"] = answer.params;
        result.metrics["rms_residual"] = answer.rmsResidual;
        result.metrics["reference_rms_residual"] = reference.rmsResidual;
    }
    const std::string fitted = std::string("the fit of ") + fitModelName(model) + " to the built-in table (" +
                               std::to_string(answer.cells) + " cells, 2% noise)";

    if (answer.outcome == "not_implemented" || answer.outcome == "non_finite" || answer.outcome == "bad_input") {
        result.status = Status::Failed;
        result.summary = fitted + " stopped: " + answer.message;
        if (answer.outcome == "non_finite") {
            result.details = "the driver stops at the first NaN or Inf: guard the degenerate case (a division by "
                             "N·L N·V, or D at a roughness near 0)\n";
        }
        markNotImplemented(run.response, test, result);
        return;
    }
    result.details = parameterTable(model, answer.params, reference, test);
    result.details += "RMS residual: yours " + number(answer.rmsResidual) + " (from " +
                      number(answer.initialRmsResidual) + " at the start), the solution's " +
                      number(reference.rmsResidual) + "; " + std::to_string(answer.iterations) + " iterations, " +
                      std::to_string(answer.evaluations) + " evaluations of the residual\n";
    if (answer.outcome == "too_many_evaluations") {
        result.status = Status::Failed;
        result.summary = fitted + " did not converge: " + answer.message + " (the solution's converges in " +
                         std::to_string(reference.iterations) +
                         " iterations: is the residual smooth in the parameters, and the same at the same inputs?)";
        markNotImplemented(run.response, test, result);
        return;
    }

    int worst = -1;
    double worstExcess = 0.0;
    for (int i = 0; i < kFitParameterCount; ++i) {
        const double tolerance = test.tolerance.abs + test.tolerance.rel * std::abs(reference.params[i]);
        const double excess = std::abs(answer.params[i] - reference.params[i]) / tolerance;
        if (excess > 1.0 && excess > worstExcess) worst = i, worstExcess = excess;
    }
    const double rmsTolerance = test.tolerance.rel * reference.rmsResidual + 1e-7;
    if (worst >= 0) {
        result.status = Status::Failed;
        result.summary = fitted + " converged to other parameters: " + parameterName(model, worst) + " = " +
                         number(answer.params[worst]) + ", the solution's fit gives " +
                         number(reference.params[worst]) +
                         " (is your model the contract's: its kd/π term, the lobe's normalization, the shape "
                         "parameter in the right field of the material?)";
    } else if (std::abs(answer.rmsResidual - reference.rmsResidual) > rmsTolerance) {
        result.status = Status::Failed;
        const bool larger = answer.rmsResidual > reference.rmsResidual;
        result.summary = fitted + " reaches the solution's parameters, but the residual is " +
                         (larger ? "larger" : "smaller") + ": RMS " + number(answer.rmsResidual) + " against " +
                         number(reference.rmsResidual) +
                         (larger ? " (is each cell weighted by cos θi = l.z? without it the grazing cells count "
                                   "too much)"
                                 : " (is the weight cos θi = l.z, once: not the viewer's cos θo = v.z, not "
                                   "cos² θi? is the residual scaled?)");
    } else {
        result.status = Status::Passed;
        result.summary = fitted + ": the solution's parameters and residual, within " +
                         number(100.0 * test.tolerance.rel) + "%";
    }
    markNotImplemented(run.response, test, result);
}

BlessOutcome blessFit(const RubricTest& test, const GradeOptions& options) {
    BlessOutcome outcome;
    const FitModel model = parseFitModel(test.model);
    WorkerRun run;
    FitAnswer answer;
    TestResult failure;
    if (!runFit(test, options, run, answer, failure)) {
        outcome.detail = "the solution's fit " + failure.summary;
        return outcome;
    }
    if (answer.outcome != "converged" && answer.outcome != "precision_limit") {
        outcome.detail = "the solution's fit did not converge (" + answer.outcome + ": " + answer.message +
                         "): fix solutions/ or the driver first";
        return outcome;
    }
    const Material truth = fitTruth(model);
    nlohmann::json reference = {
        {"comment", "cg-grade bless: the solution's fit of this model to the built-in table of "
                    "grader/src/kinds/fit_test.cpp (made with the parameters below and the noise)"},
        {"model", test.model},
        {"table",
         {{"theta_count", kThetaCount},
          {"phi_count", kPhiCount},
          {"noise", kNoise},
          {"seed", fitSeed(model)},
          {"kd", {truth.kd.x, truth.kd.y, truth.kd.z}},
          {"ks", {truth.ks.x, truth.ks.y, truth.ks.z}},
          {model == FitModel::CookTorrance ? "roughness" : "shininess",
           model == FitModel::CookTorrance ? truth.roughness : truth.shininess}}},
        {"outcome", answer.outcome},
        {"message", answer.message},
        {"initial", answer.initial},
        {"params", answer.params},
        {"rms_residual", answer.rmsResidual},
        {"initial_rms_residual", answer.initialRmsResidual},
        {"iterations", answer.iterations},
        {"evaluations", answer.evaluations},
        {"cells", answer.cells},
        {"per_theta", answer.perThetaI},
    };
    outcome.what = BlessOutcome::What::New;
    if (fs::exists(test.reference)) {
        try {
            const FitReference old = readFitReference(test.reference);
            outcome.what = BlessOutcome::What::Unchanged;
            for (int i = 0; i < kFitParameterCount; ++i) {
                if (old.params[i] != answer.params[i]) {
                    outcome.what = BlessOutcome::What::Changed;
                    outcome.detail = parameterName(model, i) + ": " + number(old.params[i]) + " -> " +
                                     number(answer.params[i]);
                    break;
                }
            }
            if (outcome.what == BlessOutcome::What::Unchanged && old.rmsResidual != answer.rmsResidual) {
                outcome.what = BlessOutcome::What::Changed;
                outcome.detail = "RMS residual " + number(old.rmsResidual) + " -> " + number(answer.rmsResidual);
            }
        } catch (const Error& e) {
            outcome.what = BlessOutcome::What::Changed;
            outcome.detail = std::string("the old reference was unreadable: ") + e.what();
        }
    }
    fs::create_directories(fs::path(test.reference).parent_path());
    std::ofstream(test.reference) << reference.dump(2) << "\n";
    return outcome;
}

}  // namespace cg::grader
