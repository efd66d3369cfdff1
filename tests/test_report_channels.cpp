// Every channel a report goes out on (results.json, junit.xml, index.html, the terminal)
// bounded and clean whatever a submission prints or throws (grader/src/common/text.h), and a
// hidden test's references, inputs and images in none that a student may read, while
// --staff-report has them all.
#include "grade_support.h"
#include "reports/html_report.h"
#include "worker/protocol.h"
#include "reports/report.h"
#include "test_support.h"
#include "common/text.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

using Catch::Matchers::Contains;
using namespace cg::grader;

namespace {

namespace fs = std::filesystem;

const std::string kFffd = "\xEF\xBF\xBD";

std::string repeat(const std::string& s, size_t n) {
    std::string out;
    for (size_t i = 0; i < n; ++i) out += s;
    return out;
}

size_t count(const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
    return n;
}

// Whether `path` is well-formed XML, as Python's own parser reads it.
bool wellFormedXml(const std::string& path, std::string& why) {
    const cg::test::CommandResult r =
        cg::test::run("python3 -c 'import xml.dom.minidom,sys; xml.dom.minidom.parse(sys.argv[1])' '" + path + "'");
    why = r.output;
    return r.exitCode == 0;
}

// A result that carries every hostile thing a submission can put in one.
TestResult hostileResult() {
    TestResult r;
    r.id = "A1T1.reflection.random";
    r.name = "A1T1 reflection: random inputs";
    r.assignment = "A1";
    r.status = Status::Crashed;
    r.maxScore = 2;
    r.summary = "threw an exception: \x1b[2J\x1b]0;owned\x07\rdone\n[ 9/9] PASS  A1T2.halfway.random   2/2   1 ms\n"
                "<script>alert(1)</script> ]]> & \xEF\xBF\xBE \xEF\xBF\xBF \xC0\xAF \xED\xA0\x80 \xF5\x80 \x01\x02\x0b\x0c";
    r.details = "details \x1b[31mred\x1b[0m \xF7\xBF\xBF\xBF <b>&amp;</b>";
    r.output = std::string("printed \xC0\xAF\xF6 and a NUL ") + std::string(1, '\0') + " \x1b[1m";
    return r;
}

}  // namespace

TEST_CASE("report text: valid UTF-8 comes through byte for byte", "[report-channels]") {
    const std::vector<std::string> texts = {
        "",
        "plain ASCII, tab\tand newline\n",
        "\x7F",
        "\xC2\x80 \xDF\xBF",                      // U+0080, U+07FF
        "\xE0\xA0\x80 \xED\x9F\xBF \xEE\x80\x80",  // U+0800, U+D7FF, U+E000
        "\xEF\xBF\xBD \xEF\xBF\xBE \xEF\xBF\xBF",  // U+FFFD, U+FFFE, U+FFFF: valid UTF-8
        "\xF0\x90\x80\x80 \xF4\x8F\xBF\xBF",      // U+10000, U+10FFFF
        "Gr\xC3\xBC\xC3\x9F""e, \xCE\xB8, \xE2\x86\x92, \xF0\x9F\x90\xB0",
    };
    for (const std::string& t : texts) {
        INFO(t);
        CHECK(validUtf8(t) == t);
        CHECK(capText(t, 1000) == t);
        for (size_t at = 0; at < t.size();) {
            const Utf8Char c = decodeUtf8(t, at);
            CHECK(c.valid);
            std::string again;
            appendUtf8(again, c.code);
            CHECK(again == t.substr(at, c.length));
            at += c.length;
        }
    }
}

