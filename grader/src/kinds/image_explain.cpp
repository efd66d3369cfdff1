#include "kinds/image_explain.h"

#include "cg/error.h"
#include "cg/reflection_models.h"
#include "cg/scene.h"
#include "probes/probes.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

namespace cg::grader {

namespace {

// Luminance of an sRGB-encoded colour (Rec. 709 weights on the encoded values: close to
// what a viewer sees as brighter or darker) and of a linear one.
float luminance(glm::vec3 c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

std::vector<glm::vec3> encoded(const Image& image) {
    std::vector<glm::vec3> out(image.pixels.size());
    for (size_t i = 0; i < out.size(); ++i) out[i] = glm::clamp(srgbEncode(image.pixels[i]), 0.0f, 1.0f);
    return out;
}

// 8-bit levels of an encoded colour, packed: two pixels have one colour when these agree.
uint32_t packed(glm::vec3 c) {
    auto level = [](float v) { return static_cast<uint32_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
    return level(c.r) << 16 | level(c.g) << 8 | level(c.b);
}

double percentile(std::vector<float> values, double p) {
    if (values.empty()) return 0.0;
    const size_t k = std::min(values.size() - 1, static_cast<size_t>(p * static_cast<double>(values.size() - 1) + 0.5));
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
    return values[k];
}

// The share of `mask` pixels whose whole 5x5 neighbourhood (inside the image) has their
// exact 8-bit colour.
double flatShare(const std::vector<uint32_t>& colour, const std::vector<char>& mask, int width, int height) {
    size_t inside = 0, flat = 0;
    for (int y = 2; y + 2 < height; ++y) {
        for (int x = 2; x + 2 < width; ++x) {
            const size_t i = static_cast<size_t>(y) * width + x;
            if (!mask[i]) continue;
            ++inside;
            bool same = true;
            for (int dy = -2; dy <= 2 && same; ++dy) {
                for (int dx = -2; dx <= 2 && same; ++dx) same = colour[i + static_cast<ptrdiff_t>(dy) * width + dx] == colour[i];
            }
            flat += same ? 1 : 0;
        }
    }
    return inside ? static_cast<double>(flat) / static_cast<double>(inside) : 0.0;
}

std::string percent(double share) { return std::to_string(static_cast<int>(std::lround(share * 100.0))) + "%"; }

std::string format(const char* pattern, double a, double b = 0.0) {
    char text[256];
    std::snprintf(text, sizeof text, pattern, a, b);
    return text;
}

}  // namespace

DifferenceStats differenceStats(const Image& render, const Image& reference, std::optional<glm::vec3> background) {
    if (render.width != reference.width || render.height != reference.height) {
        throw Error("differenceStats: the images differ in size");
    }
    DifferenceStats stats;
    const int w = reference.width, h = reference.height;
    const size_t n = reference.pixels.size();
    if (n == 0) return stats;
    const std::vector<glm::vec3> r = encoded(render), f = encoded(reference);
    std::vector<uint32_t> colourR(n), colourF(n);
    for (size_t i = 0; i < n; ++i) {
        colourR[i] = packed(r[i]);
        colourF[i] = packed(f[i]);
    }
    // The object: what is not the background (within one 8-bit level per channel).
    std::vector<char> object(n, 1);
    if (background) {
        const glm::vec3 b = glm::clamp(srgbEncode(*background), 0.0f, 1.0f);
        for (size_t i = 0; i < n; ++i) {
            const glm::vec3 d = glm::abs(f[i] - b);
            object[i] = std::max({d.r, d.g, d.b}) > 1.5f / 255.0f;
        }
    }
    // Silhouettes: object pixels within 2 pixels of the background.
    std::vector<char> silhouette(n, 0);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const size_t i = static_cast<size_t>(y) * w + x;
            if (!object[i]) continue;
            for (int dy = -2; dy <= 2 && !silhouette[i]; ++dy) {
                for (int dx = -2; dx <= 2; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (xx >= 0 && yy >= 0 && xx < w && yy < h && !object[static_cast<size_t>(yy) * w + xx]) {
                        silhouette[i] = 1;
                        break;
                    }
                }
            }
        }
    }
    std::vector<float> objectY;
    for (size_t i = 0; i < n; ++i) {
        if (object[i]) objectY.push_back(luminance(f[i]));
    }
    stats.objectPixels = static_cast<int>(objectY.size());
    const double median = percentile(objectY, 0.5), high = percentile(objectY, 0.95), low = percentile(objectY, 0.2);

