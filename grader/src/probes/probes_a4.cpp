// Probes of assignment 4's look-up (assignments/include/cg/measured.h): the built-in
// tables the inputs name by number, the staff's look-up in double with the switches of its
// suspects, tableLookup and tabulatedBrdf (A4T1), and the list of assignment 4's probes
// (fitResidual stands in probes_a4_fit.cpp, the SH ones in probes_a4_sh.cpp).
//
// Tolerances (grader/rubric.json): the look-up's answer moves with its coordinates in node
// units, which float rounding of θ · (N − 1)/(π/2) and of the Δφ fold moves by about 2e-6
// nodes, times the change between neighbouring nodes (at most 5, the delta-like table's
// bright node); the random directions of tabulatedBrdf keep away (θ >= 0.01) from normal
// incidence, where a float acos(N·L) loses half its digits (L = V = N at a tilted normal,
// N·L = 1 - 6e-8, is θ = 3.5e-4 there, 0 in double: not a case a test can judge), and
// the extreme cases put L = N only where N·L is exactly 1.
#include "probes/probes_a4.h"

#include "probes/probes_a2.h"

#include <cmath>
#include <mutex>

namespace cg::grader {
namespace a4 {

namespace {

constexpr double kHalfPiD = 0.5 * kPi;

glm::vec3 smoothTable(float ti, float to, float dp) {
    // Values that differ at every node, not symmetric in θi and θo, different per channel.
    const float base = 0.2f + 0.3f * ti + 0.5f * to * to + 0.1f * ti * to * std::cos(dp) + 0.05f * std::sin(1.5f * dp);
    return glm::vec3(base, 0.8f * base + 0.1f * to, 0.5f * base + 0.2f * ti * ti * dp / kPiF);
}

glm::vec3 minimalTable(float ti, float to, float dp) {
    return glm::vec3(1.0f + ti + 2.0f * to + 0.5f * dp / kPiF, 0.5f + to, 0.25f + 0.1f * ti + 0.3f * dp / kPiF);
}

// One bright node, at (3, 5, 6) of 9 × 9.
glm::vec3 deltaTable(float ti, float to, float dp) {
    const auto node = [](float angle, float step) { return static_cast<int>(std::lround(angle / step)); };
    const float thetaStep = kPiF / 16.0f, phiStep = kPiF / 8.0f;
    const bool bright = node(ti, thetaStep) == 3 && node(to, thetaStep) == 5 && node(dp, phiStep) == 6;
    return bright ? glm::vec3(5.0f, 3.0f, 2.0f) : glm::vec3(0.05f);
}

// A glossy lobe about the mirror direction (Δφ = π, θo = θi), on a diffuse floor.
glm::vec3 glossyTable(float ti, float to, float dp) {
    const float cosMirror = std::cos(ti) * std::cos(to) - std::sin(ti) * std::sin(to) * std::cos(dp);
    const float lobe = std::exp(-(1.0f - cosMirror) / 0.05f) * (1.0f + 0.3f * ti);
    return glm::vec3(0.1f + lobe, 0.08f + 0.8f * lobe, 0.05f + 0.5f * lobe);
}

// Where the coordinate x (in nodes) falls: the lower node and the fraction.
struct Cell {
    int lower;
    double fraction;
};

Cell cellOf(double x, int count, const LookupMistakes& mistakes) {
    x = std::min(std::max(x, 0.0), static_cast<double>(count - 1));
    if (mistakes.nearest) {
        const int node = static_cast<int>(std::lround(x));
        const int lower = std::min(node, count - 2);
        return {lower, static_cast<double>(node - lower)};
    }
    const int floor = static_cast<int>(std::floor(x));
    // The off-by-one reads the next cell with this cell's fraction.
    if (mistakes.lowerPlusOne) return {std::min(floor + 1, count - 2), x - floor};
    const int lower = mistakes.pastTheEnd ? floor : std::min(floor, count - 2);
    return {lower, x - lower};
}

double foldedAzimuth(double deltaPhi, const LookupMistakes& mistakes) {
    double d = std::fabs(deltaPhi);
    if (mistakes.noWrap) return d;
    d = std::fmod(d, 2.0 * kPi);
    if (!mistakes.wrapNoMirror && d > kPi) d = 2.0 * kPi - d;
    return d;
}

}  // namespace

const MeasuredBrdf& builtInTable(int number) {
    static const std::array<MeasuredBrdf, kTableCount> tables = {
        MeasuredBrdf::fromFunction(7, 9, smoothTable), MeasuredBrdf::fromFunction(2, 2, minimalTable),
        MeasuredBrdf::fromFunction(9, 9, deltaTable), MeasuredBrdf::fromFunction(19, 19, glossyTable)};
    return tables[static_cast<size_t>(number >= 0 && number < kTableCount ? number : 0)];
}

const char* tableName(int number) {
    static const char* names[kTableCount] = {"smooth, 7 x 9", "minimal, 2 x 2", "delta-like, 9 x 9",
                                             "glossy, 19 x 19"};
    return names[number >= 0 && number < kTableCount ? number : 0];
}

glm::dvec3 referenceLookup(const BrdfTable& table, double thetaI, double thetaO, double deltaPhi,
                           const LookupMistakes& mistakes) {
    const double thetaNodes = mistakes.scaleByCount ? table.thetaCount : table.thetaCount - 1;
    const double phiNodes = mistakes.scaleByCount ? table.phiCount : table.phiCount - 1;
    const Cell cells[3] = {cellOf(thetaI / kHalfPiD * thetaNodes, table.thetaCount, mistakes),
                           cellOf(thetaO / kHalfPiD * thetaNodes, table.thetaCount, mistakes),
                           cellOf(foldedAzimuth(deltaPhi, mistakes) / kPi * phiNodes, table.phiCount, mistakes)};
    const int counts[3] = {table.thetaCount, table.thetaCount, table.phiCount};
    glm::dvec3 sum(0.0);
    for (int corner = 0; corner < 8; ++corner) {
        int index[3];
        double weight = 1.0;
        bool outside = false;
        for (int axis = 0; axis < 3; ++axis) {
            const int step = (corner >> axis) & 1;
            index[axis] = cells[axis].lower + step;
            weight *= step ? cells[axis].fraction : 1.0 - cells[axis].fraction;
            outside = outside || index[axis] >= counts[axis];
        }
        if (outside) {
            // Past the end in θ (θi through reciprocity) is node (i + 1, 0) of the layout,
            // NaN, and 0 · NaN = NaN; past the end in Δφ is the next (i, j + 1, 0), finite.
            if (index[0] >= counts[0] || index[1] >= counts[1]) return glm::dvec3(NAN);
            continue;
        }
        if (weight == 0.0) continue;
        int i = index[0], j = index[1];
        if (i > j && !mistakes.noReciprocity) std::swap(i, j);
        sum += weight * glm::dvec3(table.node(i, j, index[2]));
    }
    return sum;
}

bool referenceAngles(glm::vec3 n, glm::vec3 l, glm::vec3 v, double& thetaI, double& thetaO, double& deltaPhi) {
    const glm::dvec3 nd(n), ld(l), vd(v);
    const double cosI = glm::dot(nd, ld), cosO = glm::dot(nd, vd);
    if (!(cosI > 0.0 && cosO > 0.0)) return false;
    const glm::dvec3 lt = ld - cosI * nd, vt = vd - cosO * nd;
    thetaI = std::atan2(glm::length(lt), cosI);
    thetaO = std::atan2(glm::length(vt), cosO);
    deltaPhi = glm::length(lt) < 1e-6 || glm::length(vt) < 1e-6
                   ? 0.0
                   : std::atan2(glm::length(glm::cross(lt, vt)), glm::dot(lt, vt));
    return true;
}

namespace {

// --- tableLookup: table, thetaI, thetaO, deltaPhi ------------------------------------

struct LookupArgs {
    int table;
    double thetaI, thetaO, deltaPhi;
    static LookupArgs read(const float* in) { return {static_cast<int>(in[0]), in[1], in[2], in[3]}; }
    bool applies() const { return true; }
    glm::vec3 with(const LookupMistakes& mistakes) const {
        return glm::vec3(referenceLookup(builtInTable(table).view(), thetaI, thetaO, deltaPhi, mistakes));
    }
};

ProbeInput lookupInput(int table, float ti, float to, float dp, std::string label = "") {
    return {{static_cast<float>(table), ti, to, dp}, std::move(label)};
}

// The angle of node `index` of `count` over `range`, as the table's own float.
float nodeAngle(int index, int count, float range) { return static_cast<float>(index) * range / (count - 1); }

std::vector<ProbeInput> lookupRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    for (int c = 0; c < count; ++c) {
        const int table = static_cast<int>(rng.next() % kTableCount);
        const MeasuredBrdf& t = builtInTable(table);
        float ti = rng.uniform(0.0f, 0.5f * kPiF), to = rng.uniform(0.0f, 0.5f * kPiF);
        // |Δφ| in [0, π] (35%), (π, 2π) (15%) and (2π, 3π) (50%), either sign: more of the
        // last, so that "no fold at all" (wrong beyond π) and "fmod without the mirror"
        // (wrong in (π, 2π) only) tell each other apart.
        const float w = rng.uniform(), a = rng.uniform(0.0f, kPiF);
        float dp = (w < 0.35f ? a : w < 0.5f ? kPiF + a : 2.0f * kPiF + a) * (rng.uniform() < 0.5f ? -1.0f : 1.0f);
        // One in ten exactly at a node in one of the coordinates: where a cell index off by
        // one shows most plainly.
        const float u = rng.uniform();
        if (u < 0.05f) ti = t.thetaAt(static_cast<int>(rng.next() % static_cast<uint32_t>(t.thetaCount())));
        else if (u < 0.1f) dp = t.phiAt(static_cast<int>(rng.next() % static_cast<uint32_t>(t.phiCount())));
        inputs.push_back(lookupInput(table, ti, to, dp));
    }
    return inputs;
}

std::vector<ProbeInput> lookupExtreme() {
    std::vector<ProbeInput> inputs;
    const float h = 0.5f * kPiF;
    for (int table = 0; table < kTableCount; ++table) {
        const MeasuredBrdf& t = builtInTable(table);
        const std::string name = std::string("table ") + std::to_string(table) + " (" + tableName(table) + "): ";
        const int n = t.thetaCount() - 1, p = t.phiCount() - 1;
        const float midT = nodeAngle(n / 2, n + 1, h), midP = nodeAngle(p / 2, p + 1, kPiF);
        inputs.push_back(lookupInput(table, 0.0f, 0.0f, 0.0f, name + "the first node, θi = θo = Δφ = 0"));
        inputs.push_back(lookupInput(table, h, h, kPiF, name + "the last node, θi = θo = 90°, Δφ = π"));
        inputs.push_back(lookupInput(table, 0.3f, h, 1.0f, name + "θo = 90° (the far edge)"));
        inputs.push_back(lookupInput(table, h, 0.3f, 1.0f, name + "θi = 90° (the far edge)"));
        inputs.push_back(lookupInput(table, 0.3f, 0.9f, kPiF, name + "Δφ = π (the far edge)"));
        inputs.push_back(lookupInput(table, midT, nodeAngle(n, n + 1, h), midP, name + "a node with i < j"));
        inputs.push_back(lookupInput(table, nodeAngle(n, n + 1, h), midT, midP, name + "a node with i > j (reciprocity)"));
        inputs.push_back(lookupInput(table, -0.01f, 0.4f, 0.7f, name + "θi = -0.01, clamped to 0"));
        inputs.push_back(lookupInput(table, 0.4f, h + 0.01f, 0.7f, name + "θo = 90.6°, clamped to 90°"));
        inputs.push_back(lookupInput(table, 3.0f, -1.0f, 0.7f, name + "θi = 3, θo = -1, both clamped"));
        inputs.push_back(lookupInput(table, 0.5f, 1.1f, -0.7f, name + "Δφ = -0.7 (isotropy: the same as 0.7)"));
        inputs.push_back(lookupInput(table, 0.5f, 1.1f, -kPiF, name + "Δφ = -π"));
        inputs.push_back(lookupInput(table, 0.5f, 1.1f, 2.0f * kPiF, name + "Δφ = 2π (the same as 0)"));
        inputs.push_back(lookupInput(table, 0.5f, 1.1f, 2.0f * kPiF - 0.7f, name + "Δφ = 2π - 0.7 (the same as 0.7)"));
        inputs.push_back(lookupInput(table, 0.5f, 1.1f, 3.0f * kPiF - 0.2f, name + "Δφ = 3π - 0.2 (the same as π - 0.2)"));
        inputs.push_back(lookupInput(table, 0.5f, 1.1f, -2.0f * kPiF - 0.4f, name + "Δφ = -2π - 0.4 (the same as 0.4)"));
        inputs.push_back(lookupInput(table, 0.5f, 1.1f, 1e-7f, name + "Δφ = 1e-7"));
    }
    // Between the delta-like table's bright node and its neighbours: what the filter does.
    const float ts = kPiF / 16.0f, ps = kPiF / 8.0f;
    inputs.push_back(lookupInput(2, 3.0f * ts, 5.0f * ts, 6.0f * ps, "table 2: the bright node itself"));
    inputs.push_back(lookupInput(2, 3.5f * ts, 5.0f * ts, 6.0f * ps, "table 2: half-way to the next θi node"));
    inputs.push_back(lookupInput(2, 3.0f * ts, 4.75f * ts, 6.0f * ps, "table 2: a quarter of the way to the last θo node"));
    inputs.push_back(lookupInput(2, 3.0f * ts, 5.0f * ts, 6.4f * ps, "table 2: 0.4 of the way to the next Δφ node"));
    inputs.push_back(lookupInput(2, 3.3f * ts, 5.6f * ts, 5.8f * ps, "table 2: inside the bright node's cells"));
    inputs.push_back(lookupInput(2, 5.0f * ts, 3.0f * ts, 6.0f * ps, "table 2: the bright node through reciprocity"));
    inputs.push_back(lookupInput(1, 0.25f * kPiF, 0.25f * kPiF, 0.5f * kPiF, "table 1: the centre of its one cell"));
    return inputs;
}

// --- tabulatedBrdf: table, n, l, v -----------------------------------------------------

struct TabulatedArgs {
    int table;
    glm::vec3 n, l, v;
    static TabulatedArgs read(const float* in) { return {static_cast<int>(in[0]), vec(in + 1), vec(in + 4), vec(in + 7)}; }
    bool applies() const { return glm::dot(n, l) > 0.0f && glm::dot(n, v) > 0.0f; }
    glm::vec3 at(double thetaI, double thetaO, double deltaPhi) const {
        return glm::vec3(referenceLookup(builtInTable(table).view(), thetaI, thetaO, deltaPhi));
    }
};
struct TabulatedAnySide : TabulatedArgs {
    static TabulatedAnySide read(const float* in) { return {TabulatedArgs::read(in)}; }
    bool applies() const { return true; }
};

ProbeInput tabulatedInput(int table, glm::vec3 n, glm::vec3 l, glm::vec3 v, std::string label = "") {
    ProbeInput in{{static_cast<float>(table)}, std::move(label)};
    for (glm::vec3 d : {n, l, v}) in.values.insert(in.values.end(), {d.x, d.y, d.z});
    return in;
}

// A direction at polar angle theta and azimuth phi about n, in n's basis t, b.
glm::vec3 around(glm::vec3 n, glm::vec3 t, glm::vec3 b, float theta, float phi) {
    return glm::normalize(std::cos(theta) * n + std::sin(theta) * (std::cos(phi) * t + std::sin(phi) * b));
}

std::vector<ProbeInput> tabulatedRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    for (int c = 0; c < count; ++c) {
        const int table = static_cast<int>(rng.next() % kTableCount);
        const glm::vec3 n = rng.unitVector();
        glm::vec3 t, b;
        a2::basis(n, t, b);
        const float phi = rng.uniform(0.0f, 2.0f * kPiF);
        glm::vec3 l = around(n, t, b, rng.uniform(0.01f, 0.5f * kPiF - 1e-3f), phi);
        glm::vec3 v = around(n, t, b, rng.uniform(0.01f, 0.5f * kPiF - 1e-3f), phi + rng.uniform(0.0f, 2.0f * kPiF));
        const float u = rng.uniform();
        if (u < 0.04f) l = l - 2.0f * glm::dot(l, n) * n;  // the light below the surface
        else if (u < 0.08f) v = v - 2.0f * glm::dot(v, n) * n;
        inputs.push_back(tabulatedInput(table, n, l, v));
    }
    return inputs;
}

std::vector<ProbeInput> tabulatedExtreme() {
    std::vector<ProbeInput> inputs;
    const glm::vec3 z(0, 0, 1), tilted(0.6f, 0.0f, 0.8f), mirrored(-0.6f, 0.0f, 0.8f), side(0.0f, 0.6f, 0.8f);
    const glm::vec3 grazing(1.0f, 0.0f, 1e-7f), grazingMirror(-1.0f, 0.0f, 1e-7f);
    const glm::vec3 oblique = glm::normalize(glm::vec3(1, 2, 3));
    for (int table : {0, 3}) {
        const std::string name = std::string("table ") + std::to_string(table) + ": ";
        inputs.push_back(tabulatedInput(table, z, z, z, name + "L = V = N (normal incidence: Δφ = 0)"));
        inputs.push_back(tabulatedInput(table, z, z, tilted, name + "light at the normal, viewer 37° off"));
        inputs.push_back(tabulatedInput(table, z, tilted, tilted, name + "L = V, 37° off (Δφ = 0)"));
        inputs.push_back(tabulatedInput(table, z, tilted, mirrored, name + "the mirror configuration (Δφ = π)"));
        inputs.push_back(tabulatedInput(table, z, tilted, side, name + "at right angles (Δφ = π/2)"));
        inputs.push_back(tabulatedInput(table, z, grazing, z, name + "grazing light: N.L = 1e-7"));
        inputs.push_back(tabulatedInput(table, z, grazing, grazingMirror, name + "both grazing, mirror configuration"));
        inputs.push_back(tabulatedInput(table, z, z, grazing, name + "grazing viewer: N.V = 1e-7"));
        inputs.push_back(tabulatedInput(table, z, glm::vec3(0.6f, 0.0f, -0.8f), z, name + "light below the surface"));
        inputs.push_back(tabulatedInput(table, z, tilted, glm::vec3(0.0f, 0.6f, -0.8f), name + "viewer below the surface"));
        inputs.push_back(tabulatedInput(table, z, glm::vec3(1, 0, 0), z, name + "N.L = 0 exactly"));
        inputs.push_back(tabulatedInput(table, oblique, glm::normalize(oblique + glm::vec3(0.5f, 0.0f, 0.0f)),
                                        glm::normalize(oblique + glm::vec3(0.0f, -0.4f, 0.3f)),
                                        name + "a tilted normal, light and viewer off it"));
    }
    return inputs;
}


}  // namespace

