// Property tests of assignment 4 (the rubric's A4T1 and A4T3 property lines): what the
// look-up and the spherical harmonics must satisfy, checked without a reference.
//   tableLookup    grid_nodes   exact at every node of the built-in tables, both halves
//                  reciprocity  f(θi, θo, Δφ) = f(θo, θi, Δφ)
//                  isotropy     f(Δφ) = f(−Δφ) = f(Δφ + 2π)
//   tabulatedBrdf  reciprocity  l and v swapped;  isotropy: both turned about n, and v
//                               mirrored across the plane of n and l (Δφ → −Δφ)
//   shBasis        orthonormal  the Gram matrix of Y_lm, l <= 8, by a rule exact for it
//   shIrradiance   nonnegative  order 2 and 8 on smooth non-negative skies
//                  quadrature   against the brute-force irradiance of the same map
// The inputs are made here (the probes' built-in tables, maps and coefficient sets,
// probes/probes_a4.h), the worker evaluates the submission, the verdict is made here.
#include "kinds/property_a4.h"

#include "cg/error.h"
#include "cg/math.h"
#include "probes/probes_a4.h"
#include "worker/client.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <set>

namespace cg::grader {

namespace {

using a4::builtInTable;
using a4::kTableCount;

std::string format(const char* pattern, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
    char buffer[256];
    std::snprintf(buffer, sizeof buffer, pattern, a, b, c, d);
    return buffer;
}

struct Verdict {
    bool holds = true;
    std::string summary, details;
};

// The same pair test as assignment 2's properties: equal to 1e-6 + 1e-3 of the larger.
double pairDifference(float a, float b) {
    if (!std::isfinite(a) || !std::isfinite(b)) return INFINITY;
    return std::fabs(static_cast<double>(a) - b) / (1e-6 + 1e-3 * std::max(std::fabs(a), std::fabs(b)));
}

// Pairs (batch 0, batch k) that must agree; the first failure described.
Verdict comparePairs(const std::vector<Batch>& batches, const std::vector<std::vector<float>>& outputs,
                     const std::string& what) {
    Verdict v;
    const Probe& probe = *batches[0].probe;
    const int w = probe.outputWidth;
    size_t broken = 0, total = 0;
    for (size_t k = 1; k < batches.size(); ++k) {
        for (size_t i = 0; i < batches[0].count(); ++i) {
            ++total;
            double diff = 0.0;
            for (int c = 0; c < w; ++c) diff = std::max(diff, pairDifference(outputs[0][i * w + c], outputs[k][i * w + c]));
            if (diff <= 1.0) continue;
            if (broken++ == 0) {
                v.details = "first failing pair: " + probe.describe(batches[0].inputs.data() + i * probe.inputWidth()) +
                            "\n    gives " + formatVector(outputs[0].data() + i * w, w) + "\n    but " +
                            probe.describe(batches[k].inputs.data() + i * probe.inputWidth()) + "\n    gives " +
                            formatVector(outputs[k].data() + i * w, w) + "\n";
            }
        }
    }
    v.holds = broken == 0;
    v.summary = what + (v.holds ? " holds at all " + std::to_string(total) + " pairs"
                                : " fails at " + std::to_string(broken) + " of " + std::to_string(total) + " pairs");
    return v;
}

// Batch 0 and `variants` copies of it, input i of copy k changed by change(input, k).
void addVariants(std::vector<Batch>& batches, int variants, const std::function<void(float*, int)>& change) {
    const size_t width = static_cast<size_t>(batches[0].probe->inputWidth());
    for (int variant = 0; variant < variants; ++variant) {
        Batch b = batches[0];
        for (size_t i = 0; i < b.count(); ++i) change(b.inputs.data() + i * width, variant);
        batches.push_back(std::move(b));
    }
}

// "0" or "(0.5, 0.5, 0.5)" when every finite answer is that one value (a placeholder),
// else "".
std::string constantAnswer(const std::vector<std::vector<float>>& outputs, int width) {
    const float* first = nullptr;
    for (const std::vector<float>& out : outputs) {
        for (size_t i = 0; i + static_cast<size_t>(width) <= out.size(); i += static_cast<size_t>(width)) {
            const float* f = out.data() + i;
            if (!std::all_of(f, f + width, [](float x) { return std::isfinite(x); })) continue;
            if (!first) first = f;
            else if (!std::equal(f, f + width, first)) return "";
        }
    }
    if (!first) return "NaN or Inf";
    return std::all_of(first, first + width, [](float x) { return x == 0.0f; }) ? "0" : formatVector(first, width);
}

// Unit normals spread evenly over the sphere (a Fibonacci lattice).
std::vector<glm::vec3> sphereDirections(int count) {
    std::vector<glm::vec3> d;
    const double golden = kPi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < count; ++i) {
        const double z = 1.0 - (2.0 * i + 1.0) / count, r = std::sqrt(std::max(0.0, 1.0 - z * z));
        d.emplace_back(static_cast<float>(r * std::cos(golden * i)), static_cast<float>(r * std::sin(golden * i)),
                       static_cast<float>(z));
    }
    return d;
}

// --- the look-up --------------------------------------------------------------------

// Every node of every built-in table, the i > j half too, and its value.
void gridNodes(Batch& b, std::vector<glm::vec3>& expected) {
    for (int t = 0; t < kTableCount; ++t) {
        const MeasuredBrdf& table = builtInTable(t);
        for (int i = 0; i < table.thetaCount(); ++i) {
            for (int j = 0; j < table.thetaCount(); ++j) {
                for (int k = 0; k < table.phiCount(); ++k) {
                    b.add({{static_cast<float>(t), table.thetaAt(i), table.thetaAt(j), table.phiAt(k)},
                           "table " + std::to_string(t) + " (" + a4::tableName(t) + "), node (" + std::to_string(i) +
                               ", " + std::to_string(j) + ", " + std::to_string(k) + ")" +
                               (i > j ? ", read through reciprocity" : "")});
                    expected.push_back(table.symmetric(i, j, k));
                }
            }
        }
    }
}

// --- the SH basis's Gram matrix ----------------------------------------------------------

// The Gauss–Legendre rule of `n` points on [−1, 1] (Newton's method on P_n).
void gaussLegendre(int n, std::vector<double>& nodes, std::vector<double>& weights) {
    for (int i = 0; i < n; ++i) {
        double x = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1.0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1.0, p1 = x;
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (x * p1 - p0) / (x * x - 1.0);
            const double step = p1 / dp;
            x -= step;
            if (std::fabs(step) < 1e-15) break;
        }
        nodes.push_back(x);
        weights.push_back(2.0 / ((1.0 - x * x) * dp * dp));
    }
}

