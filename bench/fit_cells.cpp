// bench-fit-cells: the Levenberg–Marquardt fit (cg/fit.h) against the number of table cells
// it uses: the RMS residual, the error of the fitted parameters (on tables of known
// parameters with noise) and the seconds, for both models; then the same on the bundled
// measured tables, whose parameters are not known, against the fit that uses every cell.
// It prints Markdown tables; it checks nothing.
//
//   bench-fit-cells            a few seconds
//   bench-fit-cells --quick    one table, two counts (CI's smoke test)
//   bench-fit-cells --impl submission
#include "bench_module.h"

#include "cg/fit.h"
#include "cg/material_presets.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

struct Row {
    int cells = 0;
    cg::FitResult fit;
    double seconds = 0.0;  // the best of the runs
};

// The fit at each count, the best time of `runs` (the fit is deterministic: only the clock varies).
std::vector<Row> sweep(const cg::MeasuredBrdf& table, cg::FitModel model, const cg::CourseApi& api,
                       const cg::FitOptions& base, const std::vector<int>& counts, int runs) {
    std::vector<Row> rows;
    for (int count : counts) {
        cg::FitOptions options = base;
        options.cells = count;
        Row row;
        row.seconds = INFINITY;
        for (int run = 0; run < runs; ++run) {
            row.fit = cg::fitBrdf(table, model, api, options);
            row.seconds = std::min(row.seconds, row.fit.seconds);
        }
        row.cells = row.fit.cellCount;
        rows.push_back(row);
    }
    return rows;
}

double relativeError(double x, double reference) { return std::abs(x - reference) / std::max(std::abs(reference), 1e-3); }

// The largest relative error of kd, of ks (over the channels) and of the shape against `truth`.
void parameterErrors(const cg::FitParameters& p, const cg::FitParameters& truth, double& kd, double& ks, double& shape) {
    kd = ks = 0.0;
    for (int c = 0; c < 3; ++c) {
        kd = std::max(kd, relativeError(p[c], truth[c]));
        ks = std::max(ks, relativeError(p[3 + c], truth[3 + c]));
    }
    shape = relativeError(p[6], truth[6]);
}

void printTable(const std::vector<Row>& rows, const cg::FitParameters& truth, const char* against) {
    std::printf("| cells | RMS residual | kd error | ks error | shape error | iterations | evaluations | ms | status |\n");
    std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
    for (const Row& r : rows) {
        double kd, ks, shape;
        parameterErrors(r.fit.params, truth, kd, ks, shape);
        std::printf("| %d | %.5f | %.2f%% | %.2f%% | %.2f%% | %d | %d | %s | %s |\n", r.cells, r.fit.rmsResidual,
                    100.0 * kd, 100.0 * ks, 100.0 * shape, r.fit.iterations, r.fit.evaluations,
                    cg::bench::milliseconds(1000.0 * r.seconds).c_str(), cg::fitOutcomeName(r.fit.outcome));
    }
    std::printf("\n(parameter errors: the largest relative error over the channels, against %s)\n\n", against);
}