TEST_CASE("report text: every ill-formed sequence becomes U+FFFD, one per maximal subpart", "[report-channels]") {
    struct Case {
        std::string bytes;
        size_t replacements;
    };
    const std::vector<Case> cases = {
        {"\xC0\xAF", 2},              // overlong '/': C0 is never valid
        {"\xC1\xBF", 2},              // overlong
        {"\xE0\x80\xAF", 3},          // overlong 3-byte
        {"\xF0\x80\x80\xAF", 4},      // overlong 4-byte
        {"\xED\xA0\x80", 3},          // a surrogate, U+D800
        {"\xED\xBF\xBF", 3},          // U+DFFF
        {"\xF4\x90\x80\x80", 4},      // U+110000, above U+10FFFF
        {"\xF5\x80\x80\x80", 4},      // F5: no code point
        {"\xF6", 1},
        {"\xF7\xBF\xBF\xBF", 4},
        {"\xF8\x88\x80\x80\x80", 5},  // the old 5-byte form
        {"\xFE", 1},
        {"\xFF", 1},
        {"\x80", 1},                  // a stray continuation byte
        {"\xBF\xBF", 2},
        {"\xE2\x82", 1},              // cut short at the end
        {"\xF0\x9F\x90", 1},
        {"\xC3", 1},
    };
    for (const Case& c : cases) {
        INFO("bytes of length " << c.bytes.size());
        CHECK(validUtf8(c.bytes) == repeat(kFffd, c.replacements));
        CHECK(validUtf8("a" + c.bytes + "b") == "a" + repeat(kFffd, c.replacements) + "b");
    }
    // A sequence cut short by an ASCII byte keeps the byte.
    CHECK(validUtf8("\xE2\x82" "A") == kFffd + "A");
    CHECK(validUtf8("\xC3(") == kFffd + "(");
    // The same in every report writer's decoder.
    CHECK(htmlEscape("\xC0\xAF") == kFffd + kFffd);
    CHECK(xmlText("\xED\xA0\x80") == repeat(kFffd, 3));
    CHECK(terminalText("\xF5", true) == kFffd);
}

TEST_CASE("report text: caps cut where a character starts and say how much is left out", "[report-channels]") {
    CHECK(capText("short", 100) == "short");
    // Up to a note's length over: left whole, so that capping again changes nothing.
    const std::string slightly = std::string(100 + kCapNoteBytes, 'x');
    CHECK(capText(slightly, 100) == slightly);
    const std::string big(10000, 'y');
    const std::string capped = capText(big, 100);
    CHECK(capped == std::string(100, 'y') + "\n[... 9900 more bytes not shown]");
    CHECK(capText(capped, 100) == capped);
    // A note it came with counts: capping a capped text tighter keeps the total.
    CHECK(capText(capped, 10) == std::string(10, 'y') + "\n[... 9990 more bytes not shown]");
    // Bytes left out before (what the child process did not keep).
    CHECK(capText("abc", 100, 5000) == "abc\n[... 5000 more bytes not shown]");
    CHECK(capText(capText("abc", 100, 5000), 100) == "abc\n[... 5000 more bytes not shown]");
    // Never inside a character: 3-byte characters, a cap of 100 keeps 33 of them.
    const std::string arrows = repeat("\xE2\x86\x92", 1000);
    const std::string cut = capText(arrows, 100);
    CHECK(cut.substr(0, 99) == repeat("\xE2\x86\x92", 33));
    CHECK(validUtf8(cut) == cut);
    CHECK_THAT(cut, Contains("[... 2901 more bytes not shown]"));
    // Ill-formed bytes count as what they become: the result stays within the cap.
    const std::string bad(100000, '\xFF');
    CHECK(capText(bad, 300).size() <= 300 + kCapNoteBytes);
    // 20 MiB in, a few KB out.
    const std::string huge(20u << 20, 'z');
    CHECK(capText(huge, kMaxSummaryBytes).size() <= kMaxSummaryBytes + kCapNoteBytes);
}

