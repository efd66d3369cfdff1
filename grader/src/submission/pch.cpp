#include "submission/pch.h"

#include "cg/error.h"
#include "cg/json_util.h"
#include "worker/child.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/stat.h>

namespace cg::grader {

namespace fs = std::filesystem;

Toolchain toolchainOf(const cg::RuntimeConfig& config) {
    const nlohmann::json document = cg::json::parseFile(config.configPath);
    if (!document.contains("cage")) {
        throw cg::Error(config.configPath + ": has no \"cage\" entry; reconfigure the build (cmake -S . -B <build>)");
    }
    const nlohmann::json& cage = document["cage"];
    Toolchain t;
    t.cxx = cage.at("cxx").get<std::string>();
    for (const auto& f : cage.at("flags")) {
        if (!f.get<std::string>().empty()) t.flags.push_back(f.get<std::string>());
    }
    for (const auto& o : cage.at("glue_objects")) t.glueObjects.push_back(o.get<std::string>());
    return t;
}

namespace {

bool blank(char c) { return c == ' ' || c == '\t'; }

std::string trimmed(const std::string& s) {
    size_t b = 0, e = s.size();
    while (b < e && blank(s[b])) ++b;
    while (e > b && blank(s[e - 1])) --e;
    return s.substr(b, e - b);
}

// "#include <x>" or "# include \"x\"", optionally followed by a // comment: the header as
// written with its delimiters, or "" for any other line. A name holding what could start
// a comment, a quote or a backslash is not taken (the compiler reads a header name by
// rules of its own there).
std::string includeOf(const std::string& line) {
    size_t at = 0;
    if (at >= line.size() || line[at] != '#') return "";
    ++at;
    while (at < line.size() && blank(line[at])) ++at;
    if (line.compare(at, 7, "include") != 0) return "";
    at += 7;
    while (at < line.size() && blank(line[at])) ++at;
    if (at >= line.size() || (line[at] != '"' && line[at] != '<')) return "";
    const char close = line[at] == '"' ? '"' : '>';
    const size_t end = line.find(close, at + 1);
    if (end == std::string::npos || end == at + 1) return "";
    const std::string name = line.substr(at, end + 1 - at);
    const std::string inner = name.substr(1, name.size() - 2);
    for (const char* bad : {"/*", "//", "\"", "<", ">", "\\", "'"}) {
        if (inner.find(bad) != std::string::npos) return "";
    }
    const std::string rest = trimmed(line.substr(end + 1));
    if (!rest.empty() && rest.rfind("//", 0) != 0) return "";
    return name;
}

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw cg::Error(path + ": cannot read");
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeFile(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw cg::Error(path.string() + ": cannot write");
}

// The contract headers of a folder (<include>/cg/*.h), by name, with their text.
std::vector<std::pair<std::string, std::string>> contractHeaders(const fs::path& include) {
    std::vector<std::pair<std::string, std::string>> headers;
    for (const auto& entry : fs::directory_iterator(include / "cg")) {
        if (entry.is_regular_file()) headers.emplace_back(entry.path().filename().string(), readFile(entry.path().string()));
    }
    std::sort(headers.begin(), headers.end());
    return headers;
}

// The files a make-style dependency file lists (the compiler's -MD output), the target
// left out.
std::vector<std::string> dependencies(const std::string& text) {
    std::vector<std::string> files;
    std::string word;
    bool target = true;
    auto flush = [&] {
        if (word.empty()) return;
        if (target) {
            if (word.back() == ':') target = false;
        } else {
            files.push_back(word);
        }
        word.clear();
    };
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\\' && i + 1 < text.size() && text[i + 1] == '\n') {
            ++i;
            flush();
        } else if (c == '\\' && i + 1 < text.size() && text[i + 1] == ' ') {
            word += ' ';
            ++i;
        } else if (c == ' ' || c == '\t' || c == '\n') {
            flush();
        } else {
            word += c;
        }
    }
    flush();
    return files;
}

// A file's identity for the staleness check: its size and modification time.
nlohmann::json stamp(const std::string& path) {
    struct stat st {};
    if (stat(path.c_str(), &st) != 0) throw cg::Error(path + ": cannot stat");
    return {{"path", path},
            {"size", static_cast<long long>(st.st_size)},
            {"mtime_ns", static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec}};
}

}  // namespace