std::vector<Probe> tableProbes() {
    using a2::suspect;
    Probe lookup;
    lookup.function = "tableLookup";
    lookup.task = "A4T1";
    lookup.fields = {{"table", 1}, {"thetaI", 1}, {"thetaO", 1}, {"deltaPhi", 1}};
    lookup.evaluate = [](const CourseApi& api, const float* in, float* out) {
        put(out, api.tableLookup(builtInTable(static_cast<int>(in[0])).view(), in[1], in[2], in[3]));
    };
    lookup.random = lookupRandom;
    lookup.extreme = lookupExtreme;
    // Each suspect is the staff's look-up with one mistake switched on.
    const std::pair<const char*, bool LookupMistakes::*> lookupSuspects[] = {
        {"the cell's lower node is one too far (floor(x) + 1): the cell of x is [floor(x), floor(x) + 1], with the "
         "fraction x - floor(x)",
         &LookupMistakes::lowerPlusOne},
        {"the coordinate is θ · N/(π/2), not θ · (N - 1)/(π/2): N nodes, corners included, span N - 1 cells (the "
         "same for Δφ over π)",
         &LookupMistakes::scaleByCount},
        {"Δφ is not brought into [0, π] by its period: |Δφ| alone, clamped at π; fold it: fmod(|Δφ|, 2π), then 2π - "
         "Δφ above π",
         &LookupMistakes::noWrap},
        {"Δφ in (π, 2π) is clamped to π, not mirrored: after fmod(|Δφ|, 2π), an angle above π is 2π - Δφ",
         &LookupMistakes::wrapNoMirror},
        {"a node with i > j is read as stored, and it holds NaN: only i <= j is measured; read node (j, i, k) there "
         "(reciprocity)",
         &LookupMistakes::noReciprocity},
        {"the far edge (θ = 90°) reads a node past the end of the table: the last cell is [N - 2, N - 1], at "
         "fraction 1; keep the lower node at most N - 2 (0 · NaN is NaN)",
         &LookupMistakes::pastTheEnd},
        {"the nearest node, not the trilinear filter: weight the 8 nodes around the point by the fractions (1 - t or "
         "t in each coordinate)",
         &LookupMistakes::nearest},
    };
    for (const auto& [hint, flag] : lookupSuspects) {
        lookup.suspects.push_back({hint, [flag = flag](const float* in, float* out) {
                                       put(out, LookupArgs::read(in).with(mistake(flag)));
                                   }});
    }

    Probe tabulated;
    tabulated.function = "tabulatedBrdf";
    tabulated.task = "A4T1";
    tabulated.fields = {{"table", 1}, {"n", 3}, {"l", 3}, {"v", 3}};
    tabulated.evaluate = [](const CourseApi& api, const float* in, float* out) {
        put(out, api.tabulatedBrdf(builtInTable(static_cast<int>(in[0])).view(), vec(in + 1), vec(in + 4), vec(in + 7)));
    };
    tabulated.random = tabulatedRandom;
    tabulated.extreme = tabulatedExtreme;
    tabulated.dependsOn = {"tableLookup"};
    tabulated.suspects = {
        suspect("Δφ is measured from the mirror direction: the contract's Δφ is 0 with L and V on the same side "
                "(back-scattering) and π in the mirror configuration",
                [](const TabulatedArgs& x) {
                    double ti, to, dp;
                    referenceAngles(x.n, x.l, x.v, ti, to, dp);
                    return x.at(ti, to, kPi - dp);
                }),
        suspect("Δφ is the angle between l and v themselves: it is the angle between their projections on the "
                "tangent plane, l - (N.L)N and v - (N.V)N",
                [](const TabulatedArgs& x) {
                    double ti, to, dp;
                    referenceAngles(x.n, x.l, x.v, ti, to, dp);
                    return x.at(ti, to, std::acos(std::clamp(glm::dot(glm::dvec3(x.l), glm::dvec3(x.v)), -1.0, 1.0)));
                }),
        suspect("not 0 when the light or the viewer is below the surface (N.L <= 0 or N.V <= 0)",
                [](const TabulatedAnySide& x) {
                    const glm::dvec3 n(x.n), l(x.l), v(x.v);
                    const double ti = std::acos(std::clamp(glm::dot(n, l), -1.0, 1.0));
                    const double to = std::acos(std::clamp(glm::dot(n, v), -1.0, 1.0));
                    const glm::dvec3 lt = l - glm::dot(n, l) * n, vt = v - glm::dot(n, v) * n;
                    const double dp = glm::length(lt) < 1e-6 || glm::length(vt) < 1e-6
                                          ? 0.0
                                          : std::atan2(glm::length(glm::cross(lt, vt)), glm::dot(lt, vt));
                    return x.at(ti, to, dp);
                }),
    };
    return {lookup, tabulated};
}

}  // namespace a4

std::vector<Probe> assignment4Probes() {
    std::vector<Probe> probes = a4::tableProbes();
    probes.push_back(a4::fitResidualProbe());
    for (Probe& p : a4::shProbes()) probes.push_back(std::move(p));
    return probes;
}

}  // namespace cg::grader