TEST_CASE("report text: nothing a terminal acts on reaches it, and no line passes for the grader's", "[report-channels]") {
    CHECK(terminalText("colour \x1b[31mred\x1b[0m", true) == "colour \\x1B[31mred\\x1B[0m");
    CHECK(terminalText("bell\x07 back\x08 cr\r del\x7F", true) == "bell\\x07 back\\x08 cr\\r del\\x7F");
    CHECK(terminalText("csi \xC2\x9B" "2J", true) == "csi \\x9B2J");               // C1 CSI, U+009B
    CHECK(terminalText("rtl \xE2\x80\xAE" "txt", true) == "rtl \\u202Etxt");        // U+202E
    CHECK(terminalText("line \xE2\x80\xA8 sep", true) == "line \\u2028 sep");       // U+2028
    CHECK(terminalText("tab\tstays, \xC3\xBC too", true) == "tab\tstays, \xC3\xBC too");
    CHECK(terminalText("one\ntwo", true) == "one\\ntwo");
    CHECK(terminalText("one\ntwo\nthree", false, "    ") == "one\n    two\n    three");

    const TestResult r = hostileResult();
    const std::string line = progressLine(r, 3, 9, false);
    INFO(line);
    CHECK(line.find('\x1b') == std::string::npos);
    CHECK(line.find('\r') == std::string::npos);
    CHECK(line.find('\x07') == std::string::npos);
    // Two lines: the grader's, and the summary indented under it.
    CHECK(count(line, "\n") == 1);
    CHECK(line.substr(line.find('\n') + 1, 9) == std::string(9, ' '));

    char* buffer = nullptr;
    size_t size = 0;
    std::FILE* out = open_memstream(&buffer, &size);
    REQUIRE(out);
    printSummary(out, {r}, 1.0, false);
    std::fclose(out);
    const std::string summary(buffer, size);
    std::free(buffer);
    INFO(summary);
    CHECK(summary.find('\x1b') == std::string::npos);
    CHECK(summary.find('\r') == std::string::npos);
    CHECK(summary.find('\0') == std::string::npos);
    // No line of the submission's starts at the left margin, where the grader's do.
    std::istringstream lines(summary);
    for (std::string l; std::getline(lines, l);) CHECK(l.rfind("[", 0) != 0);
    CHECK(validUtf8(summary) == summary);
}

TEST_CASE("report text: XML gets no character XML 1.0 forbids, and attributes keep their newlines", "[report-channels]") {
    CHECK(xmlText("<a href=\"x\">&'</a>") == "&lt;a href=&quot;x&quot;&gt;&amp;&apos;&lt;/a&gt;");
    CHECK(xmlText("]]>") == "]]&gt;");
    CHECK(xmlText("\xEF\xBF\xBE|\xEF\xBF\xBF") == kFffd + "|" + kFffd);
    CHECK(xmlText(std::string("nul") + '\0' + "\x01\x0b\x0c\x1b\x1f") == "nul" + repeat(kFffd, 6));
    CHECK(xmlText("tab\tnl\ncr\r") == "tab\tnl\ncr\r");
    CHECK(xmlText("tab\tnl\ncr\r", true) == "tab&#9;nl&#10;cr&#13;");
    CHECK(xmlText("\xF0\x9F\x90\xB0 \xC3\xBC") == "\xF0\x9F\x90\xB0 \xC3\xBC");
}