std::vector<std::string> leadingIncludes(const std::string& text) {
    std::vector<std::string> includes;
    bool inComment = false;  // inside a /* */ comment that began at the start of a line
    size_t at = 0;
    while (at < text.size()) {
        size_t end = text.find('\n', at);
        if (end == std::string::npos) end = text.size();
        std::string line = text.substr(at, end - at);
        at = end + 1;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        // A splice (backslash, then spaces, then the line's end) joins lines before
        // comments are seen, and "??/" was one as a trigraph: stop before either.
        const std::string t = trimmed(line);
        if ((!t.empty() && t.back() == '\\') || line.find("?\?/") != std::string::npos) break;
        if (inComment) {
            const size_t close = line.find("*/");
            if (close == std::string::npos) continue;
            // A block comment must end its line: code after it ends the prefix.
            if (!trimmed(line.substr(close + 2)).empty()) break;
            inComment = false;
            continue;
        }
        if (t.empty() || t.rfind("//", 0) == 0) continue;
        if (t.rfind("/*", 0) == 0) {
            const size_t close = t.find("*/", 2);
            if (close == std::string::npos) {
                inComment = true;
                continue;
            }
            if (!trimmed(t.substr(close + 2)).empty()) break;
            continue;
        }
        const std::string name = includeOf(t);
        if (name.empty()) break;
        includes.push_back(name);
    }
    return includes;
}

std::string PchSet::stubObject(const std::string& rel, const std::string& text) const {
    for (const Stub& stub : stubs_) {
        if (stub.file == rel) return readFile(stub.source) == text ? stub.object : "";
    }
    return "";
}

const PchPrefix* PchSet::match(const std::vector<std::string>& includes) const {
    const PchPrefix* best = nullptr;
    for (const PchPrefix& p : prefixes_) {
        if (p.includes.size() > includes.size() || !std::equal(p.includes.begin(), p.includes.end(), includes.begin())) {
            continue;
        }
        if (!best || p.includes.size() > best->includes.size()) best = &p;
    }
    return best;
}

PchSet PchSet::load(const std::string& dir, const Toolchain& toolchain, const std::string& stagedInclude) {
    PchSet set;
    set.dir_ = dir;
    const std::string manifestPath = dir + "/manifest.json";
    if (!fs::exists(manifestPath)) {
        set.problem_ = manifestPath + " is missing (build the target cg_cage_pch)";
        return set;
    }
    try {
        const nlohmann::json m = cg::json::parseFile(manifestPath);
        if (m.contains("problem")) {
            set.problem_ = "cg-cage-pch could not make them: " + m["problem"].get<std::string>();
            return set;
        }
        if (m.at("cxx") != toolchain.cxx || m.at("flags") != nlohmann::json(toolchain.flags)) {
            set.problem_ = "they were made with another compiler or other flags than this build's";
            return set;
        }
        if (contractHeaders(fs::path(dir) / "include") != contractHeaders(stagedInclude)) {
            set.problem_ = "the contract headers changed since they were made";
            return set;
        }
        for (const auto& input : m.at("inputs")) {
            const std::string path = input.at("path");
            struct stat st {};
            if (stat(path.c_str(), &st) != 0 || st.st_size != input.at("size").get<long long>() ||
                static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec !=
                    input.at("mtime_ns").get<long long>()) {
                set.problem_ = path + " changed since they were made";
                return set;
            }
        }
        for (const auto& stub : m.value("stubs", nlohmann::json::array())) {
            set.stubs_.push_back({stub.at("file").get<std::string>(), dir + "/" + stub.at("source").get<std::string>(),
                                  dir + "/" + stub.at("object").get<std::string>()});
        }
        for (const auto& p : m.at("prefixes")) {
            PchPrefix prefix;
            prefix.includes = p.at("includes").get<std::vector<std::string>>();
            prefix.header = dir + "/" + p.at("header").get<std::string>();
            set.prefixes_.push_back(std::move(prefix));
        }
    } catch (const std::exception& e) {
        set.prefixes_.clear();
        set.problem_ = manifestPath + ": " + e.what();
    }
    return set;
}

