#pragma once
// Staging a submission for its caged build (build_main.cpp): the files a student edits
// (assignments/student-files.txt) are copied from the submission into a private folder,
// regular files only. Nothing on the way is followed or opened that is not a plain file
// or folder: a symbolic link (to a file or a folder), a FIFO (which would block the
// reader), a socket or a device is refused by name, and so is a file over the size
// limit or one that is not text. A refused or missing file is replaced by its stub, so
// that the rest of the submission is still built and graded.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace cg::grader {

struct StageLimits {
    size_t maxFileBytes = 1u << 20;   // one student file
    size_t maxTotalBytes = 4u << 20;  // all of them
};

struct StageReport {
    // Per student file (relative path): "submitted", "missing: the stub", or
    // "refused: <why>: the stub".
    std::vector<std::pair<std::string, std::string>> files;
    std::vector<std::string> notes;  // one sentence each, for the student
    size_t bytes = 0;                // taken from the submission
};

// Copies each of `wanted` from `submission` (or the stub from `stubs`) to `dest`, which
// must be empty or missing; also copies the contract headers (`contractInclude`/cg/*.h)
// to `dest`/include/cg. Throws cg::Error when `dest` cannot be written (the grader's
// trouble, not the submission's).
StageReport stageSubmission(const std::string& submission, const std::string& stubs,
                            const std::string& contractInclude, const std::vector<std::string>& wanted,
                            const std::string& dest, const StageLimits& limits);

}  // namespace cg::grader