TEST_CASE("reports of hostile strings: results.json, junit.xml and index.html all written and valid", "[report-channels]") {
    const std::string dir = cg::test::tempDir("report-channels-hostile");
    std::vector<TestResult> results = {hostileResult()};
    TestResult passed = hostileResult();
    passed.id = "A1T2.halfway.random";
    passed.status = Status::Passed;
    passed.score = passed.maxScore;
    results.push_back(passed);
    TestResult huge = hostileResult();
    huge.id = "A1T3.faceNormal.random";
    huge.summary = "threw an exception: " + std::string(20u << 20, '\x1b');
    huge.details = std::string(20u << 20, '<');
    huge.output = std::string(20u << 20, '\xFE');
    results.push_back(huge);

    writeGradescopeResults(dir + "/results.json", results, 1.0);
    writeJUnit(dir + "/junit.xml", results, 1.0);
    writeHtmlFile(dir + "/index.html", renderHtmlReport(results, {}, dir));

    const std::string json = cg::test::readText(dir + "/results.json");
    nlohmann::json parsed;
    REQUIRE_NOTHROW(parsed = nlohmann::json::parse(json));
    CHECK(parsed["tests"].size() == 3);
    CHECK_THAT(parsed["tests"][0]["output"].get<std::string>(), Contains("<script>"));
    CHECK_THAT(parsed["tests"][2]["output"].get<std::string>(), Contains("more bytes not shown]"));
    std::string why;
    const bool xmlRead = wellFormedXml(dir + "/junit.xml", why);
    INFO(why);
    CHECK(xmlRead);
    const std::string xml = cg::test::readText(dir + "/junit.xml");
    CHECK(xml.find("\xEF\xBF\xBE") == std::string::npos);
    CHECK(xml.find('\x1b') == std::string::npos);
    const std::string html = cg::test::readText(dir + "/index.html");
    CHECK(count(html, "<script") == 0);
    CHECK_THAT(html, Contains("&lt;script&gt;"));
    CHECK(validUtf8(html) == html);
    CHECK(html.find('\x1b') == std::string::npos);
    // 60 MiB of hostile strings, a few tens of KB in each report.
    CHECK(json.size() < 200000);
    CHECK(xml.size() < 300000);
    CHECK(html.size() < 300000);
}

TEST_CASE("report text: a worker's answer is capped as it is decoded", "[report-channels]") {
    const std::string message(20u << 20, 'm');
    const Response r = decodeResponse(encodeResponse({{"status", "error"}, {"message", message}, {"todos", {{{"file", message}}}}}));
    REQUIRE(r.complete);
    const std::string decoded = r.header["message"].get<std::string>();
    CHECK(decoded.size() <= kMaxAnswerStringBytes + kCapNoteBytes);
    CHECK_THAT(decoded, Contains("[... " + std::to_string(message.size() - kMaxAnswerStringBytes) + " more bytes not shown]"));
    CHECK(r.header["todos"][0]["file"].get<std::string>().size() <= kMaxAnswerStringBytes + kCapNoteBytes);
    // Bytes that are not UTF-8 in an exception's message do not stop the worker's answer.
    const Response bad = decodeResponse(encodeResponse({{"status", "error"}, {"message", "\xC0\xAF thrown"}}));
    REQUIRE(bad.complete);
    CHECK(bad.header["message"].get<std::string>() == kFffd + kFffd + " thrown");
}

TEST_CASE("a hidden test shows students its name, score and status, nothing more", "[report-channels]") {
    TestResult r;
    r.id = "A3.bunny.gl";
    r.name = "A3 the Stanford bunny";
    r.assignment = "A3";
    r.visibility = "hidden";
    r.status = Status::Failed;
    r.score = 0;
    r.maxScore = 2;
    r.summary = "differs from the reference: FLIP mean 0.2 (tolerance 0.01)";
    r.details = "worst input #3: l=(0,0,1) expected 0.5";
    r.output = "l=(0,0,1)";
    r.renderImage = "images/A3.bunny.gl.png";
    r.referenceImage = "images/A3.bunny.gl.reference.png";
    r.errorImage = "images/A3.bunny.gl.error.png";
    r.plotImage = "plots/A3.bunny.gl.svg";
    r.metrics = {{"flip_mean", 0.2}};
    CHECK(reportFiles(r).size() == 4);
    const TestResult h = forStudents(r);
    CHECK(h.id == r.id);
    CHECK(h.name == r.name);
    CHECK(h.score == r.score);
    CHECK(h.maxScore == r.maxScore);
    CHECK(h.status == r.status);
    CHECK(h.summary == "failed: hidden test");
    CHECK(h.details.empty());
    CHECK(h.output.empty());
    CHECK(reportFiles(h).empty());
    CHECK(h.metrics.empty());
    TestResult todo = r;
    todo.status = Status::NotImplemented;
    todo.summary = "not implemented: CG_TODO(A3G1) at shaders/shading.glsl:12 is still there";
    CHECK(forStudents(todo).summary == todo.summary);
    CHECK(forStudents(todo).details.empty());
    r.visibility = "after_due_date";  // shown later, on purpose: as it is
    CHECK(forStudents(r).details == r.details);
    CHECK(reportFiles(forStudents(r)).size() == 4);
}

