// Numeric scoring: tolerances, the worst input, the likely cause; the reference files;
// the rubric's checks and test selection.
#include "cg/error.h"
#include "kinds/numeric.h"
#include "probes/probes.h"
#include "rubric/rubric.h"
#include "test_support.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <glm/glm.hpp>
#include <limits>
#include <nlohmann/json.hpp>

using Catch::Matchers::Contains;
using namespace cg::grader;

namespace {

// A reference for `function` from its probe's random inputs and a C++ oracle.
NumericReference makeReference(const Probe& probe, int count, void (*oracle)(const float*, float*)) {
    NumericReference r;
    r.function = probe.function;
    Rng rng(5);
    for (const ProbeInput& in : probe.random(rng, count)) {
        r.inputs.insert(r.inputs.end(), in.values.begin(), in.values.end());
        r.labels.push_back(in.label);
        float out[3];
        oracle(in.values.data(), out);
        r.expected.insert(r.expected.end(), out, out + 3);
    }
    return r;
}

void reflectionOracle(const float* in, float* out) {
    const glm::vec3 l(in[0], in[1], in[2]), n(in[3], in[4], in[5]);
    const glm::vec3 r = 2.0f * glm::dot(l, n) * n - l;
    out[0] = r.x;
    out[1] = r.y;
    out[2] = r.z;
}

}  // namespace

TEST_CASE("tolerances are relative with an absolute floor, and NaN never passes", "[numeric]") {
    const Tolerance t{1e-4, 1e-5};
    CHECK(withinTolerance(1.00009f, 1.0f, t));
    CHECK_FALSE(withinTolerance(1.0002f, 1.0f, t));
    CHECK(withinTolerance(9e-6f, 0.0f, t));
    CHECK_FALSE(withinTolerance(2e-5f, 0.0f, t));
    CHECK_FALSE(withinTolerance(std::nanf(""), 0.0f, t));
    CHECK_FALSE(withinTolerance(std::numeric_limits<float>::infinity(), 1.0f, t));
}

TEST_CASE("a right answer passes and a sign error is named as the likely cause", "[numeric]") {
    const Probe& probe = findProbe("reflection");
    const NumericReference ref = makeReference(probe, 200, reflectionOracle);
    TestResult good;
    scoreNumeric(probe, ref, ref.expected, Tolerance{}, false, good);
    CHECK(good.status == Status::Passed);
    CHECK_THAT(good.summary, Contains("all 200 inputs"));

    std::vector<float> flipped = ref.expected;
    for (float& x : flipped) x = -x;
    TestResult bad;
    scoreNumeric(probe, ref, flipped, Tolerance{}, false, bad);
    CHECK(bad.status == Status::Failed);
    CHECK_THAT(bad.summary, Contains("wrong at 200 of 200 inputs"));
    CHECK_THAT(bad.details, Contains("worst input #"));
    CHECK_THAT(bad.details, Contains("expected ("));
    CHECK_THAT(bad.details, Contains("likely cause: the sign is flipped"));
}

TEST_CASE("NaN answers are counted and blamed on a missing guard", "[numeric]") {
    const Probe& probe = findProbe("reflection");
    const NumericReference ref = makeReference(probe, 50, reflectionOracle);
    std::vector<float> answers = ref.expected;
    answers[3 * 7 + 1] = std::nanf("");
    TestResult r;
    scoreNumeric(probe, ref, answers, Tolerance{}, false, r);
    CHECK(r.status == Status::Failed);
    CHECK_THAT(r.summary, Contains("wrong at 1 of 50 inputs (1 of them NaN or infinite)"));
    CHECK_THAT(r.details, Contains("worst input #7"));
    CHECK_THAT(r.details, Contains("guard the degenerate case"));
}

TEST_CASE("extreme cases are listed by name", "[numeric]") {
    const Probe& probe = findProbe("halfway");
    NumericReference ref;
    ref.function = "halfway";
    for (const ProbeInput& in : probe.extreme()) {
        ref.inputs.insert(ref.inputs.end(), in.values.begin(), in.values.end());
        ref.labels.push_back(in.label);
        const glm::vec3 s = glm::vec3(in.values[0], in.values[1], in.values[2]) +
                            glm::vec3(in.values[3], in.values[4], in.values[5]);
        const glm::vec3 h = glm::length(s) < 1e-6f ? glm::vec3(0) : glm::normalize(s);
        ref.expected.insert(ref.expected.end(), {h.x, h.y, h.z});
    }
    // An unguarded normalize: NaN where L = -V.
    std::vector<float> answers = ref.expected;
    for (size_t i = 0; i < ref.size(); ++i) {
        if (ref.expected[3 * i] == 0 && ref.expected[3 * i + 1] == 0 && ref.expected[3 * i + 2] == 0) {
            answers[3 * i] = answers[3 * i + 1] = answers[3 * i + 2] = std::nanf("");
        }
    }
    TestResult r;
    scoreNumeric(probe, ref, answers, Tolerance{}, true, r);
    CHECK(r.status == Status::Failed);
    CHECK_THAT(r.details, Contains("[L = -V (no half vector)]"));
    CHECK_THAT(r.summary, Contains("extreme cases"));
}

