// Image tests: a scene rendered headlessly with the module's shaders, compared with its
// reference through FLIP and RMSE; and their references, made by bless.
#include "cg/error.h"
#include "cg/image.h"
#include "cg/image_compare.h"
#include "cg/parallel.h"
#include "cg/scene.h"
#include "common/text.h"
#include "grading/grading.h"
#include "kinds/image_explain.h"
#include "kinds/kinds.h"
#include "worker/sandbox.h"
#include "worker/client.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>

namespace cg::grader {

namespace fs = std::filesystem;

namespace {


nlohmann::json imageRequest(const RubricTest& test, const GradeOptions& options) {
    return {{"kind", "image"},
            {"module", options.module.library},
            {"scene", test.scene},
            {"path", test.path},
            {"backend", options.backend},
            {"shaders", shaderConfig(options)}};
}

// The rendered image out of a response; throws cg::Error when its size is off.
Image imageOf(const Response& response) {
    const int width = response.header.value("width", 0), height = response.header.value("height", 0);
    if (width <= 0 || height <= 0 || width > 16384 || height > 16384 ||
        response.payload.size() != static_cast<size_t>(width) * height * sizeof(glm::vec3)) {
        throw Error("the render came back with a wrong size");
    }
    Image image(width, height);
    std::memcpy(image.pixels.data(), response.payload.data(), response.payload.size());
    return image;
}

// The scene's background colour, when the scene file reads.
std::optional<glm::vec3> sceneBackground(const std::string& scene) {
    try {
        return loadScene(scene).background;
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

// The same test on the other path (A3.x.gl <-> A3.x.software): its reference's file.
std::string twinReference(const RubricTest& test) {
    const std::string from = test.path == "gl" ? ".gl.png" : ".software.png";
    const std::string to = test.path == "gl" ? ".software.png" : ".gl.png";
    const std::string& ref = test.reference;
    if (ref.size() < from.size() || ref.compare(ref.size() - from.size(), from.size(), from) != 0) return "";
    return ref.substr(0, ref.size() - from.size()) + to;
}

// Why the render differs, for a failed image test: what the difference shows in
// numbers, and the nearest seeded bug when one is close (both only when they are clear).
void explainDifference(const RubricTest& test, const Image& render, const Image& reference, TestResult& result) {
    const DifferenceStats stats = differenceStats(render, reference, sceneBackground(test.scene));
    std::string lines;
    for (const std::string& line : describeDifference(stats)) lines += "what the error map shows: " + line + "\n";
    std::vector<SuspectSignature> suspects;
    for (const std::string& ref : {test.reference, twinReference(test)}) {
        if (ref.empty()) continue;
        if (std::optional<SuspectFile> file = loadSuspects(ref)) {
            suspects.insert(suspects.end(), file->suspects.begin(), file->suspects.end());
        }
    }
    if (!suspects.empty()) {
        const SuspectMatch match = nearestSuspect(differenceSignature(render, reference), suspects);
        result.metrics["suspect_correlation"] = match.correlation;
        if (match.named) {
            lines += describeMatch(match) + "\n";
            result.metrics["suspect"] = match.cause;
        }
    }
    if (!lines.empty()) result.details = lines + result.details;
}

// The render of a module that must render (the solution, a seeded bug); throws cg::Error
// with the reason otherwise.
Image renderOrThrow(const RubricTest& test, const GradeOptions& options, const std::string& who) {
    const WorkerRun run = runWorker(imageRequest(test, options), std::string(), test, options);
    TestResult failure;
    if (explainBrokenRun(run, test, options, nullptr, failure)) throw Error(who + " " + failure.summary);
    const std::string status = run.response.header.value("status", "");
    if (status != "ok") throw Error(who + "'s render " + status + ": " + run.response.header.value("message", ""));
    return imageOf(run.response);
}

}  // namespace

void gradeImage(const RubricTest& test, const GradeOptions& options, TestResult& result) {
    if (!fs::is_regular_file(test.scene)) {
        result.status = Status::Error;
        result.summary = "the scene file " + displayPath(test.scene) + " does not exist (a rubric error)";
        return;
    }
    // The reference first, into memory before any student code runs: without one there
    // is nothing to compare with, and nothing the worker does to the file can change it.
    if (!fs::is_regular_file(test.reference)) {
        result.status = Status::Error;
        result.summary = "no reference image " + displayPath(test.reference) +
                         ": course staff make it with `cg-grade bless`";
        return;
    }
    Image reference;
    std::vector<unsigned char> referenceFile;  // copied into the report as read
    try {
        reference = readPng(test.reference, referenceFile);
    } catch (const Error& e) {
        result.status = Status::Error;
        result.summary = e.what();
        return;
    }
    const WorkerRun run = runWorker(imageRequest(test, options), std::string(), test, options);
    result.output = trimmedOutput(run.child);
    if (explainBrokenRun(run, test, options, nullptr, result)) {
        markNotImplemented(run.response, test, result);
        return;
    }
    const std::string status = run.response.header.value("status", "");
    if (status == "skipped") {
        result.status = Status::Skipped;
        result.summary = "skipped: " + run.response.header.value("message", "no headless GL on this machine");
        return;
    }
    if (status == "failed") {
        result.status = Status::Failed;
        result.summary = "the shaders do not compile or link";
        result.details = run.response.header.value("message", "");
        return;
    }
    Image render;
    try {
        render = imageOf(run.response);
    } catch (const Error& e) {
        result.status = Status::Failed;
        result.summary = e.what();
        return;
    }
    if (reference.width != render.width || reference.height != render.height) {
        result.status = Status::Error;
        result.summary = displayPath(test.reference) + ": is " + std::to_string(reference.width) + "x" +
                         std::to_string(reference.height) + ", the scene renders " + std::to_string(render.width) +
                         "x" + std::to_string(render.height) + "; regenerate the references with `cg-grade bless`";
        return;
    }
    // Compared as stored: the render through the same 8-bit sRGB encoding as the
    // reference, so that an exact match scores exactly 0. Encoded once: the bytes make
    // the report's PNG, their image is compared and explained.
    const SrgbBytes renderBytes = toSrgbBytes(render);
    const Image stored = fromSrgbBytes(renderBytes);
    const ImageComparison cmp = compareImages(stored, reference);
    const fs::path images = fs::path(options.reportDir) / "images";
    fs::create_directories(images);
    const std::string base = safeFileName(test.id);
    result.renderImage = "images/" + base + ".png";
    result.referenceImage = "images/" + base + ".reference.png";
    result.errorImage = "images/" + base + ".error.png";
    // The report's images only show: the faster encoding, decoded the same.
    writePngFast(renderBytes, (fs::path(options.reportDir) / result.renderImage).string());
    const std::string referenceCopy = (fs::path(options.reportDir) / result.referenceImage).string();
    if (isPlainRgb8Png(referenceFile)) {
        writePngFile(referenceFile, referenceCopy);
    } else {
        writePngFast(toSrgbBytes(reference), referenceCopy);
    }
    writePngFast(errorMapBytes(cmp), (fs::path(options.reportDir) / result.errorImage).string());
    result.metrics = {{"flip_mean", cmp.flipMean}, {"flip_max", cmp.flipMax}, {"rmse", cmp.rmse},
                      {"psnr", std::isfinite(cmp.psnr) ? cmp.psnr : 999.0},
                      {"flip_mean_tolerance", test.tolerance.flipMean}, {"rmse_tolerance", test.tolerance.rmse},
                      {"renderer", run.response.header.value("renderer", "")}};
    char line[256];
    std::snprintf(line, sizeof line, "FLIP mean %.4f (tolerance %.4f), RMSE %.4f (tolerance %.4f)", cmp.flipMean,
                  test.tolerance.flipMean, cmp.rmse, test.tolerance.rmse);
    const bool pass = cmp.flipMean <= test.tolerance.flipMean && cmp.rmse <= test.tolerance.rmse;
    result.status = pass ? Status::Passed : Status::Failed;
    result.summary = std::string(pass ? "matches the reference: " : "differs from the reference: ") + line;
    if (!pass) {
        result.details = "compare " + result.renderImage + " with " + result.referenceImage + "; " +
                         result.errorImage + " shows where they differ (bright = more)\n";
        explainDifference(test, stored, reference, result);
    }
    markNotImplemented(run.response, test, result);
}

BlessOutcome blessImage(const RubricTest& test, const GradeOptions& options) {
    BlessOutcome outcome;
    Image render;
    try {
        render = renderOrThrow(test, options, "the solution");
    } catch (const Error& e) {
        outcome.detail = e.what();
        return outcome;
    }
    outcome.what = BlessOutcome::What::New;
    if (fs::exists(test.reference)) {
        try {
            const Image old = readPng(test.reference, render.width, render.height);
            // Compare what would be stored: the 8-bit encoding of the new render.
            const ImageComparison cmp = compareImages(quantizeLikePng(render), old);
            if (cmp.maxAbs == 0.0) {
                outcome.what = BlessOutcome::What::Unchanged;
            } else {
                outcome.what = BlessOutcome::What::Changed;
                char line[160];
                std::snprintf(line, sizeof line, "FLIP mean %.5f, RMSE %.5f, largest difference %.0f/255 against the old reference",
                              cmp.flipMean, cmp.rmse, cmp.maxAbs * 255.0);
                outcome.detail = line;
            }
        } catch (const Error& e) {
            outcome.what = BlessOutcome::What::Changed;
            outcome.detail = std::string("the old reference was unusable: ") + e.what();
        }
    }
    fs::create_directories(fs::path(test.reference).parent_path());
    writePng(render, test.reference);
    if (outcome.what == BlessOutcome::What::Changed && fs::exists(suspectsPath(test.reference))) {
        outcome.detail += "; its seeded-bug signatures are stale now (ignored): run `cg-grade bless-suspects --only " +
                          test.id + "`";
    }
    return outcome;
}

std::vector<SuspectBlessOutcome> blessSuspects(const std::vector<const RubricTest*>& tests, const GradeOptions& options,
                                               const std::vector<SeededBug>& bugs, bool write,
                                               const std::string& keepRendersDir, const std::string& fromRendersDir) {
    std::vector<SuspectBlessOutcome> outcomes;
    std::vector<const RubricTest*> images;
    std::vector<Image> references;
    for (const RubricTest* test : tests) {
        if (test->kind != TestKind::Image || !test->problem.empty()) continue;
        SuspectBlessOutcome outcome;
        outcome.id = test->id;
        outcome.path = suspectsPath(test->reference);
        outcome.file.testId = test->id;
        outcome.file.referenceHash = fileHash(test->reference);
        if (test->visibility != "visible") {
            outcome.failure = "left out: a " + test->visibility + " test's signatures would tell about its reference";
        } else if (outcome.file.referenceHash.empty()) {
            outcome.failure = "no reference " + displayPath(test->reference) + ": run `cg-grade bless` first";
        }
        outcomes.push_back(outcome);
        images.push_back(outcome.failure.empty() ? test : nullptr);
        references.emplace_back();
        if (outcome.failure.empty()) {
            try {
                references.back() = readPng(test->reference);
            } catch (const Error& e) {
                outcomes.back().failure = e.what();
                images.back() = nullptr;
            }
        }
    }
    // Each bug's workers in walls that let them read that bug's module and shaders.
    std::vector<GradeOptions> perBug(bugs.size(), options);
    for (size_t b = 0; b < bugs.size(); ++b) {
        perBug[b].module = bugs[b].module;
        if (options.sandbox) perBug[b].sandbox = std::make_shared<Sandbox>(sandboxPolicy(perBug[b], tests));
    }
    // Every (test, bug) pair, options.jobs at a time; kept in the order of the bugs.
    std::vector<std::vector<std::optional<SuspectSignature>>> found(images.size(),
                                                                    std::vector<std::optional<SuspectSignature>>(bugs.size()));
    std::vector<std::string> errors(images.size());
    std::mutex mutex;
    runConcurrently(images.size() * bugs.size(), effectiveJobs(options), [&](size_t k) {
        const size_t t = k / bugs.size(), b = k % bugs.size();
        if (!images[t]) return;
        const RubricTest& test = *images[t];
        try {
            const fs::path kept = fs::path(fromRendersDir) / (test.id + "__" + bugs[b].name + ".png");
            if (!fromRendersDir.empty() && !fs::exists(kept)) return;
            const Image render = fromRendersDir.empty()
                                     ? quantizeLikePng(renderOrThrow(test, perBug[b], "seeded bug " + bugs[b].name))
                                     : readPng(kept.string());
            if (render.width != references[t].width || render.height != references[t].height) {
                throw Error("seeded bug " + bugs[b].name + " renders at another size than the reference");
            }
            const ImageComparison cmp = compareImages(render, references[t]);
            if (cmp.flipMean <= test.tolerance.flipMean && cmp.rmse <= test.tolerance.rmse) return;
            if (!keepRendersDir.empty()) {
                writePng(render, (fs::path(keepRendersDir) / (test.id + "__" + bugs[b].name + ".png")).string());
            }
            SuspectSignature s{bugs[b].name, bugs[b].cause, cmp.flipMean, cmp.rmse,
                               differenceSignature(render, references[t])};
            std::lock_guard<std::mutex> lock(mutex);
            found[t][b] = std::move(s);
        } catch (const std::exception& e) {
            std::lock_guard<std::mutex> lock(mutex);
            errors[t] += (errors[t].empty() ? "" : "; ") + std::string(e.what());
        }
    });
    for (size_t t = 0; t < images.size(); ++t) {
        SuspectBlessOutcome& outcome = outcomes[t];
        if (!images[t]) continue;
        if (!errors[t].empty()) {
            outcome.failure = errors[t];
            continue;
        }
        outcome.rendered = static_cast<int>(bugs.size());
        for (std::optional<SuspectSignature>& s : found[t]) {
            if (s) outcome.file.suspects.push_back(std::move(*s));
        }
        if (!write) continue;
        // One bug a line: reviewable in a diff.
        const nlohmann::json json = toJson(outcome.file);
        std::ofstream out(outcome.path);
        out << "{\n";
        for (const char* key : {"comment", "test", "reference_hash"}) out << "  \"" << key << "\": " << json[key].dump() << ",\n";
        out << "  \"suspects\": [";
        for (size_t i = 0; i < json["suspects"].size(); ++i) out << (i ? ",\n    " : "\n    ") << json["suspects"][i].dump();
        out << (json["suspects"].empty() ? "]\n}\n" : "\n  ]\n}\n");
        if (!out) outcome.failure = outcome.path + ": cannot write it";
    }
    return outcomes;
}

}  // namespace cg::grader