void preparePchs(const std::string& dirArg, const Toolchain& toolchain, const std::vector<std::string>& sources,
                 const std::vector<std::pair<std::string, std::string>>& stubs, const std::string& contractInclude) {
    const fs::path dir = fs::absolute(dirArg).lexically_normal();
    // Made beside and renamed into place, so that a build running meanwhile finds the
    // old set, none, or the new one whole (none: it compiles without, as before).
    const fs::path fresh = dir.string() + ".new";
    fs::remove_all(fresh);
    fs::create_directories(fresh / "include" / "cg");
    std::vector<std::string> contract;
    for (const auto& [name, text] : contractHeaders(contractInclude)) {
        writeFile(fresh / "include" / "cg" / name, text);
        contract.push_back(name);
    }
    // Each distinct prefix once. A quoted include other than a contract header is
    // looked for next to the including file first, which differs between the prefix
    // header and the student's file: a prefix stops before one.
    std::vector<std::vector<std::string>> prefixes;
    for (const std::string& source : sources) {
        std::vector<std::string> includes;
        for (const std::string& name : leadingIncludes(readFile(source))) {
            if (name[0] == '"' && (name.rfind("\"cg/", 0) != 0 ||
                                   std::find(contract.begin(), contract.end(), name.substr(4, name.size() - 5)) ==
                                       contract.end())) {
                break;
            }
            includes.push_back(name);
        }
        if (!includes.empty() && std::find(prefixes.begin(), prefixes.end(), includes) == prefixes.end()) {
            prefixes.push_back(includes);
        }
    }
    nlohmann::json manifest = {{"cxx", toolchain.cxx},
                               {"flags", toolchain.flags},
                               {"prefixes", nlohmann::json::array()},
                               {"stubs", nlohmann::json::array()},
                               {"inputs", nlohmann::json::array()}};
    std::vector<std::string> inputs, outputs;
    // Compiled as the cage compiles a student file: from a folder that holds the
    // contract headers as include/cg, with the same flags and environment; every file
    // the compiler read goes to the manifest's inputs.
    auto compile = [&](const std::vector<std::string>& args, const std::string& output, const std::string& what) {
        ChildSpec spec;
        spec.argv = {"/usr/bin/env", "-C", fresh.string(), "--", toolchain.cxx};
        spec.argv.insert(spec.argv.end(), toolchain.flags.begin(), toolchain.flags.end());
        spec.argv.push_back("-Iinclude");
        spec.argv.insert(spec.argv.end(), args.begin(), args.end());
        spec.argv.insert(spec.argv.end(), {"-o", output, "-MD", "-MF", output + ".d"});
        spec.onlyThisEnvironment = true;
        spec.environment = {"PATH=/usr/bin:/bin", "LC_ALL=C"};
        spec.timeoutSeconds = 300.0;
        spec.limits.fileSizeMiB = 1024.0;
        spec.limits.addressSpaceMiB = 8192.0;
        spec.limits.cpuSeconds = 300.0;
        const ChildResult r = runChild(spec);
        if (r.outcome != ChildResult::Outcome::Exited || r.exitCode != 0) {
            throw cg::Error("cannot compile " + what + ": " + r.describe(spec.timeoutSeconds) + "\n" + r.output);
        }
        for (const std::string& dep : dependencies(readFile((fresh / (output + ".d")).string()))) {
            const fs::path p = (fs::path(dep).is_absolute() ? fs::path(dep) : fresh / dep).lexically_normal();
            // The folder's own files are checked where they will lie, after the rename.
            const std::string shown = p.string().rfind(fresh.string() + "/", 0) == 0
                                          ? (dir / p.lexically_relative(fresh)).string()
                                          : p.string();
            if (std::find(inputs.begin(), inputs.end(), shown) == inputs.end()) inputs.push_back(shown);
        }
        fs::remove(fresh / (output + ".d"));
        outputs.push_back((dir / output).string());
    };
    for (size_t i = 0; i < prefixes.size(); ++i) {
        const std::string header = "prefix-" + std::to_string(i) + ".h";
        std::string text = "// Made by cg-cage-pch: the first #include lines of a stub or solution.\n";
        for (const std::string& name : prefixes[i]) text += "#include " + name + "\n";
        writeFile(fresh / header, text);
        compile({"-x", "c++-header", header}, header + ".gch", text);
        manifest["prefixes"].push_back({{"includes", prefixes[i]}, {"header", header}});
    }
    // The stubs at their own paths (a1_vectors/vectors.cpp), as staged: __FILE__ in
    // their CG_TODOs names the same file as in a submission's build.
    for (const auto& [rel, path] : stubs) {
        fs::create_directories((fresh / rel).parent_path());
        writeFile(fresh / rel, readFile(path));
        const std::string object = (fs::path(rel).parent_path() / (fs::path(rel).stem().string() + ".o")).string();
        compile({"-c", rel}, object, "the stub " + rel);
        manifest["stubs"].push_back({{"file", rel}, {"source", rel}, {"object", object}});
    }
    fs::remove_all(dir);
    fs::rename(fresh, dir);
    // Stamps after the rename (a rename keeps them, but the folder's own files are named
    // at their final paths), its outputs too: a set rebuilt under a running grade is
    // never mixed with the manifest of another.
    for (const std::string& input : inputs) manifest["inputs"].push_back(stamp(input));
    for (const std::string& output : outputs) manifest["inputs"].push_back(stamp(output));
    writeFile(dir / "manifest.json.tmp", manifest.dump(2) + "\n");
    fs::rename(dir / "manifest.json.tmp", dir / "manifest.json");
}

}  // namespace cg::grader