    // The regions, each pixel in the first that takes it.
    enum { Background, Silhouettes, Highlights, DarkSide, Rest, Count };
    stats.regions = {{"background", "where the reference shows no object", 0, 0},
                     {"silhouettes", "the object's edges, 2 pixels wide", 0, 0},
                     {"highlights", "the reference's brightest 5% of the object", 0, 0},
                     {"side away from the light", "the reference's darkest 20% of the object", 0, 0},
                     {"rest of the object", "", 0, 0}};
    double total = 0.0;
    std::vector<double> weight(Count, 0.0), area(Count, 0.0);
    double lightR = 0.0, lightF = 0.0;
    std::vector<float> ratios;
    int brighter = 0, darker = 0;
    for (size_t i = 0; i < n; ++i) {
        const glm::vec3 d = glm::abs(r[i] - f[i]);
        const double e = std::max({d.r, d.g, d.b});
        const float y = luminance(f[i]);
        int region = Rest;
        if (!object[i]) region = Background;
        else if (silhouette[i]) region = Silhouettes;
        else if (y >= high && y >= median + 0.1) region = Highlights;
        else if (y <= low && y <= median - 0.05) region = DarkSide;
        weight[region] += e;
        area[region] += 1.0;
        total += e;
        if (!object[i]) continue;
        const float yr = luminance(render.pixels[i]), yf = luminance(reference.pixels[i]);
        lightR += yr;
        lightF += yf;
        const bool clipped = std::max({r[i].r, r[i].g, r[i].b, f[i].r, f[i].g, f[i].b}) >= 254.5f / 255.0f;
        if (yf >= 0.02f && !clipped) {
            const float ratio = yr / yf;
            ratios.push_back(ratio);
            brighter += ratio > 1.05f ? 1 : 0;
            darker += ratio < 1.0f / 1.05f ? 1 : 0;
        }
    }
    for (int k = 0; k < Count; ++k) {
        stats.regions[k].differenceShare = total > 0.0 ? weight[k] / total : 0.0;
        stats.regions[k].areaShare = area[k] / static_cast<double>(n);
    }
    stats.difference = total / static_cast<double>(n);
    stats.totalRatio = lightF > 0.0 ? lightR / lightF : 1.0;
    stats.ratioPixels = static_cast<int>(ratios.size());
    if (!ratios.empty()) {
        stats.medianRatio = percentile(ratios, 0.5);
        size_t agree = 0;
        for (float q : ratios) agree += (q >= stats.medianRatio / 1.2 && q <= stats.medianRatio * 1.2) ? 1 : 0;
        stats.ratioAgreement = static_cast<double>(agree) / static_cast<double>(ratios.size());
        stats.brighterShare = static_cast<double>(brighter) / static_cast<double>(ratios.size());
        stats.darkerShare = static_cast<double>(darker) / static_cast<double>(ratios.size());
    }
    // Facets are measured where neither image is clipped: a clipped area is one colour too.
    auto clipped = [](glm::vec3 c) { return std::max({c.r, c.g, c.b}) >= 254.5f / 255.0f; };
    std::vector<char> interior(n);
    size_t clippedR = 0, clippedF = 0;
    for (size_t i = 0; i < n; ++i) {
        interior[i] = object[i] && !silhouette[i] && !clipped(r[i]) && !clipped(f[i]);
        clippedR += object[i] && clipped(r[i]) ? 1 : 0;
        clippedF += object[i] && clipped(f[i]) ? 1 : 0;
    }
    if (stats.objectPixels > 0) {
        stats.clippedShareRender = static_cast<double>(clippedR) / stats.objectPixels;
        stats.clippedShareReference = static_cast<double>(clippedF) / stats.objectPixels;
    }
    stats.flatShareRender = flatShare(colourR, interior, w, h);
    stats.flatShareReference = flatShare(colourF, interior, w, h);
    return stats;
}

std::vector<std::string> describeDifference(const DifferenceStats& s) {
    std::vector<std::string> lines;
    if (s.difference < 0.5 / 255.0) return lines;  // nothing to speak of
    // Brighter or darker: by one factor nearly everywhere, or overall.
    if (s.ratioPixels >= 50) {
        const double m = s.medianRatio;
        if (m < 0.1 && s.darkerShare >= 0.75) {
            lines.push_back(format("the object is almost unlit: its lit pixels get %.2f of the reference's light (the "
                                   "median), darker in ", m) +
                            percent(s.darkerShare) +
                            " of them: does the light reach the surface (its direction, N.L clamped to 0, a light "
                            "skipped)?");
        } else if ((m >= 1.25 || m <= 0.8) && s.ratioAgreement >= 0.6) {
            lines.push_back(std::string("the object is ") + (m > 1 ? "brighter" : "darker") + " than the reference by " +
                            (m > 1 ? format("a factor %.2f", m) : format("a factor %.2f (%.2f times its light)", 1.0 / m, m)) +
                            " over most of it (" + percent(s.ratioAgreement) +
                            " of its lit pixels within 20% of that factor): look for a factor missing or extra "
                            "(such as 1/pi, a light's intensity, kd or ks) or a vector that is not unit length "
                            "(the normal, L)");
        } else if (s.totalRatio >= 1.3 && s.brighterShare >= 0.75) {
            lines.push_back(format("the object is brighter overall: %.2f times the reference's light", s.totalRatio) +
                            ", brighter in " + percent(s.brighterShare) +
                            " of its lit pixels, by a factor that varies across it (so it depends on an angle or a "
                            "distance)");
        } else if (s.totalRatio <= 0.77 && s.darkerShare >= 0.75) {
            lines.push_back(format("the object is darker overall: %.2f times the reference's light", s.totalRatio) +
                            ", darker in " + percent(s.darkerShare) +
                            " of its lit pixels, by a factor that varies across it (so it depends on an angle or a "
                            "distance)");
        }
    }
    if (s.clippedShareRender >= 0.2 && s.clippedShareRender >= 3.0 * s.clippedShareReference) {
        lines.push_back(percent(s.clippedShareRender) + " of the object is clipped at full brightness in your render, " +
                        "against " + percent(s.clippedShareReference) +
                        " in the reference: far too much light arrives there");
    }
    // Where the difference is concentrated.
    const DifferenceStats::Region* top = nullptr;
    for (const DifferenceStats::Region& region : s.regions) {
        if (std::string(region.where).empty()) continue;  // the rest of the object says nothing
        if (!top || region.differenceShare > top->differenceShare) top = &region;
    }
    if (top && top->differenceShare >= 0.5 && top->differenceShare >= 2.5 * top->areaShare) {
        lines.push_back(percent(top->differenceShare) + " of the difference lies in the " + top->name + " (" + top->where +
                        ", " + percent(top->areaShare) + " of the image)");
    }
    // Facets where the reference is smooth, or the reverse.
    // (Not for a render that is almost unlit: a constant colour is no facet.)
    if (s.objectPixels >= 200 && !(s.ratioPixels >= 50 && s.medianRatio < 0.25)) {
        const double fr = s.flatShareRender, ff = s.flatShareReference;
        if (fr - ff >= 0.25 && fr >= 2.0 * ff) {
            lines.push_back("your render is piecewise constant where the reference is smooth: " + percent(fr) +
                            " of the object's interior lies in patches of one colour, against " + percent(ff) +
                            " in the reference (one colour per triangle: is the colour computed once per face, or the "
                            "shading mode mixed up?)");
        } else if (ff - fr >= 0.25 && ff >= 2.0 * fr) {
            lines.push_back("your render is smooth where the reference is faceted: " + percent(fr) +
                            " of the object's interior lies in patches of one colour, against " + percent(ff) +
                            " in the reference (flat shading gives each triangle one colour)");
        }
    }
    return lines;
}

DifferenceSignature differenceSignature(const Image& render, const Image& reference) {
    DifferenceSignature s;
    if (render.width != reference.width || render.height != reference.height || reference.pixels.empty()) return s;
    const int w = reference.width, h = reference.height;
    const int cell = std::max(1, (std::max(w, h) + 15) / 16);
    s.width = (w + cell - 1) / cell;
    s.height = (h + cell - 1) / cell;
    s.cells.assign(static_cast<size_t>(s.width) * s.height, 0.0f);
    std::vector<int> count(s.cells.size(), 0);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const glm::vec3 a = glm::clamp(srgbEncode(render.at(x, y)), 0.0f, 1.0f);
            const glm::vec3 b = glm::clamp(srgbEncode(reference.at(x, y)), 0.0f, 1.0f);
            const size_t c = static_cast<size_t>(y / cell) * s.width + x / cell;
            s.cells[c] += luminance(a) - luminance(b);
            ++count[c];
        }
    }
    for (size_t c = 0; c < s.cells.size(); ++c) s.cells[c] /= static_cast<float>(std::max(1, count[c]));
    return s;
}

