// What the handouts, READMEs and stubs tell a reader holds in this tree:
// - each handout's points table is the rubric's (scripts/handout-points.py --check);
// - no file cites a Markdown file the repository does not have (a design document kept
//   elsewhere, say): a reader of the repository cannot open it;
// - every repository path they name exists, every build/<preset>/bin/<program> names a
//   preset's build folder and a program the build makes, every --preset names a preset,
//   every option a printed command passes is one its program takes, and every
//   `cg-grade --only` pattern matches a test of the rubric.
#include "test_support.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

namespace {

namespace fs = std::filesystem;

const fs::path kSource = CG_TEST_SOURCE_DIR;

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

// The files of the tree, relative to it: what git tracks or would track (untracked files
// that are not ignored included), or, outside a checkout, every file but the builds.
std::vector<std::string> treeFiles() {
    std::vector<std::string> files;
    const cg::test::CommandResult git = cg::test::run(
        "git -C " + cg::test::shellQuote(kSource.string()) + " ls-files --cached --others --exclude-standard");
    if (git.exitCode == 0) {
        for (const std::string& f : lines(git.output)) {
            if (!f.empty() && fs::is_regular_file(kSource / f)) files.push_back(f);
        }
        return files;
    }
    for (auto it = fs::recursive_directory_iterator(kSource); it != fs::recursive_directory_iterator(); ++it) {
        const std::string name = it->path().filename().string();
        if (it->is_directory() && (name == ".git" || name.rfind("build", 0) == 0)) {
            it.disable_recursion_pending();
        } else if (it->is_regular_file()) {
            files.push_back(fs::relative(it->path(), kSource).string());
        }
    }
    return files;
}

bool isText(const std::string& content) { return content.find('\0') == std::string::npos; }

// Spans that may hold a path or a command: in Markdown, `code spans`, indented code lines
// and link targets; in source files, the comments.
std::vector<std::pair<int, std::string>> snippets(const std::string& rel, const std::string& content) {
    std::vector<std::pair<int, std::string>> out;
    const bool markdown = rel.size() > 3 && rel.compare(rel.size() - 3, 3, ".md") == 0;
    static const std::regex span("`([^`]+)`"), link("\\]\\(([^)\\s]+)\\)");
    int number = 0;
    bool fenced = false;  // inside a ``` block
    for (const std::string& line : lines(content)) {
        ++number;
        if (markdown) {
            if (line.find("```") != std::string::npos) {
                fenced = !fenced;
                continue;
            }
            const bool indented = line.rfind("    ", 0) == 0 && line.find('|') == std::string::npos;
            if (fenced || indented) out.emplace_back(number, line);
            for (std::sregex_iterator m(line.begin(), line.end(), span), end; m != end; ++m) {
                out.emplace_back(number, (*m)[1].str());
            }
            for (std::sregex_iterator m(line.begin(), line.end(), link), end; m != end; ++m) {
                out.emplace_back(number, (*m)[1].str());
            }
        } else {
            const size_t comment = line.find("//");
            if (comment != std::string::npos) out.emplace_back(number, line.substr(comment + 2));
        }
    }
    return out;
}

// The words of a snippet, less quotes and punctuation around them. A word that ends in a
// colon is where a message points (`meshes/scenes/x.json: objects[2]...`), not a path,
// and so is a file:line: both are left out.
std::vector<std::string> words(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    static const std::regex location(".*:[0-9]+(:[0-9]+)?:?");
    for (std::string w; in >> w;) {
        if (w.back() == ':' || std::regex_match(w, location)) continue;
        while (!w.empty() && std::string("`'\"(").find(w.front()) != std::string::npos) w.erase(0, 1);
        while (!w.empty() && std::string("`'\"),;:.").find(w.back()) != std::string::npos) w.pop_back();
        if (!w.empty()) out.push_back(w);
    }
    return out;
}

// The build folders of CMakePresets.json's configure presets (build/<name>) and all
// preset names.
struct Presets {
    std::set<std::string> folders, names;
};

Presets presets() {
    Presets p;
    const nlohmann::json j = nlohmann::json::parse(cg::test::readText((kSource / "CMakePresets.json").string()));
    for (const char* kind : {"configurePresets", "buildPresets", "testPresets"}) {
        for (const auto& preset : j.value(kind, nlohmann::json::array())) {
            p.names.insert(preset.value("name", ""));
            const std::string dir = preset.value("binaryDir", "");
            const std::string prefix = "${sourceDir}/build/";
            if (dir.rfind(prefix, 0) == 0) p.folders.insert(dir.substr(prefix.size()));
        }
    }
    return p;
}

// The programs the build makes: every add_executable of the tree's CMake files.
std::set<std::string> programs(const std::vector<std::string>& files) {
    std::set<std::string> out;
    static const std::regex executable("add_executable\\(\\s*([A-Za-z0-9_.-]+)");
    for (const std::string& f : files) {
        if (fs::path(f).filename() != "CMakeLists.txt" && fs::path(f).extension() != ".cmake") continue;
        const std::string text = cg::test::readText((kSource / f).string());
        for (std::sregex_iterator m(text.begin(), text.end(), executable), end; m != end; ++m) out.insert((*m)[1].str());
    }
    return out;
}

// Where a relative path in a file may start: the tree, the file's folder, assignments/
// (the handouts name a1_vectors/vectors.cpp), and the include folders (cg/vectors.h).
std::vector<fs::path> bases(const std::string& rel) {
    return {kSource, (kSource / rel).parent_path(), kSource / "assignments", kSource / "assignments/include",
            kSource / "framework/include", kSource / "framework/shaders"};
}

// A repository path: one that starts in a folder of one of the bases. Paths a reader
// chooses (class-report/, /path/to/alice, ../release) and patterns are not checked.
bool checkablePath(const std::string& w, const std::vector<fs::path>& from) {
    if (w.find('/') == std::string::npos || w.find("://") != std::string::npos) return false;
    if (w.find_first_of("<>*?{}$|[]=") != std::string::npos) return false;
    if (w[0] == '/' || w.rfind("./", 0) == 0 || w.rfind("../", 0) == 0 || w[0] == '-') return false;
    const std::string first = w.substr(0, w.find('/'));
    if (first == "build") return false;
    return std::any_of(from.begin(), from.end(), [&](const fs::path& b) { return fs::is_directory(b / first); });
}

bool exists(const std::string& w, const std::vector<fs::path>& from) {
    std::string path = w;
    while (!path.empty() && path.back() == '/') path.pop_back();
    return std::any_of(from.begin(), from.end(), [&](const fs::path& b) { return fs::exists(b / path); });
}

// The help text of a program of this build (and of its subcommand), "" when the build has
// not made it.
std::string helpOf(const std::string& program, const std::string& subcommand) {
    static std::map<std::string, std::string> cache;
    const std::string key = program + " " + subcommand;
    if (cache.count(key)) return cache[key];
    const std::string path = cg::test::program(program);
    std::string help;
    if (fs::exists(path)) {
        help = cg::test::run(cg::test::shellQuote(path) + (subcommand.empty() ? "" : " " + subcommand) + " --help").output;
    }
    return cache[key] = help;
}

bool helpHasOption(const std::string& help, const std::string& option) {
    const std::regex re("(^|[\\s,])" + std::regex_replace(option, std::regex("[.^$|()\\[\\]{}*+?\\\\]"), "\\$&") +
                        "([\\s,=]|$)");
    return std::regex_search(help, re);
}

// The files whose paths and commands a reader follows.
bool followed(const std::string& rel) {
    static const std::regex re(
        "^(README\\.md|assignments/.*\\.(md|cpp|h|glsl|vert|frag)|framework/shaders/cg/README\\.md|meshes/.*README\\.md)$");
    return std::regex_match(rel, re);
}

}  // namespace

