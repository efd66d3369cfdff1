// The virtual gonioreflectometer (cg/measure.h): rays from each incident cell onto the
// microsurface, followed from facet to facet, binned by where they leave.
#include "cg/measure.h"

#include "cg/error.h"
#include "cg/parallel.h"
#include "random.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>

#include <glm/geometric.hpp>

namespace cg::measure {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kHalfPi = kPi / 2.0;

double clamp01(double x) { return std::min(1.0, std::max(0.0, x)); }

void checkSettings(const Sample& sample, const Settings& s) {
    if (s.thetaCount < 2 || s.thetaCount > MeasuredBrdf::kMaxThetaCount || s.phiCount < 2 ||
        s.phiCount > MeasuredBrdf::kMaxPhiCount) {
        throw Error("measure: the table needs 2 to " + std::to_string(MeasuredBrdf::kMaxThetaCount) + " θ nodes and 2 to " +
                    std::to_string(MeasuredBrdf::kMaxPhiCount) + " Δφ nodes (--theta, --phi), not " +
                    std::to_string(s.thetaCount) + " × " + std::to_string(s.phiCount));
    }
    if (s.batches < 2 || s.batches > 1024) {
        throw Error("measure: --batches must be 2 to 1024 (the standard errors come from their spread), not " +
                    std::to_string(s.batches));
    }
    if (s.raysPerTheta < s.batches) {
        throw Error("measure: --rays (" + std::to_string(s.raysPerTheta) + ") must be at least --batches (" +
                    std::to_string(s.batches) + ")");
    }
    if (s.maxBounces < 1 || s.maxBounces > 100000) {
        throw Error("measure: --max-bounces must be 1 to 100000, not " + std::to_string(s.maxBounces));
    }
    for (int c = 0; c < 3; ++c) {
        if (!(sample.eta[c] > 0.0) || !(sample.k[c] >= 0.0) || !std::isfinite(sample.eta[c]) ||
            !std::isfinite(sample.k[c])) {
            throw Error("measure: the index of refraction needs eta > 0 and k >= 0 per channel");
        }
        if (!(sample.substrate[c] >= 0.0) || sample.substrate[c] > 1.0) {
            throw Error("measure: the substrate's albedo kd must be in [0, 1] per channel");
        }
    }
    if (sample.substrate != glm::dvec3(0.0) && (sample.k != glm::dvec3(0.0) || sample.perfectMirror)) {
        throw Error("measure: a Lambertian substrate lies under a dielectric layer: give --eta without --k");
    }
}

glm::dvec3 fresnelRgb(const Sample& s, double cosTheta) {
    if (s.perfectMirror) return glm::dvec3(1.0);
    return {fresnel(cosTheta, s.eta.x, s.k.x), fresnel(cosTheta, s.eta.y, s.k.y), fresnel(cosTheta, s.eta.z, s.k.z)};
}

// What became of one ray's energy, per channel.
struct Fate {
    glm::dvec3 substrate{0.0};  // reached the Lambertian base and left diffusely (· kd)
    glm::dvec3 capped{0.0};     // still on the surface after the bounce cap
    glm::dvec3 stuck{0.0};      // crossed too many cells (nearly horizontal)
};

// Follows one ray from above the surface; calls leave(direction, energy, bounces) when it
// leaves the surface after at least one reflection.
template <typename Leave>
void trace(const HeightField& field, const Sample& sample, int maxBounces, glm::dvec3 origin, glm::dvec3 dir,
           Fate& fate, Leave&& leave) {
    glm::dvec3 energy(1.0);
    long long skip = -1;
    for (int bounce = 0; bounce < maxBounces; ++bounce) {
        const HeightField::Hit hit = field.intersect(origin, dir, skip);
        if (hit.stuck) {
            fate.stuck += energy;
            return;
        }
        if (!hit.found) {
            if (bounce > 0) leave(dir, energy, bounce);
            return;
        }
        const double cosTheta = -glm::dot(dir, hit.normal);
        const glm::dvec3 f = fresnelRgb(sample, cosTheta);
        fate.substrate += energy * (glm::dvec3(1.0) - f) * sample.substrate;
        energy *= f;
        if (energy.x <= 0.0 && energy.y <= 0.0 && energy.z <= 0.0) return;
        dir = glm::normalize(dir + 2.0 * cosTheta * hit.normal);
        origin = hit.point;
        skip = hit.facet;
    }
    // The last reflection's ray may still leave: only what would hit the surface again is lost.
    const HeightField::Hit hit = field.intersect(origin, dir, skip);
    if (!hit.found && !hit.stuck) {
        leave(dir, energy, maxBounces);
    } else {
        fate.capped += energy;
    }
}

glm::dvec3 towards(double theta, double phi) {
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

// |Δφ| in [0, π] between the azimuths of two directions' projections (0 at the pole).
double foldedDeltaPhi(double phiIn, glm::dvec3 out) {
    if (out.x * out.x + out.y * out.y < 1e-24) return 0.0;
    double d = std::atan2(out.y, out.x) - phiIn;
    d = std::fmod(d, 2.0 * kPi);
    if (d < 0.0) d += 2.0 * kPi;
    return d > kPi ? 2.0 * kPi - d : d;
}

int nearestNode(double x, double step, int count) {
    return std::min(count - 1, std::max(0, static_cast<int>(std::floor(x / step + 0.5))));
}

double seconds(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

long long batchRays(long long total, int batches, int b) {
    return total / batches + (b < total % batches ? 1 : 0);
}

glm::dvec3 sqrtV(glm::dvec3 v) { return {std::sqrt(std::max(0.0, v.x)), std::sqrt(std::max(0.0, v.y)), std::sqrt(std::max(0.0, v.z))}; }

nlohmann::json rgb(glm::dvec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); }

// The per-node work of one incident cell in one batch.
struct BatchSums {
    std::vector<glm::dvec3> out;  // energy into outgoing cell (j, k)
    glm::dvec3 total{0.0}, single{0.0};
    Fate fate;
    long long rays = 0;
};

}  // namespace

CellRange nodeCell(int index, int count, double range) {
    const double step = range / (count - 1);
    return {std::max(0.0, (index - 0.5) * step), std::min(range, (index + 0.5) * step)};
}

double cellProjectedSolidAngle(int j, int k, int thetaCount, int phiCount) {
    const CellRange theta = nodeCell(j, thetaCount, kHalfPi);
    const double phiStep = kPi / (phiCount - 1);
    const double azimuth = (k == 0 || k == phiCount - 1) ? phiStep : 2.0 * phiStep;
    return 0.5 * (std::sin(theta.hi) * std::sin(theta.hi) - std::sin(theta.lo) * std::sin(theta.lo)) * azimuth;
}

double fresnel(double cosTheta, double eta, double k) {
    if (eta == 1.0 && k == 0.0) return 0.0;  // no interface
    const double c = clamp01(cosTheta);
    if (c <= 0.0) return 1.0;
    const std::complex<double> n(eta, k);
    const std::complex<double> cosT = std::sqrt(1.0 - (1.0 - c * c) / (n * n));
    const std::complex<double> rs = (c - n * cosT) / (c + n * cosT);
    const std::complex<double> rp = (n * c - cosT) / (n * c + cosT);
    return std::min(1.0, 0.5 * (std::norm(rs) + std::norm(rp)));
}

MeasureResult measureTable(const Sample& sample, const Settings& settings) {
    checkSettings(sample, settings);
    const auto start = std::chrono::steady_clock::now();
    const int N = settings.thetaCount, P = settings.phiCount, B = settings.batches;
    const HeightField field(settings.fieldSize, sample.roughness, settings.correlationCells, settings.seed);
    const double thetaStep = kHalfPi / (N - 1), phiStep = kPi / (P - 1);

    std::vector<double> omega(static_cast<std::size_t>(N) * P);
    for (int j = 0; j < N; ++j) {
        for (int k = 0; k < P; ++k) omega[j * P + k] = cellProjectedSolidAngle(j, k, N, P);
    }

    // Every (incident node, batch) pair is a task with its own seed and its own sums.
    std::vector<BatchSums> sums(static_cast<std::size_t>(N) * B);
    ThreadPool pool(settings.threads);
    pool.run(sums.size(), [&](std::size_t task, int) {
        const int i = static_cast<int>(task / B), b = static_cast<int>(task % B);
        BatchSums& s = sums[task];
        s.out.assign(static_cast<std::size_t>(N) * P, glm::dvec3(0.0));
        s.rays = batchRays(settings.raysPerTheta, B, b);
        Rng rng(mixSeed(settings.seed, 0x1000000ull + static_cast<std::uint64_t>(i) * 4096u + static_cast<std::uint64_t>(b)));
        const CellRange cell = nodeCell(i, N, kHalfPi);
        const double s2lo = std::sin(cell.lo) * std::sin(cell.lo), s2hi = std::sin(cell.hi) * std::sin(cell.hi);
        const double n = field.size();
        for (long long r = 0; r < s.rays; ++r) {
            // θi with density ∝ cos θ sin θ over the cell: uniform in sin²θ.
            const double thetaI = std::asin(std::sqrt(s2lo + rng.uniform() * (s2hi - s2lo)));
            const double phiI = 2.0 * kPi * rng.uniform();
            const glm::dvec3 origin(n * rng.uniform(), n * rng.uniform(), field.maxHeight());
            trace(field, sample, settings.maxBounces, origin, -towards(thetaI, phiI), s.fate,
                  [&](glm::dvec3 d, glm::dvec3 e, int bounces) {
                      const double thetaO = std::acos(std::min(1.0, std::max(0.0, d.z)));
                      const int j = nearestNode(thetaO, thetaStep, N);
                      const int k = nearestNode(foldedDeltaPhi(phiI, d), phiStep, P);
                      s.out[j * P + k] += e;
                      s.total += e;
                      if (bounces == 1) s.single += e;
                  });
        }
    });

    MeasureResult result;
    result.threads = pool.size();
    const std::size_t nodes = static_cast<std::size_t>(N) * N * P;
    result.direct.assign(nodes, glm::dvec3(0.0));
    result.directError.assign(nodes, glm::dvec3(0.0));
    result.albedo.assign(N, glm::dvec3(0.0));
    result.singleAlbedo.assign(N, glm::dvec3(0.0));
    result.substrateAlbedo.assign(N, glm::dvec3(0.0));
    // One batch's estimate of the cell-averaged f from incident cell i into (j, k): its
    // direct light, plus the substrate's, which leaves as an ideal Lambertian emitter
    // (f = energy / (rays · π) in every cell).
    auto estimate = [&](int i, int b, int j, int k) {
        const BatchSums& s = sums[static_cast<std::size_t>(i) * B + b];
        const double rays = static_cast<double>(s.rays);
        return s.out[j * P + k] / (rays * omega[j * P + k]) + s.fate.substrate / (rays * kPi);
    };
    glm::dvec3 capped(0.0), stuck(0.0);
    for (int i = 0; i < N; ++i) {
        for (int b = 0; b < B; ++b) {
            const BatchSums& s = sums[static_cast<std::size_t>(i) * B + b];
            const double rays = static_cast<double>(s.rays);
            result.albedo[i] += (s.total + s.fate.substrate) / rays / static_cast<double>(B);
            result.singleAlbedo[i] += s.single / rays / static_cast<double>(B);
            result.substrateAlbedo[i] += s.fate.substrate / rays / static_cast<double>(B);
            capped += s.fate.capped;
            stuck += s.fate.stuck;
            result.rays += s.rays;
        }
        for (int j = 0; j < N; ++j) {
            for (int k = 0; k < P; ++k) {
                glm::dvec3 sum(0.0), sumSq(0.0);
                for (int b = 0; b < B; ++b) {
                    const glm::dvec3 e = estimate(i, b, j, k);
                    sum += e;
                    sumSq += e * e;
                }
                const glm::dvec3 mean = sum / static_cast<double>(B);
                const glm::dvec3 var = (sumSq - sum * mean) / static_cast<double>(B - 1);
                result.direct[(i * N + j) * P + k] = mean;
                result.directError[(i * N + j) * P + k] = sqrtV(var / static_cast<double>(B));
            }
        }
    }
    result.capLoss = (capped.x + capped.y + capped.z) / 3.0 / static_cast<double>(result.rays);
    result.stuckLoss = (stuck.x + stuck.y + stuck.z) / 3.0 / static_cast<double>(result.rays);

    // The fold through reciprocity: node (i, j, k) pools, batch by batch, the energy of
    // incident cell i into outgoing cell (j, k) and of incident cell j into (i, k) over
    // both cells' projected solid angles (the estimate with the most rays behind it,
    // better than the plain mean of the two when one cell is small, like θ = 0's cap).
    // The substrate's light is spread over every cell by its projected solid angle / π.
    // At normal incidence (i = 0) Δφ means nothing (measured.h), so the i = 0 nodes also
    // pool every Δφ cell.
    result.table = MeasuredBrdf(N, P);
    double errorSum = 0.0, relativeSum = 0.0;
    long long errorCount = 0, relativeCount = 0;
    auto energy = [&](int i, int b, int j, int k) {
        const BatchSums& s = sums[static_cast<std::size_t>(i) * B + b];
        return s.out[j * P + k] + s.fate.substrate * (omega[j * P + k] / kPi);
    };
    for (int i = 0; i < N; ++i) {
        for (int j = i; j < N; ++j) {
            for (int k = 0; k < P; ++k) {
                if (i == 0 && k > 0) {  // the same pooled value as k = 0
                    result.table.set(i, j, k, result.table.value(i, j, 0), result.table.standardError(i, j, 0));
                    continue;
                }
                const int kFirst = i == 0 ? 0 : k, kLast = i == 0 ? P - 1 : k;
                glm::dvec3 sum(0.0), sumSq(0.0);
                for (int b = 0; b < B; ++b) {
                    glm::dvec3 e(0.0);
                    double area = 0.0;
                    for (int kk = kFirst; kk <= kLast; ++kk) {
                        e += energy(i, b, j, kk);
                        area += omega[j * P + kk];
                        if (i != j) {
                            e += energy(j, b, i, kk);
                            area += omega[i * P + kk];
                        }
                    }
                    const glm::dvec3 f = e / (static_cast<double>(batchRays(settings.raysPerTheta, B, b)) * area);
                    sum += f;
                    sumSq += f * f;
                }
                const glm::dvec3 mean = sum / static_cast<double>(B);
                const glm::dvec3 se = sqrtV((sumSq - sum * mean) / static_cast<double>(B - 1) / static_cast<double>(B));
                result.table.set(i, j, k, glm::vec3(mean), glm::vec3(se));
            }
        }
    }
    for (int i = 0; i < N; ++i) {
        for (int j = i; j < N; ++j) {
            for (int k = 0; k < P; ++k) {
                const glm::dvec3 mean(result.table.value(i, j, k)), se(result.table.standardError(i, j, k));
                for (int c = 0; c < 3; ++c) {
                    errorSum += se[c];
                    ++errorCount;
                    result.maxError = std::max(result.maxError, se[c]);
                    if (mean[c] > 0.0) relativeSum += se[c] / mean[c], ++relativeCount;
                }
            }
        }
    }
    result.meanError = errorSum / static_cast<double>(std::max(1LL, errorCount));
    result.meanRelativeError = relativeSum / static_cast<double>(std::max(1LL, relativeCount));
    result.seconds = seconds(start);
    result.table.header = describe(sample, settings, result);
    return result;
}

Curve measureCurve(const Sample& sample, const Settings& settings, double thetaIDeg, double stepDeg) {
    checkSettings(sample, settings);
    if (!(thetaIDeg >= 0.0) || !(thetaIDeg < 90.0)) {
        throw Error("measure: the curve's theta_i must be in [0, 90) degrees (90° cannot be lit), not " +
                    std::to_string(thetaIDeg));
    }
    if (!(stepDeg >= 0.1) || stepDeg > 30.0) throw Error("measure: the curve's step must be 0.1 to 30 degrees");
    const auto start = std::chrono::steady_clock::now();
    const HeightField field(settings.fieldSize, sample.roughness, settings.correlationCells, settings.seed);
    const int half = static_cast<int>(std::lround(90.0 / stepDeg));
    const double step = kHalfPi / half;  // the step, adjusted so that ±90° are points
    const int B = settings.batches;
    const int points = 2 * half + 1;     // index half + n: θo = n · step, n in [−half, half]

    std::vector<double> omega(points);
    for (int p = 0; p < points; ++p) {
        const int n = std::abs(p - half);
        const double lo = std::max(0.0, (n - 0.5) * step), hi = std::min(kHalfPi, (n + 0.5) * step);
        const double band = 0.5 * (std::sin(hi) * std::sin(hi) - std::sin(lo) * std::sin(lo));
        omega[p] = n == 0 ? band * 2.0 * kPi : band * step;  // the window |Δφ − π| < step/2 spans step
    }
    const double thetaI = thetaIDeg * kPi / 180.0;
    std::vector<std::vector<glm::dvec3>> out(B, std::vector<glm::dvec3>(points, glm::dvec3(0.0)));
    std::vector<Fate> fates(B);
    ThreadPool pool(settings.threads);
    pool.run(static_cast<std::size_t>(B), [&](std::size_t task, int) {
        const int b = static_cast<int>(task);
        Rng rng(mixSeed(settings.seed, 0x2000000ull + static_cast<std::uint64_t>(b)));
        const long long rays = batchRays(settings.raysPerTheta, B, b);
        const double n = field.size();
        for (long long r = 0; r < rays; ++r) {
            const double phiI = 2.0 * kPi * rng.uniform();
            const glm::dvec3 origin(n * rng.uniform(), n * rng.uniform(), field.maxHeight());
            trace(field, sample, settings.maxBounces, origin, -towards(thetaI, phiI), fates[b],
                  [&](glm::dvec3 d, glm::dvec3 e, int) {
                      const double thetaO = std::acos(std::min(1.0, std::max(0.0, d.z)));
                      const int nO = nearestNode(thetaO, step, half + 1);
                      if (nO == 0) {
                          out[b][half] += e;
                          return;
                      }
                      const double dphi = foldedDeltaPhi(phiI, d);
                      if (dphi > kPi - step / 2.0) out[b][half + nO] += e;
                      else if (dphi < step / 2.0) out[b][half - nO] += e;
                  });
        }
    });
    Curve curve;
    curve.thetaIDeg = thetaIDeg;
    for (int p = 0; p < points; ++p) {
        glm::dvec3 sum(0.0), sumSq(0.0);
        for (int b = 0; b < B; ++b) {
            const double rays = static_cast<double>(batchRays(settings.raysPerTheta, B, b));
            const glm::dvec3 e = out[b][p] / (rays * omega[p]) + fates[b].substrate / (rays * kPi);
            sum += e;
            sumSq += e * e;
        }
        const glm::dvec3 mean = sum / static_cast<double>(B);
        curve.thetaODeg.push_back((p - half) * step * 180.0 / kPi);
        curve.value.push_back(mean);
        curve.error.push_back(sqrtV((sumSq - sum * mean) / static_cast<double>(B - 1) / static_cast<double>(B)));
    }
    curve.rays = settings.raysPerTheta;
    curve.seconds = seconds(start);
    return curve;
}

void writeCurveCsv(const Curve& curve, const std::string& path) {
    std::ofstream out(path);
    if (!out) throw Error(displayPath(path) + ": cannot write the curve (does its folder exist?)");
    out << "theta_o_deg,f_r,f_g,f_b,se_r,se_g,se_b\n";
    out.precision(9);
    for (std::size_t p = 0; p < curve.thetaODeg.size(); ++p) {
        const glm::dvec3 v = curve.value[p], e = curve.error[p];
        out << curve.thetaODeg[p] << ',' << v.x << ',' << v.y << ',' << v.z << ',' << e.x << ',' << e.y << ',' << e.z
            << '\n';
    }
    if (!out) throw Error(displayPath(path) + ": writing the curve failed (disk full?)");
}

nlohmann::json describe(const Sample& sample, const Settings& settings, const MeasureResult& result) {
    nlohmann::json albedo = nlohmann::json::array(), single = nlohmann::json::array(), diffuse = nlohmann::json::array();
    for (std::size_t i = 0; i < result.albedo.size(); ++i) {
        albedo.push_back(rgb(result.albedo[i]));
        single.push_back(rgb(result.singleAlbedo[i]));
        diffuse.push_back(rgb(result.substrateAlbedo[i]));
    }
    nlohmann::json header = {
        {"units", "1/sr"},
        {"sample",
         {{"microsurface", "periodic Gaussian random height field, two planar mirror triangles per cell"},
          {"roughness_m", sample.roughness},
          {"rms_slope_per_axis", sample.roughness / std::sqrt(2.0)},
          {"field_size", settings.fieldSize},
          {"correlation_cells", settings.correlationCells},
          {"material", sample.material},
          {"fresnel", sample.perfectMirror ? "1 (perfect mirror)" : "exact, complex index eta + i k"},
          {"eta", rgb(sample.eta)},
          {"k", rgb(sample.k)},
          {"substrate_kd", rgb(sample.substrate)},
          {"substrate_model", "the transmitted 1 - F of each facet hit times kd leaves as an ideal Lambertian emitter"}}},
        {"measurement",
         {{"tool", "cg-measure 1"},
          {"node_value", "average of f over the node's cell, weighted by cos(theta_i) cos(theta_o); "
                         "the theta = 90 deg node's cell is [90 deg - step/2, 90 deg]"},
          {"rays_per_theta", settings.raysPerTheta},
          {"rays", result.rays},
          {"batches", settings.batches},
          {"seconds", result.seconds},
          {"threads", result.threads},
          {"seed", settings.seed},
          {"max_bounces", settings.maxBounces},
          {"cap_loss", result.capLoss},
          {"stuck_loss", result.stuckLoss},
          {"mean_standard_error", result.meanError},
          {"max_standard_error", result.maxError},
          {"mean_relative_standard_error", result.meanRelativeError},
          {"albedo", albedo},
          {"single_scattering_albedo", single},
          {"substrate_albedo", diffuse}}}};
    return header;
}

}  // namespace cg::measure