double signatureCorrelation(const DifferenceSignature& a, const DifferenceSignature& b) {
    if (a.width != b.width || a.height != b.height || a.cells.size() != b.cells.size() || a.cells.empty()) return 0.0;
    double ab = 0.0, aa = 0.0, bb = 0.0;
    for (size_t i = 0; i < a.cells.size(); ++i) {
        ab += static_cast<double>(a.cells[i]) * b.cells[i];
        aa += static_cast<double>(a.cells[i]) * a.cells[i];
        bb += static_cast<double>(b.cells[i]) * b.cells[i];
    }
    if (aa < 1e-12 || bb < 1e-12) return 0.0;
    return ab / std::sqrt(aa * bb);
}

// Cells are stored in thousandths of full scale: small files, and 0.001 is a quarter of
// an 8-bit level.
nlohmann::json toJson(const SuspectFile& file) {
    nlohmann::json suspects = nlohmann::json::array();
    for (const SuspectSignature& s : file.suspects) {
        std::vector<int> cells;
        for (float v : s.signature.cells) cells.push_back(static_cast<int>(std::lround(v * 1000.0f)));
        suspects.push_back({{"mutant", s.mutant},
                            {"cause", s.cause},
                            {"flip_mean", std::round(s.flipMean * 1e4) / 1e4},
                            {"rmse", std::round(s.rmse * 1e4) / 1e4},
                            {"grid", {s.signature.width, s.signature.height}},
                            {"cells", cells}});
    }
    return {{"comment",
             "The seeded shading bugs of tests/mutants/mutants.json against this test's reference: per bug, the "
             "render minus the reference (sRGB luminance, in thousandths) in cells of 1/16 of the image. Made by "
             "`cg-grade bless-suspects`; used only while reference_hash matches the reference."},
            {"test", file.testId},
            {"reference_hash", file.referenceHash},
            {"suspects", suspects}};
}

