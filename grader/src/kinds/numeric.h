#pragma once
// Numeric tests: a function's values at stored inputs against the solution's values
// (the oracle, made by `bless`), with the worst input, the expected and the actual
// value, and the likely cause when a known mistake explains the answers.
#include "probes/probes.h"
#include "grading/result.h"
#include "rubric/rubric.h"

#include <optional>
#include <string>
#include <vector>

namespace cg::grader {

struct NumericReference {
    std::string function;
    std::vector<float> inputs;    // inputWidth floats per case
    std::vector<std::string> labels;
    std::vector<float> expected;  // outputWidth floats per case
    // For the lobe plot of a BRDF (not scored): inputs in the plane of incidence.
    std::vector<float> lobeInputs;
    std::vector<std::string> lobeLabels;
    std::vector<float> lobeExpected;
    size_t size() const { return labels.size(); }
};

// Throws cg::Error naming the file and saying to run `cg-grade bless`.
NumericReference readNumericReference(const std::string& path, const Probe& probe);
// The reference in `text` when it is laid out as bless writes it (plain ASCII JSON of
// the expected shape), read in one pass; nothing otherwise, for the checked walk to say why.
std::optional<NumericReference> scanNumericReference(const std::string& text, const Probe& probe);
// The same through json::Node's checked walk alone: what readNumericReference falls back
// to when its one-pass scanner meets anything but bless's plain layout, and what its
// tests hold the scanner to.
NumericReference readNumericReferenceChecked(const std::string& path, const Probe& probe);
void writeNumericReference(const std::string& path, const NumericReference& reference, const Probe& probe);
// "" when equal; otherwise what changed, for bless's report.
std::string describeChange(const NumericReference& before, const NumericReference& after);

// |a - e| <= abs + rel |e| for every component; non-finite values always fail.
bool withinTolerance(float actual, float expected, const Tolerance& tolerance);

void scoreNumeric(const Probe& probe, const NumericReference& reference, const std::vector<float>& actual,
                  const Tolerance& tolerance, bool extreme, TestResult& result);

}  // namespace cg::grader
