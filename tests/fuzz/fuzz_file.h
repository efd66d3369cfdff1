#pragma once
// What the file-reading fuzzers share: a finding is reported by name and aborts (so
// libFuzzer keeps the input), and each input is written to one temporary file, since the
// loaders read files and have no in-memory entry point.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace cg::fuzz {

[[noreturn]] inline void broken(const char* fuzzer, const char* what) {
    std::fprintf(stderr, "%s: %s\n", fuzzer, what);
    std::abort();
}

// A fresh folder per process: "<tmp>/cg-fuzz-<name>-XXXXXX".
inline std::string temporaryFolder(const char* name) {
    std::string pattern = (std::filesystem::temp_directory_path() / ("cg-fuzz-" + std::string(name) + "-XXXXXX")).string();
    if (!mkdtemp(pattern.data())) broken(name, "cannot make a temporary folder");
    return pattern;
}

// The one input file of this fuzzer process, "<fresh folder>/input.<extension>" (made on
// the first call: LLVMFuzzerInitialize makes it, before the first input).
inline const std::string& inputFile(const char* name, const char* extension) {
    static const std::string path = temporaryFolder(name) + "/input." + extension;
    return path;
}

// Writes the input to `path`, whole.
inline void writeInput(const char* fuzzer, const std::string& path, const uint8_t* data, size_t size) {
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (!file) broken(fuzzer, "cannot write the temporary file");
    if (size && std::fwrite(data, 1, size, file) != size) broken(fuzzer, "cannot write the temporary file");
    std::fclose(file);
}

}  // namespace cg::fuzz