SuspectFile suspectFileFromJson(const nlohmann::json& json) {
    SuspectFile file;
    file.testId = json.value("test", "");
    file.referenceHash = json.at("reference_hash").get<std::string>();
    for (const nlohmann::json& s : json.at("suspects")) {
        SuspectSignature sig;
        sig.mutant = s.at("mutant").get<std::string>();
        sig.cause = s.at("cause").get<std::string>();
        sig.flipMean = s.value("flip_mean", 0.0);
        sig.rmse = s.value("rmse", 0.0);
        sig.signature.width = s.at("grid").at(0).get<int>();
        sig.signature.height = s.at("grid").at(1).get<int>();
        for (const nlohmann::json& v : s.at("cells")) sig.signature.cells.push_back(v.get<float>() / 1000.0f);
        if (sig.signature.width <= 0 || sig.signature.height <= 0 ||
            sig.signature.cells.size() != static_cast<size_t>(sig.signature.width) * sig.signature.height) {
            throw Error("suspect " + sig.mutant + ": its cells do not fill its grid");
        }
        file.suspects.push_back(std::move(sig));
    }
    return file;
}

std::string suspectsPath(const std::string& referencePath) {
    std::string base = referencePath;
    if (base.size() > 4 && base.compare(base.size() - 4, 4, ".png") == 0) base.resize(base.size() - 4);
    return base + ".suspects.json";
}

std::string fileHash(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return "";
    uint64_t hash = 1469598103934665603ull;
    for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) {
        hash ^= static_cast<unsigned char>(*it);
        hash *= 1099511628211ull;
    }
    char text[32];
    std::snprintf(text, sizeof text, "fnv1a64:%016llx", static_cast<unsigned long long>(hash));
    return text;
}

std::optional<SuspectFile> loadSuspects(const std::string& referencePath) {
    std::ifstream in(suspectsPath(referencePath));
    if (!in) return std::nullopt;
    try {
        std::stringstream text;
        text << in.rdbuf();
        SuspectFile file = suspectFileFromJson(nlohmann::json::parse(text.str()));
        const std::string hash = fileHash(referencePath);
        if (hash.empty() || hash != file.referenceHash) return std::nullopt;  // stale
        return file;
    } catch (const std::exception&) {
        return std::nullopt;  // malformed: as if missing
    }
}