// --- brute-force irradiance -----------------------------------------------------------------

glm::dvec3 bruteForceIrradiance(const a4::OwnedMap& map, glm::dvec3 n) {
    glm::dvec3 sum(0.0);
    const double dPhi = 2.0 * kPi / map.width, dTheta = kPi / map.height;
    for (int r = 0; r < map.height; ++r) {
        const double theta = (r + 0.5) * dTheta, solidAngle = dPhi * (std::cos(r * dTheta) - std::cos((r + 1) * dTheta));
        for (int c = 0; c < map.width; ++c) {
            const double phi = (c + 0.5) * dPhi;
            const glm::dvec3 w(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
            sum += glm::dvec3(map.texels[static_cast<size_t>(r * map.width + c)]) * (solidAngle * std::max(glm::dot(n, w), 0.0));
        }
    }
    return sum;
}

ProbeInput expansionInput(int set, int order, glm::vec3 d) {
    return {{static_cast<float>(set), static_cast<float>(order), d.x, d.y, d.z}, ""};
}

int skySet(int seed) { return a4::kMapSets + 1000 * a4::kSmoothSky + seed; }

}  // namespace

bool gradePropertyA4(const RubricTest& test, const GradeOptions& options, TestResult& result) {
    static const std::set<std::string> functions = {"tableLookup", "tabulatedBrdf", "fitResidual", "shBasis",
                                                    "shProject",   "shEvaluate",    "shIrradiance"};
    if (!functions.count(test.function)) return false;
    const Probe& probe = findProbe(test.function);
    const std::string& property = test.property;
    const int w = probe.outputWidth;
    std::vector<Batch> batches;
    batches.reserve(4);  // the references newBatch hands out stay valid
    auto newBatch = [&]() -> Batch& {
        batches.emplace_back();
        batches.back().probe = &probe;
        return batches.back();
    };
    // What the verdict needs besides the outputs, filled while the inputs are made.
    std::function<Verdict(const std::vector<std::vector<float>>&)> judge;

    if (test.function == "tableLookup" && property == "grid_nodes") {
        auto expected = std::make_shared<std::vector<glm::vec3>>();
        gridNodes(newBatch(), *expected);
        judge = [&, expected](const std::vector<std::vector<float>>& out) {
            Verdict v;
            size_t broken = 0;
            for (size_t i = 0; i < expected->size(); ++i) {
                bool ok = true;
                for (int c = 0; c < 3; ++c) {
                    const double e = (*expected)[i][c], f = out[0][i * 3 + static_cast<size_t>(c)];
                    // The node's own angle is a float: its coordinate is off the node by up
                    // to 4e-6 nodes, times the step to the next node (at most 5 here).
                    ok = ok && std::isfinite(f) && std::fabs(f - e) <= 2e-5 + 1e-4 * std::fabs(e);
                }
                if (ok) continue;
                if (broken++ < 5) {
                    v.details += batches[0].labels[i] + ": expected " + formatVector(&(*expected)[i].x, 3) + ", got " +
                                 formatVector(out[0].data() + i * 3, 3) + "\n";
                }
            }
            v.holds = broken == 0;
            v.summary = v.holds ? "exact at all " + std::to_string(expected->size()) +
                                      " nodes of the 4 built-in tables (θ = 90°, Δφ = π and the i > j half included)"
                                : "not the node's value at " + std::to_string(broken) + " of " +
                                      std::to_string(expected->size()) + " nodes";
            if (!v.holds) v.details += "at a node the trilinear weights are 1 there and 0 elsewhere: the cell index "
                                       "or the coordinate's scale (N - 1 cells for N nodes) is off\n";
            return v;
        };
    } else if (test.function == "tableLookup" && (property == "reciprocity" || property == "isotropy")) {
        Rng rng(test.seed);
        Batch& a = newBatch();
        for (const ProbeInput& in : probe.random(rng, test.count > 0 ? test.count : 500)) a.add(in);
        const bool reciprocity = property == "reciprocity";
        addVariants(batches, reciprocity ? 1 : 2, [reciprocity](float* in, int variant) {
            if (reciprocity) std::swap(in[1], in[2]);
            else in[3] = variant == 0 ? -in[3] : in[3] + 2.0f * kPiF;
        });
        judge = [&, reciprocity](const std::vector<std::vector<float>>& out) {
            return comparePairs(batches, out, reciprocity ? "reciprocity f(θi, θo, Δφ) = f(θo, θi, Δφ)"
                                                          : "isotropy f(Δφ) = f(−Δφ) = f(Δφ + 2π)");
        };
    } else if (test.function == "tabulatedBrdf" && (property == "reciprocity" || property == "isotropy")) {
        Rng rng(test.seed), turns(test.seed + 1);
        Batch& a = newBatch();
        const int count = test.count > 0 ? test.count : 500;
        for (const ProbeInput& in : probe.random(rng, 2 * count)) {
            const glm::vec3 n = vec(in.values.data() + 1), l = vec(in.values.data() + 4), v = vec(in.values.data() + 7);
            if (glm::dot(n, l) > 0.01f && glm::dot(n, v) > 0.01f && glm::length(glm::cross(n, l)) > 0.05f) a.add(in);
            if (static_cast<int>(a.count()) == count) break;
        }
        const bool reciprocity = property == "reciprocity";
        addVariants(batches, reciprocity ? 1 : 2, [reciprocity, &turns](float* in, int variant) {
            const glm::vec3 n = vec(in + 1);
            glm::vec3 l = vec(in + 4), v = vec(in + 7);
            if (reciprocity) {
                std::swap(l, v);
            } else if (variant == 0) {
                // Both turned about n by one angle (Rodrigues).
                const float angle = 2.0f * kPiF * turns.uniform();
                auto turn = [&](glm::vec3 x) {
                    return x * std::cos(angle) + glm::cross(n, x) * std::sin(angle) +
                           n * glm::dot(n, x) * (1.0f - std::cos(angle));
                };
                l = turn(l);
                v = turn(v);
            } else {
                // v mirrored across the plane of n and l: Δφ becomes −Δφ.
                const glm::vec3 p = glm::normalize(glm::cross(n, l));
                v = v - 2.0f * glm::dot(v, p) * p;
            }
            put(in + 4, l);
            put(in + 7, v);
        });
        judge = [&, reciprocity](const std::vector<std::vector<float>>& out) {
            return comparePairs(batches, out, reciprocity ? "reciprocity f(l, v) = f(v, l)"
                                                          : "isotropy (f unchanged when l and v turn about n, or "
                                                            "when v is mirrored across the plane of n and l)");
        };
    } else if (test.function == "shBasis" && property == "orthonormal") {
        // ∫ Y_p Y_q dω by Gauss–Legendre in z (10 points) times 18 equal steps in φ. The
        // rule is exact here: a product's φ-part has frequencies below 18 and, where that
        // integral is not 0, its z-part is a polynomial of degree <= 16 (Gauss–Legendre of
        // 10 points is exact to degree 19); so what is left is rounding (about 1e-6 for the
        // solution's float basis).
        std::vector<double> z, zw;
        gaussLegendre(10, z, zw);
        constexpr int kPhi = 18;
        auto weights = std::make_shared<std::vector<double>>();
        Batch& b = newBatch();
        for (int l = 0; l <= kShMaxOrder; ++l) {
            for (int m = -l; m <= l; ++m) {
                for (size_t a = 0; a < z.size(); ++a) {
                    const double r = std::sqrt(std::max(0.0, 1.0 - z[a] * z[a]));
                    for (int p = 0; p < kPhi; ++p) {
                        const double phi = 2.0 * kPi * (p + 0.5) / kPhi;
                        b.add({{static_cast<float>(l), static_cast<float>(m), static_cast<float>(r * std::cos(phi)),
                                static_cast<float>(r * std::sin(phi)), static_cast<float>(z[a])},
                               ""});
                        if (l == 0) weights->push_back(zw[a] * 2.0 * kPi / kPhi);
                    }
                }
            }
        }
        judge = [weights](const std::vector<std::vector<float>>& out) {
            Verdict v;
            const size_t points = weights->size(), n = static_cast<size_t>(shCoefficientCount(kShMaxOrder));
            double worst = 0.0;
            size_t broken = 0;
            auto name = [](size_t index) {
                const int l = static_cast<int>(std::sqrt(static_cast<double>(index)));
                return "Y_" + std::to_string(l) + "," + std::to_string(static_cast<int>(index) - l * (l + 1));
            };
            for (size_t p = 0; p < n; ++p) {
                for (size_t q = p; q < n; ++q) {
                    double g = 0.0;
                    for (size_t k = 0; k < points; ++k) {
                        g += (*weights)[k] * static_cast<double>(out[0][p * points + k]) * out[0][q * points + k];
                    }
                    const double error = std::fabs(g - (p == q ? 1.0 : 0.0));
                    worst = std::isfinite(error) ? std::max(worst, error) : INFINITY;
                    if (!(error <= 1e-4)) {
                        if (broken++ < 6) {
                            v.details += "∫ " + name(p) + " " + name(q) + " dω = " + format("%.6f", g) + " (should be " +
                                         (p == q ? "1" : "0") + ")\n";
                        }
                    }
                }
            }
            v.holds = broken == 0;
            v.summary = v.holds ? "orthonormal: the 81 x 81 Gram matrix of Y_lm (l <= 8) is the identity to " +
                                      format("%.1e", worst) + " (allowed 1e-4; the rule is exact, so that is rounding)"
                                : "not orthonormal: " + std::to_string(broken) + " of 3321 entries of the Gram matrix "
                                                                                  "are off by more than 1e-4";
            if (!v.holds) v.details += "a diagonal entry off is a normalization constant (K_lm, the √2 of m != 0); an "
                                       "off-diagonal one two functions that are not the real basis\n";
            return v;
        };
    } else if (test.function == "shIrradiance" && (property == "nonnegative" || property == "quadrature")) {
        // Smooth non-negative skies (probes_a4.h, kSmoothSky), at orders 2 and 8, at normals
        // all over the sphere.
        const int skies = test.count > 0 ? test.count : 10;
        const std::vector<glm::vec3> normals = sphereDirections(128);
        Batch& b = newBatch();
        for (int order : {2, 8}) {
            for (int s = 0; s < skies; ++s) {
                for (glm::vec3 n : normals) b.add(expansionInput(skySet(s), order, n));
            }
        }
        // Not judged, for the report: a point light (one bright texel), where the truncated
        // series rings below zero.
        Batch& point = newBatch();
        for (int order : {2, 8}) {
            for (glm::vec3 n : normals) point.add(expansionInput(a4::kMapSets + 1000 * a4::kPoleTexel + 1, order, n));
        }
        const bool quadrature = property == "quadrature";
        judge = [skies, normals, quadrature](const std::vector<std::vector<float>>& out) {
            Verdict v;
            const size_t perSky = normals.size();
            std::string table;
            for (int o = 0; o < 2; ++o) {
                const int order = o == 0 ? 2 : 8;
                double worstMean = 0.0, worstMax = 0.0, lowest = INFINITY;
                for (int s = 0; s < skies; ++s) {
                    const a4::OwnedMap map = a4::builtInMap(a4::kSmoothSky, s);
                    double sumError = 0.0, sumE = 0.0, maxError = 0.0, peak = 0.0, low = INFINITY;  // low: of f
                    for (size_t k = 0; k < perSky; ++k) {
                        const size_t i = (static_cast<size_t>(o * skies + s) * perSky + k) * 3;
                        const glm::dvec3 e = bruteForceIrradiance(map, glm::dvec3(normals[k]));
                        for (int c = 0; c < 3; ++c) {
                            const double f = out[0][i + static_cast<size_t>(c)];
                            const double err = std::isfinite(f) ? std::fabs(f - e[c]) : INFINITY;
                            sumError += err;
                            sumE += e[c];
                            maxError = std::max(maxError, err);
                            peak = std::max(peak, e[c]);
                            low = std::isfinite(f) ? std::min(low, f) : -INFINITY;
                        }
                    }
                    worstMean = std::max(worstMean, sumError / sumE);
                    worstMax = std::max(worstMax, maxError / peak);
                    lowest = std::min(lowest, low / peak);
                }
                // Bounds from the staff's measurement on these skies (the solution's figures,
                // printed by this test): order 2 within 0.51% of the mean irradiance on average
                // and 0.92% of the peak at worst, order 8 within 0.04% and 0.24%; allowed
                // about twice that. Ramamoorthi and Hanrahan's bound for order 2 on typical
                // environments is 1% on average, 3% at worst.
                const double meanBound = order == 2 ? 0.01 : 0.001, maxBound = order == 2 ? 0.02 : 0.005;
                if (quadrature) {
                    const bool ok = worstMean <= meanBound && worstMax <= maxBound;
                    v.holds = v.holds && ok;
                    table += format("order %g: mean error %.4f of the mean irradiance (allowed %.3f), ", order, worstMean,
                                    meanBound) +
                             format("largest %.4f of the peak (allowed %.3f)", worstMax, maxBound) +
                             (ok ? "" : "   too far") + "\n";
                } else {
                    const bool ok = lowest >= -1e-4;
                    v.holds = v.holds && ok;
                    table += format("order %g: lowest irradiance %.5f of the peak", order, lowest) + (ok ? "" : "   < 0") +
                             "\n";
                }
            }
            // The point light, reported.
            for (int o = 0; o < 2; ++o) {
                double peak = 0.0, low = INFINITY;
                for (size_t k = 0; k < perSky; ++k) {
                    const float f = out[1][(static_cast<size_t>(o) * perSky + k) * 3];
                    peak = std::max(peak, static_cast<double>(f));
                    low = std::min(low, static_cast<double>(f));
                }
                table += format("(not judged) one bright texel at the pole, order %g: lowest %.4f of the peak\n",
                                o == 0 ? 2 : 8, peak > 0 ? low / peak : 0.0);
            }
            v.summary = quadrature ? (v.holds ? "within Ramamoorthi and Hanrahan's error of the brute-force irradiance on "
                                              : "too far from the brute-force irradiance on some of ") +
                                         std::to_string(skies) + " smooth skies"
                                   : (v.holds ? "non-negative on " : "negative on some of ") + std::to_string(skies) +
                                         " smooth non-negative skies at orders 2 and 8";
            v.details = table + (quadrature ? "" : "a point light rings below zero at order 2 (about -3% of the peak: "
                                                   "the truncated clamped cosine), which is why only smooth skies are "
                                                   "judged\n");
            return v;
        };
    } else {
        throw Error(test.id + ": unknown property \"" + property + "\" for " + test.function +
                    " (assignment 4 knows: tableLookup grid_nodes, reciprocity, isotropy; tabulatedBrdf reciprocity, "
                    "isotropy; shBasis orthonormal; shIrradiance nonnegative, quadrature)");
    }

    WorkerRun worker;
    if (!evaluate(batches, test.language, test, options, worker, result)) {
        markNotImplemented(worker.response, test, result);
        return true;
    }
    const Verdict verdict = judge(worker.outputs);
    result.metrics["property"] = property;
    result.metrics["holds"] = verdict.holds;
    result.status = verdict.holds ? Status::Passed : Status::Failed;
    result.summary = verdict.summary;
    result.details = verdict.details;
    const std::string constant = constantAnswer(worker.outputs, w);
    if (!constant.empty()) {
        // A placeholder that gives one value everywhere is reciprocal and isotropic for free.
        result.metrics.erase("holds");
        result.metrics["trivial"] = constant;
        result.status = Status::Failed;
        result.summary = test.function + " returns " + constant +
                         " at every input tried: no property can be judged; implement the function first";
        result.details = "what the check found: " + verdict.summary + "\n" + verdict.details;
    }
    markNotImplemented(worker.response, test, result, true);
    return true;
}

}  // namespace cg::grader