namespace {

// Every file under `dir`, relative to it.
std::vector<std::string> filesUnder(const std::string& dir) {
    std::vector<std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (e.is_regular_file()) files.push_back(fs::relative(e.path(), dir).string());
    }
    return files;
}

std::string base64Of(const std::string& path) { return base64Encode(cg::test::readText(path)); }

// The rubric with some tests made hidden, beside a link to the references.
std::string rubricWithHidden(const std::string& name, const std::set<std::string>& hidden) {
    const std::string dir = cg::test::tempDir(name);
    nlohmann::json rubric = nlohmann::json::parse(cg::test::readText(cg::test::sourcePath("grader/rubric.json")));
    for (nlohmann::json& t : rubric["tests"]) {
        if (hidden.count(t["id"].get<std::string>())) t["visibility"] = "hidden";
    }
    cg::test::writeText(dir + "/rubric.json", rubric.dump(2));
    std::error_code error;
    fs::remove(dir + "/references", error);
    fs::create_directory_symlink(cg::test::sourcePath("grader/references"), dir + "/references");
    return dir + "/rubric.json";
}

}  // namespace

TEST_CASE("a failed hidden test leaves no reference, input or image in the student's report, and --staff-report has them",
          "[report-channels]") {
    // A seeded bug that fails a numeric test (worst input, lobe plot) and an image test,
    // both made hidden; A2T1 stays visible and passes.
    const std::string rubric = rubricWithHidden("report-channels-rubric", {"A2T2.phong.random", "A3.materials.software"});
    // grade() gives cg-grade --staff-report <test-tmp>/grade-<name>-staff.
    const cg::test::Graded g =
        cg::test::grade("mutant_phong_exponent_on_nl", "report-channels-hidden",
                        "--rubric " + rubric + " --only 'A2T1.lambert.random,A2T2.phong.random,A3.materials.software'"
                        " --junit " + cg::test::tempDir("grade-report-channels-hidden") + "/copy.xml");
    const std::string staff = (fs::path(CG_TEST_BINARY_DIR) / "test-tmp" / "grade-report-channels-hidden-staff").string();
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    REQUIRE(g.byId.size() == 3);
    const nlohmann::json& phong = g.byId.at("A2T2.phong.random");
    const nlohmann::json& image = g.byId.at("A3.materials.software");
    CHECK(phong["extra_data"]["result"] == "failed");
    CHECK(image["extra_data"]["result"] == "failed");
    CHECK(g.byId.at("A2T1.lambert.random")["extra_data"]["result"] == "passed");
    for (const nlohmann::json* t : {&phong, &image}) {
        CHECK((*t)["output"] == "failed: hidden test");
        CHECK((*t)["visibility"] == "hidden");
        CHECK((*t)["score"] == 0);
        CHECK_FALSE((*t)["extra_data"].contains("images"));
        CHECK((*t)["extra_data"]["metrics"].empty());
    }
    // Not a file of theirs in the report folder, not a byte of their reference in its HTML.
    for (const std::string& file : filesUnder(g.reportDir)) {
        INFO(file);
        CHECK(file.find("A2T2.phong") == std::string::npos);
        CHECK(file.find("A3.materials.software") == std::string::npos);
    }
    // The staff report: everything, hidden tests included.
    const std::string staffJson = cg::test::readText(staff + "/results.json");
    REQUIRE_FALSE(staffJson.empty());
    std::map<std::string, nlohmann::json> full;
    const nlohmann::json staffResults = nlohmann::json::parse(staffJson);
    for (const auto& t : staffResults["tests"]) full[t["extra_data"]["id"].get<std::string>()] = t;
    const std::string staffPhong = full.at("A2T2.phong.random")["output"];
    CHECK_THAT(staffPhong, Contains("worst"));
    // Its line of the worst input, as the staff report has it, is in no student report.
    const size_t worst = staffPhong.find("worst");
    const std::string worstLine = staffPhong.substr(worst, staffPhong.find('\n', worst) - worst);
    INFO("worst input: " << worstLine);
    const std::string reference = cg::test::sourcePath("grader/references/A3.materials.software.png");
    const std::string referenceData = base64Of(reference).substr(0, 4000);
    for (const std::string& file : {std::string("index.html"), std::string("results.json"), std::string("junit.xml"),
                                    std::string("copy.json"), std::string("copy.xml")}) {
        const std::string text = cg::test::readText(g.reportDir + "/" + file);
        INFO(file);
        REQUIRE_FALSE(text.empty());
        CHECK(text.find(referenceData) == std::string::npos);
        CHECK(text.find(worstLine) == std::string::npos);
        CHECK(text.find("worst input") == std::string::npos);
        CHECK(text.find("FLIP mean") == std::string::npos);
        CHECK(text.find("data:image/svg") == std::string::npos);
    }
    CHECK(g.output.find("worst input") == std::string::npos);
    CHECK(g.output.find("FLIP mean") == std::string::npos);
    CHECK_THAT(g.output, Contains("failed: hidden test"));

    CHECK(full.at("A3.materials.software")["extra_data"]["images"]["reference"] ==
          "images/A3.materials.software.reference.png");
    CHECK(fs::exists(staff + "/images/A3.materials.software.reference.png"));
    CHECK(fs::exists(staff + "/plots/A2T2.phong.random.svg"));
    const std::string staffHtml = cg::test::readText(staff + "/index.html");
    CHECK_THAT(staffHtml, Contains(referenceData));
    CHECK_THAT(staffHtml, Contains("data:image/svg"));
    for (const std::string& dir : {staff, g.reportDir}) {
        std::string why;
        const bool read = wellFormedXml(dir + "/junit.xml", why);
        INFO(dir << ": " << why);
        CHECK(read);
    }
}

