// Numeric tests: a contract function (in C++ or in GLSL) at the inputs stored in its
// reference, scored against the solution's values; bless makes those references.
#include "cg/error.h"
#include "common/text.h"
#include "kinds/kinds.h"
#include "probes/lobe.h"
#include "kinds/numeric.h"
#include "worker/client.h"

#include <cmath>
#include <filesystem>

namespace cg::grader {

namespace fs = std::filesystem;

void gradeNumeric(const RubricTest& test, const GradeOptions& options, TestResult& result) {
    const Probe& probe = findProbe(test.function);
    NumericReference reference;
    try {
        reference = readNumericReference(test.reference, probe);
    } catch (const Error& e) {
        result.status = Status::Error;
        result.summary = e.what();
        return;
    }
    std::vector<Batch> batches(1);
    batches[0].probe = &probe;
    batches[0].inputs = reference.inputs;
    batches[0].labels = reference.labels;
    const bool withLobe = !reference.lobeLabels.empty();
    if (withLobe) {
        Batch lobe;
        lobe.probe = &probe;
        lobe.inputs = reference.lobeInputs;
        lobe.labels = reference.lobeLabels;
        batches.push_back(std::move(lobe));
    }
    WorkerRun run;
    if (!evaluate(batches, test.language, test, options, run, result)) {
        markNotImplemented(run.response, test, result);
        return;
    }
    scoreNumeric(probe, reference, run.outputs[0], test.tolerance, test.inputs == "extreme", result);
    if (result.status != Status::Passed && withLobe) {
        // The lobe shows at a glance what the numbers say: too wide, the wrong way, ...
        const fs::path dir = fs::path(options.reportDir) / "plots";
        fs::create_directories(dir);
        result.plotImage = "plots/" + safeFileName(test.id) + ".svg";
        writeLobePlot((fs::path(options.reportDir) / result.plotImage).string(), probe, reference.lobeLabels,
                      reference.lobeExpected, run.outputs[1]);
        result.details += "lobe plot (yours against the reference): " + result.plotImage + "\n";
    }
    markNotImplemented(run.response, test, result);
}

BlessOutcome blessNumeric(const RubricTest& test, const GradeOptions& options) {
    BlessOutcome outcome;
    if (!test.referenceOf.empty()) {
        outcome.what = BlessOutcome::What::Unchanged;
        outcome.detail = "shares the reference of " + test.referenceOf;
        return outcome;
    }
    const Probe& probe = findProbe(test.function);
    std::vector<Batch> batches(1);
    batches[0].probe = &probe;
    if (test.inputs == "random") {
        Rng rng(test.seed);
        for (const ProbeInput& c : probe.random(rng, test.count)) batches[0].add(c);
        if (probe.lobe) {
            Batch lobe;
            lobe.probe = &probe;
            for (const ProbeInput& c : probe.lobe()) lobe.add(c);
            batches.push_back(std::move(lobe));
        }
    } else {
        for (const ProbeInput& c : probe.extreme()) batches[0].add(c);
    }
    // References always come from the C++ solution, also for the GLSL tests.
    WorkerRun run;
    TestResult failure;
    if (!evaluate(batches, "cpp", test, options, run, failure)) {
        outcome.detail = "the solution " + failure.summary;
        return outcome;
    }
    NumericReference reference;
    reference.function = test.function;
    reference.inputs = batches[0].inputs;
    reference.labels = batches[0].labels;
    reference.expected = run.outputs[0];
    if (batches.size() > 1) {
        reference.lobeInputs = batches[1].inputs;
        reference.lobeLabels = batches[1].labels;
        reference.lobeExpected = run.outputs[1];
    }
    for (size_t b = 0; b < batches.size(); ++b) {
        for (size_t i = 0; i < run.outputs[b].size(); ++i) {
            if (std::isfinite(run.outputs[b][i])) continue;
            const size_t k = i / static_cast<size_t>(probe.outputWidth);
            outcome.detail = "the solution returns a non-finite value at input #" + std::to_string(k) + " (" +
                             probe.describe(batches[b].inputs.data() + k * probe.inputWidth()) +
                             "): fix solutions/ first";
            return outcome;
        }
    }
    outcome.what = BlessOutcome::What::New;
    if (fs::exists(test.reference)) {
        try {
            const NumericReference old = readNumericReference(test.reference, probe);
            outcome.what = BlessOutcome::What::Unchanged;
            outcome.detail = describeChange(old, reference);
            if (!outcome.detail.empty()) outcome.what = BlessOutcome::What::Changed;
        } catch (const Error& e) {
            outcome.what = BlessOutcome::What::Changed;
            outcome.detail = std::string("the old reference was unreadable: ") + e.what();
        }
    }
    writeNumericReference(test.reference, reference, probe);
    return outcome;
}

}  // namespace cg::grader