TEST_CASE("Each handout's points table is the one scripts/handout-points.py makes from the rubric") {
    const cg::test::CommandResult r =
        cg::test::run("python3 " + cg::test::shellQuote((kSource / "scripts/handout-points.py").string()) + " --check");
    INFO(r.output);
    INFO("a handout's table of points is stale: run scripts/handout-points.py and commit the handouts");
    CHECK(r.exitCode == 0);
}

TEST_CASE("No file of the tree cites a Markdown file the repository does not have") {
    const std::vector<std::string> files = treeFiles();
    REQUIRE(!files.empty());
    std::set<std::string> names;  // the Markdown files there are, by name
    for (const std::string& f : files) names.insert(fs::path(f).filename().string());
    // Spelled in two pieces so that this file does not cite them itself.
    const std::vector<std::string> outside = {std::string("../") + "shared", std::string("DESIGN") + ".md"};
    static const std::regex markdownName("[A-Za-z0-9_-]+\\.md\\b");
    for (const std::string& f : files) {
        const std::string content = cg::test::readText((kSource / f).string());
        if (!isText(content)) continue;
        int number = 0;
        for (const std::string& line : lines(content)) {
            ++number;
            for (const std::string& needle : outside) {
                if (line.find(needle) != std::string::npos) {
                    FAIL_CHECK(f << ":" << number << " cites " << needle
                                 << ", which is not in the repository; say the rule it stands for, or name a file "
                                    "that is (a contract header, a handout, README.md): "
                                 << line);
                }
            }
            for (std::sregex_iterator m(line.begin(), line.end(), markdownName), end; m != end; ++m) {
                const std::string name = m->str();
                if (!names.count(name) && name != std::string("DESIGN") + ".md") {
                    FAIL_CHECK(f << ":" << number << " cites " << name
                                 << ", which no file of the repository is; name one that exists: " << line);
                }
            }
        }
    }
}