TEST_CASE("a likely cause is named only on strong evidence", "[numeric]") {
    const Probe& reflection = findProbe("reflection");
    const NumericReference ref = makeReference(reflection, 200, reflectionOracle);
    // One sign error among 200 right answers: the flipped-sign suspect explains the only
    // wrong answer, but disagrees with the 199 others where it would differ.
    std::vector<float> once = ref.expected;
    for (int k = 0; k < 3; ++k) once[3 * 11 + k] = -once[3 * 11 + k];
    TestResult r;
    scoreNumeric(reflection, ref, once, Tolerance{}, false, r);
    CHECK(r.status == Status::Failed);
    CHECK_THAT(r.details, !Contains("likely cause"));
    CHECK_FALSE(r.metrics.contains("likely_cause"));

    // An unguarded halfway, NaN where L + V vanishes: a suspect that predicts the NaN is
    // named, in place of the generic advice about NaN.
    const Probe& halfway = findProbe("halfway");
    NumericReference extreme;
    extreme.function = "halfway";
    std::vector<float> unguarded;
    for (const ProbeInput& in : halfway.extreme()) {
        extreme.inputs.insert(extreme.inputs.end(), in.values.begin(), in.values.end());
        extreme.labels.push_back(in.label);
        const glm::vec3 s = glm::vec3(in.values[0], in.values[1], in.values[2]) +
                            glm::vec3(in.values[3], in.values[4], in.values[5]);
        const glm::vec3 h = glm::length(s) < 1e-6f ? glm::vec3(0) : s / glm::length(s);
        extreme.expected.insert(extreme.expected.end(), {h.x, h.y, h.z});
        const glm::vec3 u = s / glm::length(s);
        unguarded.insert(unguarded.end(), {u.x, u.y, u.z});
    }
    TestResult nan;
    scoreNumeric(halfway, extreme, unguarded, Tolerance{1e-4, 1e-5}, true, nan);
    CHECK(nan.status == Status::Failed);
    CHECK_THAT(nan.details, Contains("likely cause: no guard for L = -V"));
    CHECK_THAT(nan.details, !Contains("guard the degenerate case"));
}

TEST_CASE("each BRDF's extreme cases name only the material parameters it reads", "[numeric]") {
    const std::vector<std::pair<std::string, std::string>> parameters = {
        {"m.shininess", "shininess"}, {"m.roughness", "roughness"}, {"m.eta", "eta"}, {"m.k", "k = "}, {"m.alpha", "alpha"}};
    size_t brdfs = 0;
    for (const Probe& probe : allProbes()) {
        if (probe.fields.empty() || std::string(probe.fields[0].name) != "m.ka") continue;
        ++brdfs;
        for (const Field& field : probe.fields) {
            for (const auto& [name, word] : parameters) {
                if (field.name != name) continue;
                bool named = false;
                for (const ProbeInput& in : probe.extreme()) named = named || in.label.find(word) != std::string::npos;
                INFO(probe.function << ": " << name);
                CHECK(named == field.shown);
            }
        }
    }
    CHECK(brdfs == 7);
}

TEST_CASE("references round-trip every float exactly", "[numeric]") {
    const Probe& probe = findProbe("reflection");
    const NumericReference ref = makeReference(probe, 100, reflectionOracle);
    const std::string path = cg::test::tempDir("numeric-ref") + "/r.json";
    writeNumericReference(path, ref, probe);
    const NumericReference back = readNumericReference(path, probe);
    CHECK(back.inputs == ref.inputs);
    CHECK(back.expected == ref.expected);
    CHECK(describeChange(ref, back).empty());
    NumericReference changed = back;
    changed.expected[4] += 0.5f;
    CHECK_THAT(describeChange(ref, changed), Contains("1 of 300 values changed"));
    CHECK_THROWS_WITH(readNumericReference(path, findProbe("halfway")), Contains("is for reflection, not halfway"));
    CHECK_THROWS_WITH(readNumericReference(path + ".none", probe), Contains("cg-grade bless"));
}

