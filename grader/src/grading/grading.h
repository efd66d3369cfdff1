#pragma once
// Running the rubric's tests, each in a child process (cg-grade-worker), and scoring
// them in this process; and `bless`, which makes the references from solutions/.
#include "grading/options.h"
#include "grading/result.h"
#include "rubric/rubric.h"

#include <functional>

namespace cg::grader {

// What a worker may read: its own program and the module it grades, the framework's and
// the implementation's shaders, the scenes of the tests (and the meshes they load). Not
// grader/ (the references), not the build's other modules, not solutions/ (unless the
// module graded is built from it).
struct SandboxPolicy sandboxPolicy(const GradeOptions& options, const std::vector<const RubricTest*>& tests);

// How many tests run at once: options.jobs, or 1 where the sandbox cannot give each
// worker a process count of its own.
int effectiveJobs(const GradeOptions& options);

// Grades the tests, `jobs` at a time; `progress` is called (from one thread at a
// time) as each finishes. Results come back in the order of `tests`.
// Each test stopped by the wall-clock backstop runs once more alone (when jobs > 1, up
// to 60 s of wall limits in all); that run counts. Bound: the parallel pass plus 60 s.
std::vector<TestResult> gradeTests(const std::vector<const RubricTest*>& tests, const GradeOptions& options,
                                   const std::function<void(const TestResult&, size_t done, size_t total)>& progress);

// A failing test of a function that calls another contract function (Probe::dependsOn)
// whose tests in the same language fail gets a note naming those tests, in place of the
// generic NaN advice: "flatColour calls your illuminate, whose own tests fail (...)".
void noteFailedDependencies(const std::vector<const RubricTest*>& tests, std::vector<TestResult>& results);


// Runs the solution on each test's inputs and writes its reference.
std::vector<BlessOutcome> blessTests(const std::vector<const RubricTest*>& tests, const GradeOptions& options);

}  // namespace cg::grader
