// bench-measure-noise: the virtual gonioreflectometer's error against its run time. For
// rays per incident θ node in steps of 4×, the mean and the largest standard error of
// the table's cells and the seconds, on 1 and on 2 threads in one run: each 4× more
// rays should halve the error (the 1/√rays law of Monte Carlo), and the ratio of the two
// runs' seconds is what the second thread buys. The tables of both thread counts are the
// same (cg/measure.h: deterministic for a seed); the bench says so. It prints Markdown;
// it checks nothing.
//
//   bench-measure-noise            gold, m = 0.3, 19 × 19 nodes, 2.5k to 160k rays per node (about a minute)
//   bench-measure-noise --quick    10 × 10 nodes, 1k to 4k rays (CI's smoke test)
#include "cg/measure.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
    CLI::App app{"The virtual gonioreflectometer's cell standard error against rays and seconds, on 1 and 2 threads."};
    bool quick = false;
    long long first = 2500;
    int steps = 4;
    app.add_flag("--quick", quick, "a small table and few rays (seconds)");
    app.add_option("--rays", first, "the first row's rays per θ node");
    app.add_option("--steps", steps, "rows (each 4× the rays of the one before)");
    CLI11_PARSE(app, argc, argv);

    cg::measure::Sample sample;
    sample.roughness = 0.3;
    sample.eta = {0.166, 0.3455, 1.5021};  // gold, cg/material_presets
    sample.k = {3.150, 2.7306, 1.8759};
    sample.material = "gold";
    cg::measure::Settings settings;
    if (quick) {
        settings.thetaCount = settings.phiCount = 10;
        settings.fieldSize = 128;
        first = 1000;
        steps = 2;
    }
    std::printf("# cg-measure: standard error against rays (gold, m = %g, %d × %d × %d nodes, %d batches)\n\n",
                sample.roughness, settings.thetaCount, settings.thetaCount, settings.phiCount, settings.batches);
    std::printf("| rays per θ | rays | mean SE (1/sr) | × previous | max SE | × previous | mean rel. SE | s, 1 thread | "
                "s, 2 threads | speed-up | same table |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    double lastMean = 0.0, lastMax = 0.0;
    long long rays = first;
    for (int row = 0; row < steps; ++row, rays *= 4) {
        settings.raysPerTheta = rays;
        settings.threads = 1;
        const cg::measure::MeasureResult one = cg::measure::measureTable(sample, settings);
        settings.threads = 2;
        const cg::measure::MeasureResult two = cg::measure::measureTable(sample, settings);
        // Every stored node (the i > j ones are NaN, unequal to themselves).
        bool same = true;
        for (int i = 0; i < settings.thetaCount; ++i) {
            for (int j = i; j < settings.thetaCount; ++j) {
                for (int k = 0; k < settings.phiCount; ++k) same = same && one.table.value(i, j, k) == two.table.value(i, j, k);
            }
        }
        char meanRatio[16] = "", maxRatio[16] = "";
        if (row > 0) {
            std::snprintf(meanRatio, sizeof meanRatio, "%.3f", one.meanError / lastMean);
            std::snprintf(maxRatio, sizeof maxRatio, "%.3f", one.maxError / lastMax);
        }
        std::printf("| %lld | %lld | %.4g | %s | %.4g | %s | %.3f | %.2f | %.2f | %.2f | %s |\n", rays, one.rays,
                    one.meanError, meanRatio, one.maxError, maxRatio, one.meanRelativeError, one.seconds, two.seconds,
                    one.seconds / two.seconds, same ? "yes" : "NO");
        lastMean = one.meanError;
        lastMax = one.maxError;
    }
    std::printf("\n1/√4 = 0.5: each row's error over the previous row's.\n");
    return 0;
}