SuspectMatch nearestSuspect(const DifferenceSignature& difference, const std::vector<SuspectSignature>& suspects,
                            const std::string& excludeMutant, double minCorrelation, double margin) {
    // The best correlation of each cause (twins of one cause do not compete).
    std::map<std::string, std::pair<double, std::string>> byCause;
    for (const SuspectSignature& s : suspects) {
        if (s.mutant == excludeMutant) continue;
        const double c = signatureCorrelation(difference, s.signature);
        auto it = byCause.find(s.cause);
        if (it == byCause.end() || c > it->second.first) byCause[s.cause] = {c, s.mutant};
    }
    SuspectMatch match;
    for (const auto& [cause, best] : byCause) {
        if (match.cause.empty() || best.first > match.correlation) {
            if (!match.cause.empty()) {
                match.runnerUpCause = match.cause;
                match.runnerUp = match.correlation;
            }
            match.cause = cause;
            match.mutant = best.second;
            match.correlation = best.first;
        } else if (match.runnerUpCause.empty() || best.first > match.runnerUp) {
            match.runnerUpCause = cause;
            match.runnerUp = best.first;
        }
    }
    match.named = !match.cause.empty() && match.correlation >= minCorrelation &&
                  match.correlation - std::max(0.0, match.runnerUp) >= margin;
    return match;
}

std::string describeMatch(const SuspectMatch& match) {
    if (!match.named) return "";
    std::string text = "looks like: " + match.cause + " (your difference from the reference matches that seeded bug's at " +
                       format("%.2f", match.correlation) + " correlation";
    if (!match.runnerUpCause.empty()) {
        text += "; the next closest, " + match.runnerUpCause + ", at " + format("%.2f", match.runnerUp);
    }
    return text + ")";
}

}  // namespace cg::grader