TEST_CASE("without --staff-report a hidden test's images are written nowhere a student looks", "[report-channels]") {
    // A3.torus.software is hidden in the course's rubric; A3.shading_modes.software is not.
    const cg::test::Graded g =
        cg::test::grade("solution", "report-channels-default", "--only 'A3.torus.software,A3.shading_modes.software'");
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    REQUIRE(g.byId.size() == 2);
    CHECK(g.byId.at("A3.torus.software")["visibility"] == "hidden");
    const std::vector<std::string> files = filesUnder(g.reportDir);
    for (const std::string& file : files) {
        INFO(file);
        CHECK(file.find("A3.torus") == std::string::npos);
    }
    if (g.byId.at("A3.shading_modes.software")["extra_data"]["result"] == "passed") {
        CHECK(std::count(files.begin(), files.end(), "images/A3.shading_modes.software.reference.png") == 1);
    }
    // The staff report must not be (or be in) the folder students get.
    const cg::test::CommandResult refused =
        cg::test::run(cg::test::program("cg-grade") + " --no-colour --impl solution --only A1T1.reflection.random --report-dir " +
                      g.reportDir + " --staff-report " + g.reportDir + "/staff");
    CHECK(refused.exitCode == 2);
    CHECK_THAT(refused.output, Contains("--staff-report"));
}
