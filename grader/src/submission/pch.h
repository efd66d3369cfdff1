#pragma once
// Precompiled headers for the caged build of a submission (build_main.cpp), made once per
// grader build by cg-cage-pch (pch_main.cpp).
//
// Most of a student file's compile time is the parse of the headers it starts with
// (GLM, the contract): about 0.4 s of CPU for each of the four files, more than the
// student's own code. A submission's file that begins with exactly the #include lines of
// a stub (or of a solution) is compiled with `-include <prefix>.h`, whose .gch holds
// those same headers already parsed. The file's own #include lines then find their
// headers already included (#pragma once, include guards) and the compiler is in the
// same state at the file's first declaration as without the PCH: the objects are the
// same bytes (the debug information aside), which tests/test_cage.cpp checks.
//
// A prefix is used only where it is exact: the file's text up to the last of the
// prefix's #include lines holds nothing but those lines, in that order, blank lines
// and comments (no macro, no pragma, no line splice), so no definition of the student's
// can come before a header that the PCH has already parsed. Anything else compiles as
// before, without one. A PCH that GCC rejects (other flags, another compiler) falls back
// on the prefix header's text, which includes the same headers: slower, never
// different. A compile with a PCH that fails is run again without it, so that a compile
// error's messages are the same as before, word for word.
//
// The stubs themselves are compiled once per build in the same way: a student file
// that is its stub byte for byte (not handed in, or not begun: most of them early in
// the term) is linked from that object, the object its compile would make.
#include "cg/runtime_config.h"

#include <string>
#include <utility>
#include <vector>

namespace cg::grader {

// How the cage compiles a submission: this build's compiler and its module flags, and
// the glue objects to link (the "cage" entry of cg-config.json).
struct Toolchain {
    std::string cxx;
    std::vector<std::string> flags;
    std::vector<std::string> glueObjects;
};
Toolchain toolchainOf(const cg::RuntimeConfig& config);

// The headers a source file's text begins with, each as written between its delimiters
// ("\"cg/brdf.h\"", "<glm/glm.hpp>"), up to the first line that is not an #include,
// blank or a comment; a line that ends in a backslash (a splice) ends it too.
std::vector<std::string> leadingIncludes(const std::string& text);

struct PchPrefix {
    std::vector<std::string> includes;  // as leadingIncludes() spells them
    std::string header;                 // the prefix header (absolute); its .gch beside it
};

// The PCHs of one grader build, from <dir>/manifest.json (written by preparePchs).
class PchSet {
public:
    // Loads and checks the set against this toolchain and the contract headers staged
    // for this submission (`stagedInclude`: OUT/src/include): the same compiler and
    // flags, the same contract headers byte for byte, and every file the PCHs were made
    // from (the system's headers too) unchanged since. Never throws: a set that is
    // missing or out of date is empty, and `problem()` says why.
    static PchSet load(const std::string& dir, const Toolchain& toolchain, const std::string& stagedInclude);

    bool empty() const { return prefixes_.empty(); }
    const std::string& problem() const { return problem_; }
    const std::string& dir() const { return dir_; }
    // The longest prefix whose includes are the first ones of `includes`, or null.
    const PchPrefix* match(const std::vector<std::string>& includes) const;
    // The stub's object, compiled once per build as the cage would compile it, when the
    // student file `rel` holds the stub's text byte for byte (a file not handed in, or
    // not begun); "" otherwise.
    std::string stubObject(const std::string& rel, const std::string& text) const;

private:
    std::string dir_;
    std::vector<PchPrefix> prefixes_;
    struct Stub {
        std::string file, source, object;
    };
    std::vector<Stub> stubs_;
    std::string problem_;
};

// Writes the prefix headers of `sources` (the stubs' and the solutions' student .cpp
// files: trusted text, never a submission's) into `dir`, with a copy of the contract
// headers (`contractInclude`/cg), compiles each into its .gch with the toolchain, also
// compiles each of `stubs` (student file -> the stub's path) into its object there, and
// writes manifest.json last. Throws cg::Error when a compile fails.
void preparePchs(const std::string& dir, const Toolchain& toolchain, const std::vector<std::string>& sources,
                 const std::vector<std::pair<std::string, std::string>>& stubs, const std::string& contractInclude);

}  // namespace cg::grader