namespace {

// Bit for bit: -0 against 0 and every NaN count too.
bool sameFloats(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

bool sameReference(const NumericReference& a, const NumericReference& b) {
    return a.function == b.function && sameFloats(a.inputs, b.inputs) && a.labels == b.labels &&
           sameFloats(a.expected, b.expected) && sameFloats(a.lobeInputs, b.lobeInputs) && a.lobeLabels == b.lobeLabels &&
           sameFloats(a.lobeExpected, b.lobeExpected);
}

// What readNumericReference does with `text`, and what the checked walk alone does:
// the same reference or the same error message; `scanned`: whether the one-pass scanner
// reads it (or leaves it to the checked walk).
void readsAsChecked(const std::string& text, const Probe& probe, bool scanned) {
    CHECK(scanNumericReference(text, probe).has_value() == scanned);
    static int n = 0;
    const std::string path = cg::test::tempDir("numeric-scan") + "/r" + std::to_string(n++) + ".json";
    cg::test::writeText(path, text);
    std::string fastError, checkedError;
    NumericReference fast, checked;
    try {
        fast = readNumericReference(path, probe);
    } catch (const cg::Error& e) {
        fastError = e.what();
    }
    try {
        checked = readNumericReferenceChecked(path, probe);
    } catch (const cg::Error& e) {
        checkedError = e.what();
    }
    INFO(text.substr(0, 300));
    CHECK(fastError == checkedError);
    CHECK(sameReference(fast, checked));
}

}  // namespace

TEST_CASE("numeric references: the one-pass scanner reads what the checked walk reads", "[numeric]") {
    // Every stored reference, bit for bit.
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(cg::test::sourcePath("grader/references"))) {
        if (entry.path().extension() != ".json" || entry.path().string().find(".suspects.") != std::string::npos) continue;
        const nlohmann::json doc = nlohmann::json::parse(cg::test::readText(entry.path().string()));
        if (!doc.contains("cases")) continue;
        const Probe& probe = findProbe(doc.at("function").get<std::string>());
        INFO(entry.path().string());
        const std::string text = cg::test::readText(entry.path().string());
        // Only a label with non-ASCII text is left to the checked walk.
        const bool ascii = std::all_of(text.begin(), text.end(), [](char c) { return static_cast<unsigned char>(c) < 0x80; });
        CHECK(scanNumericReference(text, probe).has_value() == ascii);
        CHECK(sameReference(readNumericReference(entry.path().string(), probe),
                            readNumericReferenceChecked(entry.path().string(), probe)));
        ++files;
    }
    CHECK(files > 50);

    // Hand-made files: numbers as nlohmann reads them (integers, -0, exponents, the
    // shortest and the longest decimals), escapes, other keys, and what is malformed.
    const Probe& probe = findProbe("reflection");  // 6 in, 3 out
    auto file = [](const std::string& cases, const std::string& extra = "") {
        return "{\"function\": \"reflection\", " + extra + "\"cases\": [" + cases + "]}";
    };
    const std::string ok = R"({"in":[1,-0,0.5,2e-3,-1.5E+2,3.4028234663852886e38],"out":[0.1,0.2,0.30000000000000004]})";
    const std::vector<std::string> scanned = {
             file(ok), file(ok + "," + ok), file(ok, "\"made_by\": \"x\", \"other\": [1, {\"a\": null}, true, false],"),
             file(R"({"label":"a \"b\" \\ \/ \n\t","in":[1,2,3,4,5,6],"out":[7,8,9],"x":{}})"),
             file(R"({"in":[18446744073709551615,18446744073709551616,-9223372036854775808,-9223372036854775809,1e-46,4.9e-324],"out":[1,2,3]})"),
             file(ok, "\"lobe\": [" + ok + "],"), file(ok, "\"lobe\": [],"),
             " \n\t" + file(ok) + " \r\n"};
    // Each of these the scanner leaves to the checked walk.
    const std::vector<std::string> left = {
             file(R"({"label":"\u00e9","in":[1,2,3,4,5,6],"out":[7,8,9]})"),
             file(R"({"label":"é","in":[1,2,3,4,5,6],"out":[7,8,9]})"),
             "\xEF\xBB\xBF" + file(ok),
             file(""), file(ok + ","), file(R"({"in":[1,2,3,4,5],"out":[7,8,9]})"),
             file(R"({"in":[1,2,3,4,5,6,7],"out":[7,8,9]})"), file(R"({"in":[1,2,3,4,5,6]})"),
             file(R"({"in":[1,2,3,4,5,"6"],"out":[7,8,9]})"), file(R"({"in":[1,2,3,4,5,1e999],"out":[7,8,9]})"),
             file(R"({"in":[1,2,3,4,5,01],"out":[7,8,9]})"), file(R"({"in":[1,2,3,4,5,.5],"out":[7,8,9]})"),
             file(R"({"in":[1,2,3,4,5,6],"out":[7,8,9],"in":[1,2,3,4,5,6]})"),
             file(R"({"in":[1,2,3,4,5,6],"out":[7,8,9],"label":3})"),
             file(ok, "\"function\": \"halfway\","), file(ok, "\"lobe\": {},"),
             "{\"cases\": [" + ok + "]}", "{\"function\": \"halfway\", \"cases\": [" + ok + "]}",
             file(ok).substr(0, 40), file(ok) + "x", "[]", ""};
    for (const std::string& text : scanned) readsAsChecked(text, probe, true);
    for (const std::string& text : left) readsAsChecked(text, probe, false);
}