// A table's own eta and k (cg-measure writes them in its header), for the Fresnel term.
cg::Material baseOf(const cg::MeasuredBrdf& table) {
    cg::Material m;
    const nlohmann::json& h = table.header;
    if (!h.is_object() || !h.contains("sample") || !h["sample"].is_object()) return m;
    const nlohmann::json& s = h["sample"];
    for (int c = 0; c < 3; ++c) {
        if (s.contains("eta") && s["eta"].is_array() && s["eta"].size() == 3 && s["eta"][c].is_number()) m.eta[c] = s["eta"][c].get<float>();
        if (s.contains("k") && s["k"].is_array() && s["k"].size() == 3 && s["k"][c].is_number()) m.k[c] = s["k"][c].get<float>();
    }
    return m;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"The BRDF fit's residual, parameter error and time against the number of table cells."};
    bool quick = false;
    std::string impl;
    std::vector<std::string> tables;
    app.add_flag("--quick", quick, "one table, two counts: a smoke test");
    app.add_option("--impl", impl, "course module whose fitResidual is used (default: solution, or submission without one)");
    app.add_option("--table", tables, "measured tables to fit (default: the .cgbrdf files in data/)");
    CLI11_PARSE(app, argc, argv);

    std::string moduleName;
    const cg::CourseModule module = cg::bench::loadModuleOrExit("bench-fit-cells", impl, moduleName);
    const cg::CourseApi& api = module.api();
    module.resetTodos();
    const std::vector<int> counts = quick ? std::vector<int>{50, 0} : std::vector<int>{25, 50, 100, 200, 500, 1000, 2000, 0};
    const int runs = quick ? 1 : 3;

    std::printf("# The fit against the number of cells\n\n");
    std::printf("Module: %s. Cells: a fixed-seed subsample of the stored nodes with θi, θo < 80° (\"all\" is "
                "the last row); each fit from the driver's own start (a coarse search of the shape, kd and ks by "
                "linear least squares); time: the best of %d runs on this machine, one thread.\n\n",
                moduleName.c_str(), runs);

    // Tables of known parameters: 19 × 37 nodes (5° steps), 2% multiplicative noise.
    cg::Material truth;
    truth.kd = {0.08f, 0.06f, 0.04f};
    truth.ks = {0.95f, 0.75f, 0.35f};
    truth.roughness = 0.3f;
    truth.shininess = 80.0f;
    if (const cg::MaterialPreset* gold = cg::findMaterialPreset("gold")) truth.eta = gold->eta, truth.k = gold->k;
    for (cg::FitModel model : {cg::FitModel::CookTorrance, cg::FitModel::BlinnPhongNormalized}) {
        if (quick && model == cg::FitModel::BlinnPhongNormalized) break;
        const cg::MeasuredBrdf table = cg::syntheticFitTable(model, truth, 19, 37, 0.02f, 5);
        cg::FitOptions options;
        options.base = truth;
        const cg::FitParameters known{truth.kd.x, truth.kd.y, truth.kd.z, truth.ks.x, truth.ks.y, truth.ks.z,
                                      model == cg::FitModel::CookTorrance ? truth.roughness : truth.shininess};
        std::printf("## %s fitted to its own table (known parameters, 2%% noise, 19 × 37 nodes)\n\n",
                    cg::fitModelName(model));
        printTable(sweep(table, model, api, options, counts, runs), known, "the parameters the table was made with");
    }

    if (tables.empty() && !quick) {
        const std::string data = cg::RuntimeConfig::load().sourceDir + "/data";
        if (std::filesystem::is_directory(data)) {
            for (const auto& entry : std::filesystem::directory_iterator(data)) {
                if (entry.path().extension() == ".cgbrdf") tables.push_back(entry.path().string());
            }
            std::sort(tables.begin(), tables.end());
        }
    }
    for (const std::string& path : tables) {
        cg::MeasuredBrdf table;
        try {
            table = cg::MeasuredBrdf::load(path);
        } catch (const cg::Error& e) {
            std::fprintf(stderr, "bench-fit-cells: %s\n", e.what());
            return 1;
        }
        cg::FitOptions options;
        options.base = baseOf(table);
        const cg::FitModel model = cg::FitModel::CookTorrance;
        std::vector<Row> rows = sweep(table, model, api, options, counts, runs);
        std::printf("## %s fitted to %s (%d × %d nodes; eta, k from its header)\n\n", cg::fitModelName(model),
                    std::filesystem::path(path).filename().string().c_str(), table.thetaCount(), table.phiCount());
        const cg::FitParameters all = rows.back().fit.params;
        std::printf("The fit on every cell: kd = (%.4f, %.4f, %.4f), ks = (%.4f, %.4f, %.4f), m = %.4f.\n\n", all[0],
                    all[1], all[2], all[3], all[4], all[5], all[6]);
        printTable(rows, all, "the fit on every cell");
    }
    for (const cg::TodoHit& todo : module.todos()) {
        std::printf("note: %s: its numbers mean nothing\n", cg::describeTodo(todo).c_str());
    }
    return 0;
}
