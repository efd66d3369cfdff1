// cg-measure: the virtual gonioreflectometer (cg/measure.h). It traces rays against an
// explicit random microsurface and writes the measured BRDF table (.cgbrdf,
// data/README.md) or the plane-of-incidence curve (CSV), and prints its own error
// against run time.
//
//   cg-measure --material gold --roughness 0.3 -o data/rough_gold.cgbrdf
//   cg-measure --eta 1.5 --substrate 0.6,0.1,0.1 --roughness 0.15 -o plastic.cgbrdf
//   cg-measure --material gold --roughness 0.3 --curve theta_i=30 -o curve.csv
#include "cg/error.h"
#include "cg/material_presets.h"
#include "cg/measure.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>

namespace {

// One value for all three channels, or three.
glm::dvec3 channels(const std::vector<double>& v, const char* option) {
    if (v.size() == 1) return glm::dvec3(v[0]);
    if (v.size() == 3) return {v[0], v[1], v[2]};
    throw cg::Error(std::string(option) + " takes one number or three (r,g,b), e.g. " + option + " 0.6,0.1,0.1");
}

std::string presetNames() {
    std::string names = "white";
    for (const cg::MaterialPreset& p : cg::materialPresets()) names += std::string(", ") + p.name;
    return names;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"The virtual gonioreflectometer: measures the BRDF of a random microsurface of mirror facets "
                 "(cg/measure.h) and writes a .cgbrdf table (data/README.md) or a plane-of-incidence curve."};
    cg::measure::Sample sample;
    cg::measure::Settings settings;
    std::string material, output, curveSpec, name;
    std::vector<double> eta, k, substrate;
    double curveStep = 2.0;
    app.add_option("--roughness", sample.roughness, "Beckmann's m: the microsurface's RMS slope (per axis m/√2)")
        ->check(CLI::Range(1e-4, 4.0));
    app.add_option("--material", material, "the facets' index from a preset: " + presetNames() + " (white: F = 1)");
    app.add_option("--eta", eta, "the facets' index of refraction, one value or r,g,b")->delimiter(',');
    app.add_option("--k", k, "the facets' extinction, one value or r,g,b (0: a dielectric)")->delimiter(',');
    app.add_option("--substrate", substrate, "albedo kd of a Lambertian base under the dielectric facets, one value or r,g,b")
        ->delimiter(',');
    app.add_option("--seed", settings.seed, "the height field's and the rays' seed");
    app.add_option("--theta", settings.thetaCount, "table: θ nodes N (0 to 90°, both ends)");
    app.add_option("--phi", settings.phiCount, "table: Δφ nodes P (0 to 180°, both ends)");
    app.add_option("--rays", settings.raysPerTheta, "rays per incident θ node (per curve)");
    app.add_option("--batches", settings.batches, "independent batches per θ node, for the standard errors");
    app.add_option("--threads", settings.threads, "threads (0: all cores)");
    app.add_option("--max-bounces", settings.maxBounces, "reflections before a ray is given up (its energy is reported)");
    app.add_option("--field-size", settings.fieldSize, "the height field's cells per side (periodic)");
    app.add_option("--correlation", settings.correlationCells, "the height field's correlation length, in cells");
    app.add_option("--curve", curveSpec, "measure the plane-of-incidence curve instead: theta_i=DEGREES");
    app.add_option("--curve-step", curveStep, "the curve's θo step, degrees");
    app.add_option("--name", name, "the table's name in its header (default: the output file's name)");
    app.add_option("-o,--output", output, "the .cgbrdf table (or, with --curve, the CSV) to write")->required();
    CLI11_PARSE(app, argc, argv);

    try {
        if (!material.empty()) {
            if (material == "white") {
                sample.perfectMirror = true;
            } else if (const cg::MaterialPreset* p = cg::findMaterialPreset(material)) {
                sample.eta = glm::dvec3(p->eta);
                sample.k = glm::dvec3(p->k);
            } else {
                throw cg::Error("--material " + material + ": no such preset (there are " + presetNames() + ")");
            }
            sample.material = material;
        }
        if (!eta.empty()) sample.eta = channels(eta, "--eta");
        if (!k.empty()) sample.k = channels(k, "--k");
        if (!substrate.empty()) sample.substrate = channels(substrate, "--substrate");
        if (material.empty()) {
            char text[96];
            std::snprintf(text, sizeof text, "eta %g,%g,%g k %g,%g,%g", sample.eta.x, sample.eta.y, sample.eta.z,
                          sample.k.x, sample.k.y, sample.k.z);
            sample.material = text;
        }

        if (!curveSpec.empty()) {
            if (curveSpec.rfind("theta_i=", 0) != 0) {
                throw cg::Error("--curve " + curveSpec + ": write it as theta_i=DEGREES, e.g. --curve theta_i=30");
            }
            double thetaI = 0.0;
            try {
                std::size_t used = 0;
                thetaI = std::stod(curveSpec.substr(8), &used);
                if (used != curveSpec.size() - 8) throw std::invalid_argument("trailing");
            } catch (const std::exception&) {
                throw cg::Error("--curve " + curveSpec + ": theta_i must be a number of degrees, e.g. theta_i=30");
            }
            const cg::measure::Curve curve = cg::measure::measureCurve(sample, settings, thetaI, curveStep);
            cg::measure::writeCurveCsv(curve, output);
            double meanError = 0.0;
            for (const glm::dvec3& e : curve.error) meanError += (e.x + e.y + e.z) / 3.0;
            meanError /= static_cast<double>(curve.error.size());
            std::printf("%s: plane-of-incidence curve at theta_i = %g°, %zu points; mean standard error %.3g 1/sr; "
                        "%lld rays in %.2f s (%.3g rays/s)\n",
                        output.c_str(), thetaI, curve.value.size(), meanError, curve.rays, curve.seconds,
                        static_cast<double>(curve.rays) / curve.seconds);
            return 0;
        }

        cg::measure::MeasureResult result = cg::measure::measureTable(sample, settings);
        std::string shown = name;
        if (shown.empty()) {
            shown = output.substr(output.find_last_of('/') + 1);
            shown = shown.substr(0, shown.find('.'));
        }
        result.table.header["name"] = shown;
        result.table.save(output);
        std::printf("%s: %d × %d × %d nodes, m = %g, %s%s\n", output.c_str(), settings.thetaCount,
                    settings.thetaCount, settings.phiCount, sample.roughness, sample.material.c_str(),
                    sample.substrate != glm::dvec3(0.0) ? " over a Lambertian substrate" : "");
        std::printf("standard error of the cells: mean %.3g, max %.3g 1/sr (mean relative %.3g)\n", result.meanError,
                    result.maxError, result.meanRelativeError);
        std::printf("%lld rays in %.2f s: %.3g rays/s on %d threads; bounce cap %d lost %.2g of the energy "
                    "(grazing rays %.2g)\n",
                    result.rays, result.seconds, static_cast<double>(result.rays) / result.seconds, result.threads,
                    settings.maxBounces, result.capLoss, result.stuckLoss);
    } catch (const cg::Error& e) {
        std::fprintf(stderr, "cg-measure: %s\n", e.what());
        return 1;
    }
    return 0;
}