namespace cg::grader {

std::vector<SeededBug> seededBugs(const std::string& mutantsJson, const RuntimeConfig& config) {
    std::ifstream in(mutantsJson);
    if (!in) throw Error(mutantsJson + ": cannot open the seeded bugs");
    std::stringstream text;
    text << in.rdbuf();
    nlohmann::json json;
    try {
        json = nlohmann::json::parse(text.str());
    } catch (const std::exception& e) {
        throw Error(mutantsJson + ": not JSON: " + e.what());
    }
    std::vector<SeededBug> bugs;
    std::string missing;
    for (const nlohmann::json& m : json.value("mutants", nlohmann::json::array())) {
        if (!m.contains("cause") || !m["cause"].is_string()) continue;
        SeededBug bug;
        bug.name = m.value("name", "");
        bug.cause = m["cause"].get<std::string>();
        try {
            bug.module = config.module("mutant_" + bug.name);
            if (!std::ifstream(bug.module.library)) throw Error("not built");
        } catch (const Error&) {
            missing += (missing.empty() ? "" : " ") + std::string("cg_course_mutant_") + bug.name;
            continue;
        }
        bugs.push_back(std::move(bug));
    }
    if (!missing.empty()) {
        throw Error("this build has not built every seeded bug with a cause; build them first: cmake --build " +
                    config.binaryDir + " --target " + missing);
    }
    if (bugs.empty()) throw Error(mutantsJson + ": no mutant has a \"cause\"");
    return bugs;
}

namespace {

// A3.x.gl <-> A3.x.software
std::string twinId(const std::string& id) {
    auto ends = [&](const std::string& tail) {
        return id.size() > tail.size() && id.compare(id.size() - tail.size(), tail.size(), tail) == 0;
    };
    if (ends(".gl")) return id.substr(0, id.size() - 3) + ".software";
    if (ends(".software")) return id.substr(0, id.size() - 9) + ".gl";
    return "";
}

void tally(SuspectTally& t, const SuspectMatch& m, const std::string& id, const SuspectSignature& s, bool silenceIsRight) {
    ++t.cases;
    if (!m.named) {
        ++t.silent;
        if (silenceIsRight) ++t.right;
    } else if (m.cause == s.cause) {
        ++t.right;
    } else {
        ++t.wrong;
        t.wrongCases.push_back(id + ": " + s.mutant + " (" + s.cause + ") named as \"" + m.cause + "\" via " + m.mutant +
                               format(" at %.2f", m.correlation));
    }
}

std::string describeTally(const char* what, const SuspectTally& t, const char* rightMeans) {
    auto share = [&](int k) { return t.cases ? format(" (%.0f%%)", 100.0 * k / t.cases) : std::string(); };
    std::string text = std::string(what) + ": " + std::to_string(t.cases) + " cases; right " + std::to_string(t.right) +
                       share(t.right) + " [" + rightMeans + "], wrong " + std::to_string(t.wrong) + share(t.wrong) +
                       ", silent " + std::to_string(t.silent) + share(t.silent) + "\n";
    for (const std::string& w : t.wrongCases) text += "    wrong: " + w + "\n";
    return text;
}

}  // namespace

SuspectEvaluation evaluateSuspects(const std::vector<SuspectFile>& files, double minCorrelation, double margin) {
    std::map<std::string, const SuspectFile*> byId;
    for (const SuspectFile& f : files) byId[f.testId] = &f;
    SuspectEvaluation e;
    for (const SuspectFile& f : files) {
        auto twin = byId.find(twinId(f.testId));
        std::vector<SuspectSignature> both = f.suspects;
        if (twin != byId.end()) both.insert(both.end(), twin->second->suspects.begin(), twin->second->suspects.end());
        for (const SuspectSignature& s : f.suspects) {
            tally(e.self, nearestSuspect(s.signature, f.suspects, "", minCorrelation, margin), f.testId, s, false);
            tally(e.leaveOneOut, nearestSuspect(s.signature, f.suspects, s.mutant, minCorrelation, margin), f.testId, s, true);
            if (twin != byId.end() && !twin->second->suspects.empty()) {
                tally(e.crossPath, nearestSuspect(s.signature, twin->second->suspects, "", minCorrelation, margin), f.testId, s, false);
            }
            tally(e.graded, nearestSuspect(s.signature, both, s.mutant, minCorrelation, margin), f.testId, s, true);
        }
    }
    return e;
}

std::string describeThresholds(const std::vector<SuspectFile>& files) {
    std::string text = "thresholds (correlation, margin): self right, leave-one-out wrong, cross-path right/wrong, "
                       "as graded wrong\n";
    for (const auto& [c, m] : std::vector<std::pair<double, double>>{
             {0.90, 0.05}, {0.90, 0.10}, {0.95, 0.05}, {0.95, 0.10}, {0.97, 0.03}, {0.97, 0.05}, {0.97, 0.10},
             {0.98, 0.05}, {0.99, 0.03}}) {
        const SuspectEvaluation e = evaluateSuspects(files, c, m);
        auto pct = [](int k, int n) { return n ? format("%3.0f%%", 100.0 * k / n) : std::string("  - "); };
        text += format("  %.2f, %.2f: ", c, m) + pct(e.self.right, e.self.cases) + ", " +
                pct(e.leaveOneOut.wrong, e.leaveOneOut.cases) + ", " + pct(e.crossPath.right, e.crossPath.cases) + "/" +
                pct(e.crossPath.wrong, e.crossPath.cases) + ", " + pct(e.graded.wrong, e.graded.cases) +
                (c == kNameCorrelation && m == kNameMargin ? "   (chosen)" : "") + "\n";
    }
    return text;
}

std::string describeEvaluation(const SuspectEvaluation& e) {
    return describeTally("self (its own signature among the others)", e.self, "its cause named") +
           describeTally("leave-one-out (its own signature removed, same path)", e.leaveOneOut,
                         "silent, or a same-cause twin named") +
           describeTally("cross-path (the other path's signatures only)", e.crossPath, "its cause named") +
           describeTally("as graded (both paths' signatures, its own removed)", e.graded,
                         "silent, or a same-cause twin named");
}

}  // namespace cg::grader

