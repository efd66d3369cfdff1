#pragma once
// How a test ended, and everything each report makes of it, in one table: the terminal's
// word and colour, the HTML report's class, Gradescope's status and the JUnit element.
// A report reads its column here and decides nothing about a status on its own, so that
// a new status is one row, and no two reports can disagree about one.
#include <cstddef>

namespace cg::grader {

enum class Status {
    Passed,
    Failed,          // ran, and the answer is wrong
    NotImplemented,  // wrong, and its CG_TODO is still there
    Crashed,         // a signal: segfault, abort, ...
    TimedOut,
    Skipped,         // cannot run on this machine (no headless GL)
    Error,           // the grader could not run it (a missing reference, a bad rubric entry)
};

// What JUnit makes of a test: nothing (it passed), <skipped>, <failure> (a wrong answer)
// or <error> (it could not give one). CI systems count each apart.
enum class JUnitOutcome { Passed, Skipped, Failure, Error };

struct StatusInfo {
    Status status;
    const char* name;        // in words: "not implemented" (results.json's "result", JUnit's type)
    const char* label;       // in one word, for a column: "TODO"
    const char* colour;      // the terminal's ANSI colour for the label
    const char* htmlClass;   // index.html's class, which picks its colour (report.css)
    const char* gradescope;  // Gradescope knows "passed" and "failed" only
    JUnitOutcome junit;
};

// In the order of Status.
inline constexpr StatusInfo kStatuses[] = {
    {Status::Passed, "passed", "PASS", "\033[32m", "pass", "passed", JUnitOutcome::Passed},
    {Status::Failed, "failed", "FAIL", "\033[31m", "fail", "failed", JUnitOutcome::Failure},
    {Status::NotImplemented, "not implemented", "TODO", "\033[33m", "todo", "failed", JUnitOutcome::Failure},
    {Status::Crashed, "crashed", "CRASH", "\033[31m", "crash", "failed", JUnitOutcome::Error},
    {Status::TimedOut, "timed out", "TIME", "\033[31m", "crash", "failed", JUnitOutcome::Error},
    {Status::Skipped, "skipped", "SKIP", "\033[36m", "skip", "failed", JUnitOutcome::Skipped},
    {Status::Error, "error", "ERROR", "\033[31m", "crash", "failed", JUnitOutcome::Error},
};

constexpr bool statusTableInOrder() {
    size_t i = 0;
    for (const StatusInfo& row : kStatuses) {
        if (static_cast<size_t>(row.status) != i++) return false;
    }
    return i == static_cast<size_t>(Status::Error) + 1;
}
static_assert(statusTableInOrder(), "kStatuses: one row per Status, in the enum's order");

constexpr const StatusInfo& statusInfo(Status status) { return kStatuses[static_cast<size_t>(status)]; }

// "passed", "failed", "not implemented", ...
constexpr const char* toString(Status status) { return statusInfo(status).name; }
// A result in one word: PASS, FAIL, TODO, CRASH, TIME, SKIP, ERROR.
constexpr const char* label(Status status) { return statusInfo(status).label; }

}  // namespace cg::grader