TEST_CASE("each random generator is seeded and reproducible", "[numeric]") {
    for (const Probe& probe : allProbes()) {
        Rng a(42), b(42), c(43);
        const auto x = probe.random(a, 20), y = probe.random(b, 20), z = probe.random(c, 20);
        REQUIRE(x.size() == 20);
        CHECK(x[7].values == y[7].values);
        CHECK(x[7].values != z[7].values);
        CHECK(x[0].values.size() == static_cast<size_t>(probe.inputWidth()));
        for (const ProbeInput& e : probe.extreme()) {
            CHECK(e.values.size() == static_cast<size_t>(probe.inputWidth()));
            CHECK_FALSE(e.label.empty());
        }
    }
}

TEST_CASE("a malformed rubric entry costs only its own test", "[rubric]") {
    const std::string dir = cg::test::tempDir("rubric-bad");
    cg::test::writeText(dir + "/rubric.json", R"({"tests": [
      {"id": "A1T1.ok", "kind": "numeric", "function": "reflection", "inputs": "extreme", "points": 1},
      {"id": "A1T1.typo", "kind": "numeric", "function": "reflection", "inputs": "extreme", "points": 1, "tolerence": {}},
      {"id": "A1T1.fn", "kind": "numeric", "function": "reflect", "inputs": "extreme", "points": 1},
      {"id": "A1T1.ok", "kind": "numeric", "function": "reflection", "inputs": "extreme", "points": 1}
    ]})");
    const Rubric rubric = loadRubric(dir + "/rubric.json", CG_TEST_SOURCE_DIR);
    REQUIRE(rubric.tests.size() == 4);
    CHECK(rubric.tests[0].problem.empty());
    CHECK_THAT(rubric.tests[1].problem, Contains("tests[1].tolerence: unknown key; did you mean \"tolerance\"?"));
    CHECK(rubric.tests[1].id == "A1T1.typo");
    CHECK_THAT(rubric.tests[2].problem, Contains("tests[2].function: no contract function \"reflect\""));
    CHECK_THAT(rubric.tests[3].problem, Contains("is used twice"));
    CHECK(rubric.tests[3].id == "rubric.tests[3]");
    cg::test::writeText(dir + "/broken.json", "{\"tests\": [\n  {\"id\": 1,\n}");
    CHECK_THROWS_WITH(loadRubric(dir + "/broken.json", CG_TEST_SOURCE_DIR), Contains("broken.json:3:"));
}

TEST_CASE("tests are selected by id prefix and glob, and a pattern that matches nothing is named", "[rubric]") {
    const Rubric rubric = loadRubric(cg::test::sourcePath("grader/rubric.json"), CG_TEST_SOURCE_DIR);
    CHECK(rubric.select("").size() == rubric.tests.size());
    const auto a1t1 = rubric.select("A1T1");
    REQUIRE(a1t1.size() == 2);
    CHECK(a1t1[0]->id == "A1T1.reflection.random");
    CHECK(rubric.select("A1*extreme").size() == 6);  // four in C++, two in GLSL
    CHECK(rubric.select("a1t2, A1T3").size() == 4);
    CHECK_THROWS_WITH(rubric.select("A9"), Contains("no test matches \"A9\""));
}
