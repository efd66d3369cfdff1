#include "rubric/rubric.h"

#include <fnmatch.h>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <set>

#include "cg/error.h"
#include "cg/fit.h"
#include "cg/json_util.h"
#include "probes/probes.h"

namespace cg::grader {

namespace fs = std::filesystem;

Rubric loadRubric(const std::string& path, const std::string& sourceDir) {
    const nlohmann::json document = json::parseFile(path);
    const json::Node root(document, path);
    root.allowKeys({"title", "defaults", "tests", "comment"});
    Rubric rubric;
    rubric.path = path;
    rubric.title = root.string("title", "Assignments");
    rubric.referenceDir = (fs::path(path).parent_path() / "references").string();

    RubricTest defaults;
    if (root.has("defaults")) {
        const json::Node d = root.get("defaults");
        d.allowKeys({"timeout_s", "visibility"});
        defaults.timeoutSeconds = d.number("timeout_s", defaults.timeoutSeconds, 0.1, 3600);
        defaults.visibility = d.string("visibility", defaults.visibility);
    }

    static const std::regex idPattern(R"(^[A-Za-z0-9][A-Za-z0-9_.-]*$)");
    static const std::set<std::string> visibilities = {"visible", "hidden", "after_due_date",
                                                       "after_published"};
    std::set<std::string> ids;
    const json::Node tests = root.get("tests");
    for (size_t i = 0; i < tests.size(); ++i) {
        const json::Node node = tests[i];
        RubricTest t = defaults;
        try {
            // The id first, so that an error further on can still name its test.
            const json::Node id = node.get("id");
            t.id = id.string();
            if (!std::regex_match(t.id, idPattern))
                id.error("ids use letters, digits, '.', '_' and '-' only");
            if (!ids.insert(t.id).second) {
                t.id.clear();  // the first test of that id keeps it
                id.error("the id \"" + id.string() + "\" is used twice");
            }
            node.allowKeys({"id", "name", "assignment", "tasks", "kind", "points", "timeout_s", "visibility",
                            "tolerance", "function", "inputs", "count", "seed", "scene", "path", "comment",
                            "language", "reference", "property", "expect", "model"});
            t.name = node.string("name", t.id);
            t.assignment = node.string("assignment", t.id.substr(0, t.id.find_first_of("T.")));
            if (node.has("tasks")) {
                const json::Node tasks = node.get("tasks");
                for (size_t k = 0; k < tasks.size(); ++k) t.tasks.push_back(tasks[k].string());
            }
            t.points = node.get("points").number(0.0, 1e6);
            t.timeoutSeconds = node.number("timeout_s", t.timeoutSeconds, 0.1, 3600);
            if (node.has("visibility")) {
                t.visibility = node.get("visibility").string();
                if (!visibilities.count(t.visibility)) {
                    node.get("visibility")
                        .error("expected visible, hidden, after_due_date or after_published");
                }
            }
            const std::string kind = node.get("kind").string();
            json::Node tolerance = node.has("tolerance") ? node.get("tolerance") : node;
            if (node.has("tolerance")) tolerance.allowKeys({"rel", "abs", "flip_mean", "rmse"});
            if (kind == "numeric" || kind == "property") {
            t.kind = kind == "numeric" ? TestKind::Numeric : TestKind::Property;
            const json::Node function = node.get("function");
            t.function = function.string();
            const Probe* probe = nullptr;
            try {
                probe = &findProbe(t.function);
            } catch (const Error& e) {
                function.error(e.what());
            }
            t.language = node.string("language", "cpp");
            if (t.language != "cpp" && t.language != "glsl") node.get("language").error("expected \"cpp\" or \"glsl\"");
            if (t.language == "glsl" && probe->glslFile.empty()) {
                node.get("language").error(t.function + " has no GLSL version in the contract");
            }
            if (t.tasks.empty()) t.tasks.push_back(t.language == "glsl" ? probe->glslTask : probe->task);
            if (node.has("tolerance")) {
                t.tolerance.rel = tolerance.number("rel", t.tolerance.rel, 0.0, 1.0);
                t.tolerance.abs = tolerance.number("abs", t.tolerance.abs, 0.0, 1e6);
            }
            if (t.kind == TestKind::Property) {
                t.property = node.get("property").string();
                const std::string expect = node.string("expect", "holds");
                if (expect != "holds" && expect != "violated") node.get("expect").error("expected \"holds\" or \"violated\"");
                t.expectHolds = expect == "holds";
                t.seed = static_cast<uint64_t>(node.integer("seed", 1, 0, 2147483647));
                t.count = node.integer("count", 0, 0, 1000000);
            } else {
                t.referenceOf = node.string("reference", "");
                if (t.referenceOf.empty()) {
                    const json::Node inputs = node.get("inputs");
                    t.inputs = inputs.string();
                    if (t.inputs == "random") {
                        t.count = node.get("count").integer(1, 1000000);
                        t.seed = static_cast<uint64_t>(node.integer("seed", 1, 0, 2147483647));
                    } else if (t.inputs != "extreme") {
                        inputs.error("expected \"random\" or \"extreme\"");
                    }
                }
                const std::string source = t.referenceOf.empty() ? t.id : t.referenceOf;
                t.reference = (fs::path(rubric.referenceDir) / (source + ".json")).string();
            }
        } else if (kind == "image") {
                t.kind = TestKind::Image;
                const json::Node scene = node.get("scene");
                t.scene = (fs::path(sourceDir) / scene.string()).lexically_normal().string();
                t.path = node.string("path", t.path);
                if (t.path != "gl" && t.path != "software")
                    node.get("path").error("expected \"gl\" or \"software\"");
                if (node.has("tolerance")) {
                    t.tolerance.flipMean = tolerance.number("flip_mean", t.tolerance.flipMean, 0.0, 1.0);
                    t.tolerance.rmse = tolerance.number("rmse", t.tolerance.rmse, 0.0, 1.0);
                }
                t.reference = (fs::path(rubric.referenceDir) / (t.id + ".png")).string();
            } else if (kind == "fit") {
                // A model fitted to the built-in table with the submission's fitResidual
                // (grader/src/kinds/fit_test.cpp); scored against the solution's fit.
                t.kind = TestKind::Fit;
                t.function = "fitResidual";
                const json::Node model = node.get("model");
                t.model = model.string();
                try {
                    (void)parseFitModel(t.model);
                } catch (const Error& e) {
                    model.error(e.what());
                }
                if (t.tasks.empty()) t.tasks.push_back("A4T2");
                if (node.has("tolerance")) {
                    t.tolerance.rel = tolerance.number("rel", t.tolerance.rel, 0.0, 1.0);
                    t.tolerance.abs = tolerance.number("abs", t.tolerance.abs, 0.0, 1e6);
                }
                t.reference = (fs::path(rubric.referenceDir) / (t.id + ".json")).string();
            } else {
                node.get("kind").error("expected \"numeric\", \"property\", \"image\" or \"fit\"");
            }
        } catch (const Error& e) {
            // One bad entry costs only its own test: it is reported, the others run.
            if (t.id.empty() || !std::regex_match(t.id, idPattern))
                t.id = "rubric.tests[" + std::to_string(i) + "]";
            t.problem = e.what();
        }
        rubric.tests.push_back(std::move(t));
    }
    // A test that shares another's reference also shares its kind of inputs.
    for (RubricTest& t : rubric.tests) {
        if (t.referenceOf.empty() || !t.problem.empty()) continue;
        const RubricTest* source = nullptr;
        for (const RubricTest& other : rubric.tests) {
            if (other.id == t.referenceOf && other.referenceOf.empty()) source = &other;
        }
        if (!source || source->function != t.function) {
            t.problem = path + ": test " + t.id + ": \"reference\": no numeric test \"" + t.referenceOf +
                        "\" of " + t.function + " with a reference of its own";
            continue;
        }
        t.inputs = source->inputs;
        t.count = source->count;
        t.seed = source->seed;
    }
    return rubric;
}

std::vector<const RubricTest*> Rubric::select(const std::string& patterns) const {
    std::vector<std::string> list;
    size_t start = 0;
    while (start <= patterns.size()) {
        const size_t comma = patterns.find(',', start);
        std::string p =
            patterns.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        p.erase(0, p.find_first_not_of(' '));
        p.erase(p.find_last_not_of(' ') + 1);
        if (!p.empty()) list.push_back(p);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    std::vector<const RubricTest*> chosen;
    std::vector<bool> used(list.size(), false);
    for (const RubricTest& t : tests) {
        bool match = list.empty();
        for (size_t i = 0; i < list.size(); ++i) {
            const std::string& p = list[i];
            const bool isGlob = p.find_first_of("*?[") != std::string::npos;
            // A prefix ends where a number ends: A2T1 is not a prefix of A2T10.
            const auto isDigit = [](char c) { return c >= '0' && c <= '9'; };
            const bool cutsNumber = !isGlob && !p.empty() && t.id.size() > p.size() && isDigit(p.back()) &&
                                    isDigit(t.id[p.size()]);
            const std::string glob = isGlob ? p : p + "*";
            if (!cutsNumber && fnmatch(glob.c_str(), t.id.c_str(), FNM_CASEFOLD) == 0) {
                match = true;
                used[i] = true;
            }
        }
        if (match) chosen.push_back(&t);
    }
    for (size_t i = 0; i < list.size(); ++i) {
        if (used[i]) continue;
        std::string ids;
        for (const RubricTest& t : tests) ids += "\n  " + t.id;
        throw Error(path + ": no test matches \"" + list[i] + "\"; the tests are:" + ids);
    }
    return chosen;
}

}  // namespace cg::grader
