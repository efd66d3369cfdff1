// libFuzzer target: cg::MeasuredBrdf::load on arbitrary bytes, written to a temporary file
// (the loader reads files). Every input must give a table whose stored nodes are finite
// and non-negative and whose i > j half is NaN, or a cg::Error that starts with the file's
// name; anything else (a crash, a huge allocation for a tiny file, an exception of another
// type) is a finding.
#include "cg/brdf_table.h"
#include "cg/error.h"
#include "fuzz_file.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

namespace {

constexpr const char* kName = "fuzz_brdf";

[[noreturn]] void broken(const char* what) { cg::fuzz::broken(kName, what); }

const std::string& tempFile() { return cg::fuzz::inputFile("brdf", "cgbrdf"); }

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    tempFile();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string& path = tempFile();
    cg::fuzz::writeInput(kName, path, data, size);
    cg::MeasuredBrdf table;
    try {
        table = cg::MeasuredBrdf::load(path);
    } catch (const cg::Error& e) {
        if (std::string(e.what()).rfind(cg::displayPath(path), 0) != 0) broken("a cg::Error that does not start with the path");
        return 0;
    }
    const int n = table.thetaCount(), p = table.phiCount();
    if (n < 2 || p < 2) broken("a table of fewer than 2 nodes per axis");
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            for (int k = 0; k < p; ++k) {
                const glm::vec3 v = table.value(i, j, k);
                const bool stored = i <= j;
                for (int c = 0; c < 3; ++c) {
                    if (stored && !(std::isfinite(v[c]) && v[c] >= 0.0f)) broken("a stored node that is not finite and >= 0");
                    if (!stored && !std::isnan(v[c])) broken("an i > j node that is not NaN");
                }
            }
        }
    }
    return 0;
}