namespace cg::grader {

namespace {

// The contract functions a scene shades with: its materials' models (the lobe models
// add lambert's kd/pi, as evaluateBrdf does), what those call, and the stage functions
// of its shading modes. Empty when the scene does not read.
std::set<std::string> sceneFunctions(const std::string& scenePath) {
    std::set<std::string> functions;
    Scene scene;
    try {
        scene = loadScene(scenePath);
    } catch (const std::exception&) {
        return functions;
    }
    for (const SceneMaterial& m : scene.materials) {
        const ReflectionModelInfo& model = reflectionModelInfo(m.model);
        functions.insert(model.function);
        if (addsLambert(model.form)) functions.insert("lambert");
    }
    functions.insert("illuminate");
    for (const SceneObject& o : scene.objects) {
        if (o.shading == ShadingMode::Flat) functions.insert("flatColour");
        if (o.shading == ShadingMode::Gouraud) functions.insert("gouraudVertex");
        if (o.shading == ShadingMode::Phong) functions.insert({"phongVertex", "phongFragment"});
    }
    // What those call, and what that calls.
    for (std::vector<std::string> todo(functions.begin(), functions.end()); !todo.empty();) {
        const std::string f = todo.back();
        todo.pop_back();
        try {
            for (const std::string& d : findProbe(f).dependsOn) {
                if (functions.insert(d).second) todo.push_back(d);
            }
        } catch (const Error&) {
        }
    }
    return functions;
}

}  // namespace

// An image test whose scene shades with functions whose own tests fail on its path (the
// GLSL twins on gl, the C++ functions on software), or whose tasks' stage tests fail,
// says so first: "this scene shades with your lambert (GLSL), whose A2G1.lambert.glsl
// fails: fix that first".
void noteImageDependencies(const std::vector<const RubricTest*>& tests, std::vector<TestResult>& results) {
    auto failed = [&](size_t i) { return results[i].status != Status::Passed && results[i].status != Status::Skipped; };
    for (size_t i = 0; i < tests.size(); ++i) {
        const RubricTest& image = *tests[i];
        if (image.kind != TestKind::Image || !failed(i)) continue;
        const std::string language = image.path == "gl" ? "glsl" : "cpp";
        const std::set<std::string> functions = sceneFunctions(image.scene);
        std::map<std::string, std::vector<std::string>> byFunction;  // function -> its failed tests
        std::set<std::string> named;
        for (size_t j = 0; j < tests.size(); ++j) {
            const RubricTest& t = *tests[j];
            if (j == i || t.kind == TestKind::Image || !failed(j) || t.function.empty() || t.language != language) continue;
            if (functions.count(t.function)) {
                byFunction[t.function].push_back(t.id);
                named.insert(t.id);
            }
        }
        // The stage tests of the image test's own tasks (by the tag their ids start with).
        std::map<std::string, std::vector<std::string>> byTask;
        for (size_t j = 0; j < tests.size(); ++j) {
            const RubricTest& t = *tests[j];
            if (j == i || t.kind == TestKind::Image || !failed(j) || named.count(t.id)) continue;
            for (const std::string& task : image.tasks) {
                if (t.id.rfind(task + ".", 0) == 0) byTask[task].push_back(t.id);
            }
        }
        auto list = [](const std::vector<std::string>& ids) {
            std::string text;
            for (size_t k = 0; k < ids.size(); ++k) text += (k ? (k + 1 == ids.size() ? " and " : ", ") : "") + ids[k];
            return text;
        };
        std::string notes;
        const char* pathName = image.path == "gl" ? "GLSL" : "C++";
        // Only the root causes: a function whose failure a failing function it calls
        // explains is left out (flatColour fails when illuminate does).
        auto explainedByACallee = [&](const std::string& function) {
            std::set<std::string> seen;
            for (std::vector<std::string> todo{function}; !todo.empty();) {
                const std::string f = todo.back();
                todo.pop_back();
                try {
                    for (const std::string& d : findProbe(f).dependsOn) {
                        if (byFunction.count(d)) return true;
                        if (seen.insert(d).second) todo.push_back(d);
                    }
                } catch (const Error&) {
                }
            }
            return false;
        };
        for (const auto& [function, ids] : byFunction) {
            if (explainedByACallee(function)) continue;
            notes += "note: this scene shades with your " + function + " (" + pathName + "), whose " + list(ids) +
                     (ids.size() > 1 ? " fail" : " fails") + ": fix that first\n";
        }
        for (const auto& [task, ids] : byTask) {
            notes += "note: this test renders with your " + task + " code, whose " + list(ids) +
                     (ids.size() > 1 ? " fail" : " fails") + ": fix that first\n";
        }
        results[i].details = notes + results[i].details;
    }
}

}  // namespace cg::grader
