// cg-fit: fits Blinn-Phong (normalized) or Cook-Torrance to a measured BRDF table with the
// framework's Levenberg–Marquardt driver and an implementation's fitResidual (A4T2).
//
//   cg-fit data/rough_gold.cgbrdf --model cook-torrance --impl solution
//   cg-fit table.cgbrdf --model blinn-phong --impl stubs                  (prints the TODO)
//   cg-fit table.cgbrdf --model cook-torrance --max-theta 70 --cells 500 --preset gold
//   cg-fit --synthetic cook-torrance --model cook-torrance                 (a table of known parameters)
#include "cg/course.h"
#include "cg/error.h"
#include "cg/fit.h"
#include "cg/material_presets.h"
#include "cg/runtime_config.h"

#include <CLI/CLI.hpp>
#include <cstdio>

namespace {

void printParameters(const char* label, cg::FitModel model, const cg::FitParameters& p) {
    std::printf("%-9s kd = (%.4f, %.4f, %.4f)  ks = (%.4f, %.4f, %.4f)  %s = %.5g\n", label, p[0], p[1], p[2], p[3],
                p[4], p[5], model == cg::FitModel::CookTorrance ? "m" : "s", p[6]);
}

// An RGB triple of the table's header, if it has one there.
bool readVec3(const nlohmann::json& object, const char* key, glm::vec3& out) {
    if (!object.is_object() || !object.contains(key) || !object[key].is_array() || object[key].size() != 3) return false;
    for (int c = 0; c < 3; ++c) {
        if (!object[key][c].is_number()) return false;
        out[c] = object[key][c].get<float>();
    }
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Fits a reflection model to a measured BRDF table (.cgbrdf) by Levenberg-Marquardt, "
                 "with an implementation's fitResidual (assignment 4, A4T2)."};
    std::string tablePath, modelName = "cook-torrance", impl = "submission", preset, synthetic;
    float maxTheta = 80.0f, noise = 0.02f;
    int cells = 0;
    app.add_option("table", tablePath, "the table (.cgbrdf, data/README.md)");
    app.add_option("--model", modelName, "the model to fit: cook-torrance or blinn-phong")
        ->check(CLI::IsMember({"cook-torrance", "blinn-phong"}));
    app.add_option("--impl", impl,
                   "whose fitResidual: submission (the one this build was configured with), solution, stubs, "
                   "or a module's folder made by cg-build-submission");
    app.add_option("--max-theta", maxTheta, "use only the cells with θi and θo below this many degrees")
        ->check(CLI::Range(1.0f, 90.0f));
    app.add_option("--cells", cells, "use this many cells (a fixed subsample); 0: all under --max-theta")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--preset", preset,
                   "Cook-Torrance: the Fresnel term's material (eta, k), e.g. gold; default: the eta and k of "
                   "the table's header (cg-measure writes them), else eta = 1.5, k = 0");
    app.add_option("--synthetic", synthetic,
                   "instead of a file, fit a table made from this model (cook-torrance or blinn-phong) with "
                   "known parameters and --noise")
        ->check(CLI::IsMember({"cook-torrance", "blinn-phong"}));
    app.add_option("--noise", noise, "--synthetic: relative noise per node (standard deviation)")
        ->check(CLI::Range(0.0f, 1.0f));
    CLI11_PARSE(app, argc, argv);
    if (tablePath.empty() == synthetic.empty()) {
        std::fprintf(stderr, "cg-fit: give a table file or --synthetic MODEL (one of the two); see --help\n");
        return 2;
    }

    try {
        const cg::FitModel model = cg::parseFitModel(modelName);
        cg::FitOptions options;
        options.maxThetaDegrees = maxTheta;
        options.cells = cells;
        cg::MeasuredBrdf table;
        cg::Material truth;
        if (!synthetic.empty()) {
            truth.kd = {0.12f, 0.10f, 0.08f};
            truth.ks = {0.9f, 0.7f, 0.4f};
            truth.roughness = 0.25f;
            truth.shininess = 60.0f;
            if (const cg::MaterialPreset* gold = cg::findMaterialPreset("gold")) truth.eta = gold->eta, truth.k = gold->k;
            table = cg::syntheticFitTable(cg::parseFitModel(synthetic), truth, 19, 37, noise, 7);
            options.base = truth;
        } else {
            table = cg::MeasuredBrdf::load(tablePath);
        }
        std::string presetName = preset;
        // A table from cg-measure names the facets' optical constants (data/README.md, "The header").
        if (presetName.empty() && synthetic.empty()) {
            const nlohmann::json sample = table.header.is_object() && table.header.contains("sample")
                                              ? table.header["sample"]
                                              : nlohmann::json::object();
            if (readVec3(sample, "eta", options.base.eta) && readVec3(sample, "k", options.base.k)) {
                const bool named = sample.contains("material") && sample["material"].is_string();
                presetName = (named ? sample["material"].get<std::string>() : std::string("eta and k")) +
                             " (from the table's header)";
            }
        } else if (!presetName.empty()) {
            const cg::MaterialPreset* p = cg::findMaterialPreset(presetName);
            if (p == nullptr) {
                std::string names;
                for (const cg::MaterialPreset& q : cg::materialPresets()) names += std::string(names.empty() ? "" : ", ") + q.name;
                throw cg::Error("--preset " + presetName + ": no such material preset; the presets are " + names);
            }
            options.base.eta = p->eta;
            options.base.k = p->k;
        }

        const cg::RuntimeConfig config = cg::RuntimeConfig::load();
        const cg::CourseModule course = cg::CourseModule::load(config.module(impl).library);
        course.resetTodos();
        const cg::FitResult fit = cg::fitBrdf(table, model, course.api(), options);

        std::printf("%s: %s fitted with %s's fitResidual on %d cells (θ < %g°), %dx%d table\n",
                    synthetic.empty() ? tablePath.c_str() : ("synthetic " + synthetic).c_str(), modelName.c_str(),
                    impl.c_str(), fit.cellCount, static_cast<double>(maxTheta), table.thetaCount(), table.phiCount());
        if (!presetName.empty()) std::printf("Fresnel:  %s (eta and k fixed, not fitted)\n", presetName.c_str());
        std::printf("status:   %s\n", fit.status.c_str());
        if (!synthetic.empty()) {
            cg::FitParameters t{truth.kd.x, truth.kd.y, truth.kd.z, truth.ks.x, truth.ks.y, truth.ks.z,
                                model == cg::FitModel::CookTorrance ? truth.roughness : truth.shininess};
            printParameters("truth:", model, t);
        }
        if (fit.outcome != cg::FitOutcome::NotImplemented && fit.outcome != cg::FitOutcome::NonFinite &&
            fit.outcome != cg::FitOutcome::BadInput) {
            printParameters("start:", model, fit.initial);
            printParameters("fitted:", model, fit.params);
            std::printf("residual: RMS %.4g (start %.4g), %d iterations, %d evaluations, %.3f s\n", fit.rmsResidual,
                        fit.initialRmsResidual, fit.iterations, fit.evaluations, fit.seconds);
            std::printf("\n| θi | cells | RMS relative error | max relative error |\n|---:|---:|---:|---:|\n");
            for (const cg::FitThetaSummary& row : fit.perThetaI) {
                std::printf("| %.1f° | %d | %.2f%% | %.2f%% |\n", static_cast<double>(row.thetaIDegrees), row.cells,
                            100.0 * row.rmsRelativeError, 100.0 * row.maxRelativeError);
            }
        }
        for (const cg::TodoHit& todo : course.todos()) std::printf("note: %s\n", cg::describeTodo(todo).c_str());
        return fit.converged() ? 0 : 1;
    } catch (const cg::Error& e) {
        std::fprintf(stderr, "cg-fit: %s\n", e.what());
        return 1;
    }
}
