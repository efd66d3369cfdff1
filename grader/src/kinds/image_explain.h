#pragma once
// Why an image test failed, in words a student can act on: what the difference between
// the render and the reference shows in numbers (brighter or darker by a factor, and
// where: highlights, silhouettes, the dark side, facets, the background), and which of
// the seeded shading bugs (tests/mutants/mutants.json) it resembles, from the
// signatures `cg-grade bless-suspects` stores beside the reference
// (grader/references/<id>.suspects.json).
#include "cg/image.h"
#include "grading/options.h"
#include "grading/result.h"
#include "rubric/rubric.h"

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace cg::grader {

// ---- What the error map shows ---------------------------------------------------------

// Measured on the images as stored (8-bit sRGB): the reference's object is every pixel
// that is not the scene's background colour.
struct DifferenceStats {
    int objectPixels = 0;  // reference pixels that are not background
    // Linear luminance of the render over the reference's, on the object's lit pixels
    // (neither dark nor clipped): the median, and the share of pixels within 20% of it.
    double medianRatio = 1.0;
    double ratioAgreement = 0.0;
    int ratioPixels = 0;
    double brighterShare = 0.0, darkerShare = 0.0;  // lit pixels more than 5% brighter / darker
    double totalRatio = 1.0;   // the render's light on the object over the reference's
    // Shares of the difference (sum of the largest channel difference per pixel) and of
    // the image's pixels, per region.
    struct Region {
        const char* name;        // "highlights", ...
        const char* where;       // how a student finds it in the image
        double differenceShare = 0.0;
        double areaShare = 0.0;
    };
    std::vector<Region> regions;
    double difference = 0.0;  // mean largest channel difference per pixel, in [0, 1]
    // The share of the object's interior in 5x5 patches of one exact colour: high where
    // shading is piecewise constant per triangle (flat), low where it is smooth.
    double flatShareRender = 0.0, flatShareReference = 0.0;  // clipped pixels left out
    // The share of the object with a channel clipped at full brightness.
    double clippedShareRender = 0.0, clippedShareReference = 0.0;
};

// `background` is the scene's background colour (linear), if it has one.
DifferenceStats differenceStats(const Image& render, const Image& reference, std::optional<glm::vec3> background);

// The statements that hold with clear margins, each a sentence for the student (none
// when nothing stands out).
std::vector<std::string> describeDifference(const DifferenceStats& stats);

// ---- The nearest seeded bug -------------------------------------------------------------

// A signed, downsampled difference (render minus reference) of sRGB-encoded luminance:
// cells of about 1/16 of the image's longer side.
struct DifferenceSignature {
    int width = 0, height = 0;
    std::vector<float> cells;
};
DifferenceSignature differenceSignature(const Image& render, const Image& reference);
// Cosine similarity of two signatures of the same grid (0 when they cannot be compared).
double signatureCorrelation(const DifferenceSignature& a, const DifferenceSignature& b);

struct SuspectSignature {
    std::string mutant;  // the seeded bug's name in tests/mutants/mutants.json
    std::string cause;   // "the light vector is not normalized"
    double flipMean = 0.0, rmse = 0.0;
    DifferenceSignature signature;
};

struct SuspectFile {
    std::string referenceHash;  // fileHash() of the reference the signatures were made against
    std::string testId;
    std::vector<SuspectSignature> suspects;
};
nlohmann::json toJson(const SuspectFile& file);
SuspectFile suspectFileFromJson(const nlohmann::json& json);  // throws on a malformed file

// grader/references/A3.x.gl.png -> grader/references/A3.x.gl.suspects.json
std::string suspectsPath(const std::string& referencePath);
// "fnv1a64:..." of the file's bytes; empty when it cannot be read.
std::string fileHash(const std::string& path);
// The signatures stored for `referencePath`, when the file exists, parses and was made
// against this very reference; nothing otherwise (missing or stale: no message).
std::optional<SuspectFile> loadSuspects(const std::string& referencePath);

// A bug is named when its signature correlates at least kNameCorrelation with the
// student's difference and beats every bug of another cause by kNameMargin: what is left
// unexplained by the runner-up is at least 4 times what the named bug leaves. Chosen on the
// seeded bugs (bench/image_causes.sh prints the other thresholds): looser ones name a
// wrong cause more often when a bug's own signature is left out.
inline constexpr double kNameCorrelation = 0.99;
inline constexpr double kNameMargin = 0.03;

struct SuspectMatch {
    bool named = false;
    std::string cause, mutant;
    double correlation = 0.0;
    std::string runnerUpCause;  // the best bug of another cause
    double runnerUp = 0.0;
};
// The nearest seeded bug; `excludeMutant` leaves one bug's signature out (for measuring).
SuspectMatch nearestSuspect(const DifferenceSignature& difference, const std::vector<SuspectSignature>& suspects,
                            const std::string& excludeMutant = "", double minCorrelation = kNameCorrelation,
                            double margin = kNameMargin);
// "looks like: the light vector is not normalized (...)"; empty when none is named.
std::string describeMatch(const SuspectMatch& match);

// ---- Dependencies first -------------------------------------------------------------------

// Each failed image test whose scene shades with contract functions whose own tests fail
// on its path (the GLSL twins on gl, the C++ functions on software: the materials'
// models, lambert under every lobe model, what those call, the stage functions of its
// shading modes), or whose tasks' stage tests fail (ids starting "A3G1." for task A3G1),
// gets a note saying so, before anything else in its details.
void noteImageDependencies(const std::vector<const RubricTest*>& tests, std::vector<TestResult>& results);

// ---- Making the signatures (`cg-grade bless-suspects`) and measuring them -------------

// A seeded bug of tests/mutants/mutants.json that has a "cause", and its built module.
struct SeededBug {
    std::string name, cause;
    ModuleInfo module;
};
// Every mutant with a "cause"; throws cg::Error naming those this build has not built.
std::vector<SeededBug> seededBugs(const std::string& mutantsJson, const RuntimeConfig& config);

struct SuspectBlessOutcome {
    std::string id;
    std::string path;    // where the signatures go
    SuspectFile file;
    int rendered = 0;    // bugs rendered
    std::string failure; // why this test has no signatures
};
// Renders each image test with each bug (options.jobs at a time, each bug's worker in
// walls of its own) and keeps the signature of every bug that fails the test; writes
// <reference>.suspects.json when `write`; each failing render also as
// keepRendersDir/<id>__<bug>.png when that is given (for studying the signatures); with
// fromRendersDir, the renders kept so are read instead of rendered (a bug with no file
// there passes the test). Tests that are not visible are left out: their
// signatures would tell about a reference students never get.
std::vector<SuspectBlessOutcome> blessSuspects(const std::vector<const RubricTest*>& tests, const GradeOptions& options,
                                               const std::vector<SeededBug>& bugs, bool write,
                                               const std::string& keepRendersDir = "",
                                               const std::string& fromRendersDir = "");

// How often the named cause is right, on the signatures themselves.
struct SuspectTally {
    int cases = 0, right = 0, wrong = 0, silent = 0;
    std::vector<std::string> wrongCases;  // "A3.x.gl: glsl_y named as \"...\""
};
struct SuspectEvaluation {
    SuspectTally self;        // each bug against its own test's signatures
    SuspectTally leaveOneOut; // its own signature removed: right is silence or a same-cause twin
    SuspectTally crossPath;   // against the other path's signatures only
    SuspectTally graded;      // as grading does (both paths), its own signature removed
};
SuspectEvaluation evaluateSuspects(const std::vector<SuspectFile>& files, double minCorrelation = kNameCorrelation,
                                   double margin = kNameMargin);
std::string describeEvaluation(const SuspectEvaluation& evaluation);
// One line per pair of thresholds around the chosen ones: what stricter or looser costs.
std::string describeThresholds(const std::vector<SuspectFile>& files);

}  // namespace cg::grader
