#pragma once
// The rubric (grader/rubric.json): which tests exist, their points, tolerances and
// visibility. Its errors name the file and the key path, like scene files.
#include <cstdint>
#include <string>
#include <vector>

namespace cg::grader {

enum class TestKind { Numeric, Image, Property, Fit };

struct Tolerance {
    // Numeric: |actual - expected| <= abs + rel * |expected|, per component.
    double rel = 1e-4;
    double abs = 1e-5;
    // Image: both must hold.
    double flipMean = 0.02;
    double rmse = 0.02;
};

struct RubricTest {
    std::string id;          // "A1T1.reflection.random": what --only matches and results name
    std::string name;        // shown to students
    std::string assignment;  // "A1"
    std::vector<std::string> tasks;  // CG_TODO tags whose presence means "not implemented"
    TestKind kind = TestKind::Numeric;
    double points = 0.0;
    double timeoutSeconds = 10.0;
    std::string visibility = "visible";  // Gradescope: visible, hidden, after_due_date, after_published
    Tolerance tolerance;

    // Numeric and property tests
    std::string function;          // a contract function (grader/src/probes/probes.h)
    std::string language = "cpp";  // "cpp", or "glsl": its twin in the module's shaders
    std::string referenceOf;       // the id whose reference it shares (GLSL tests), or ""
    std::string property;          // property tests: "reciprocity", "energy", ...
    bool expectHolds = true;       // property tests: false where the lecture says it fails
    std::string inputs;            // "random" or "extreme"
    int count = 0;                 // random inputs
    uint64_t seed = 1;

    // Fit tests (function "fitResidual"): the model fitted to the grader's built-in table
    std::string model;             // "cook-torrance" or "blinn-phong" (cg::parseFitModel)

    // Image tests
    std::string scene;             // absolute path
    std::string path = "gl";       // "gl" or "software"

    std::string reference;         // absolute path of its reference (.json or .png)

    // Set when the rubric's entry for this test is malformed: the test is reported as
    // an error (naming the key path) and the other tests still run.
    std::string problem;
};

struct Rubric {
    std::string path;
    std::string title;
    std::string referenceDir;
    std::vector<RubricTest> tests;

    // Tests whose id matches one of the comma-separated patterns (a prefix, or a glob
    // with *; case-insensitive); all when `patterns` is empty. Throws cg::Error when a
    // pattern matches nothing, listing the ids.
    std::vector<const RubricTest*> select(const std::string& patterns) const;
};

// Scenes are relative to the source tree; references live in grader/references.
Rubric loadRubric(const std::string& path, const std::string& sourceDir);

}  // namespace cg::grader
