#pragma once
// What a grading (or a bless) is run with, and what a bless of one test yields: the
// types that cg-grade, the test kinds and the worker client share. In a header of their
// own so that the worker client needs nothing of the scheduler (grading.h), which
// includes the client in turn.
#include "cg/runtime_config.h"

#include <memory>
#include <string>

namespace cg::grader {

struct GradeOptions {
    RuntimeConfig config;
    ModuleInfo module;           // the implementation to grade (or to bless from)
    std::string workerPath;      // <build>/bin/cg-grade-worker
    std::string reportDir;       // images go to <reportDir>/images
    std::string backend = "auto";
    int jobs = 1;
    double timeoutScale = 1.0;   // e.g. 3 under sanitizers
    // Each worker's address space (RLIMIT_AS): a runaway allocation fails with
    // std::bad_alloc instead of paging the machine to a halt. Measured need: under
    // 600 MiB for the largest scene; 0 for none (AddressSanitizer builds, which reserve
    // terabytes of shadow memory, never set it).
    double memoryMiB = 4096;
    std::shared_ptr<const class Sandbox> sandbox;  // the walls around every worker, or none
    // Tests run in persistent workers (worker/pool.h); false: each in a worker of its
    // own, as cg-grade --worker-per-test (debugging, and the benches' "before").
    bool persistentWorkers = true;
    // The persistent workers of this grading: made by gradeTests and blessTests when
    // persistentWorkers is on and none is given, and ended with them.
    std::shared_ptr<class WorkerPool> pool;
};

struct BlessOutcome {
    std::string id;
    std::string reference;
    enum class What { New, Changed, Unchanged, Failed } what = What::Failed;
    std::string detail;  // what changed, or why it failed
};

}  // namespace cg::grader