TEST_CASE("Every path, program, preset, option and --only pattern the handouts, READMEs and stubs print exists") {
    const std::vector<std::string> files = treeFiles();
    const Presets known = presets();
    const std::set<std::string> made = programs(files);
    REQUIRE(known.folders.count("student"));
    REQUIRE(made.count("cg-grade"));
    static const std::regex programPath("^build/(?:(.*)/)?bin/([A-Za-z0-9_.-]+)$");
    int followedFiles = 0, checkedPaths = 0, checkedOptions = 0;
    std::set<std::string> unbuilt;
    for (const std::string& f : files) {
        if (!followed(f)) continue;
        ++followedFiles;
        const std::vector<fs::path> from = bases(f);
        for (const auto& [number, snippet] : snippets(f, cg::test::readText((kSource / f).string()))) {
            const std::vector<std::string> w = words(snippet);
            std::string program, subcommand;  // the command this snippet runs, once named
            for (size_t i = 0; i < w.size(); ++i) {
                if (w[i] == "#" || w[i] == "&&" || w[i] == "|" || w[i] == ";") program.clear();
                std::smatch m;
                if (std::regex_match(w[i], m, programPath)) {
                    const std::string folder = m[1].str(), name = m[2].str();
                    if (!known.folders.count(folder)) {
                        FAIL_CHECK(f << ":" << number << ": " << w[i] << ": no preset of CMakePresets.json builds into build/"
                                     << folder << (folder.empty() ? "" : "/")
                                     << " (the student build's programs are in build/student/bin/)");
                    }
                    if (!made.count(name)) FAIL_CHECK(f << ":" << number << ": " << w[i] << ": the build makes no program " << name);
                    program = name;
                    subcommand = i + 1 < w.size() && std::regex_match(w[i + 1], std::regex("[a-z]+")) ? w[i + 1] : "";
                    continue;
                }
                if (w[i] == "--preset" && i + 1 < w.size()) {
                    if (!known.names.count(w[i + 1])) FAIL_CHECK(f << ":" << number << ": no preset " << w[i + 1] << " in CMakePresets.json");
                }
                if (checkablePath(w[i], from)) {
                    ++checkedPaths;
                    if (!exists(w[i], from)) FAIL_CHECK(f << ":" << number << ": " << w[i] << " does not exist in the repository");
                }
                if (program.empty() || w[i].size() < 2 || w[i][0] != '-' || w[i] == "--") continue;
                const std::string option = w[i].substr(0, w[i].find('='));
                const std::string help = helpOf(program, subcommand);
                if (help.empty()) {
                    unbuilt.insert(program);
                    continue;
                }
                ++checkedOptions;
                if (!helpHasOption(help, option)) {
                    FAIL_CHECK(f << ":" << number << ": " << program << (subcommand.empty() ? "" : " " + subcommand)
                                 << " has no option " << option << " (see its --help)");
                }
                if (program == "cg-grade" && option == "--only" && i + 1 < w.size()) {
                    const cg::test::CommandResult list = cg::test::run(
                        cg::test::shellQuote(cg::test::program("cg-grade")) + " --list --only " + cg::test::shellQuote(w[i + 1]));
                    if (list.exitCode != 0) {
                        FAIL_CHECK(f << ":" << number << ": cg-grade --only " << w[i + 1] << " matches no test of grader/rubric.json:\n"
                                     << list.output.substr(0, 400));
                    }
                }
            }
        }
    }
    for (const std::string& p : unbuilt) WARN(p << " is not built here: the options printed for it were not checked");
    INFO(followedFiles << " files, " << checkedPaths << " paths, " << checkedOptions << " options checked");
    CHECK(followedFiles >= 10);
    CHECK(checkedPaths >= 20);
    CHECK(checkedOptions >= 10);
}
