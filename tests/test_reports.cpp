// The reports CI systems and students read: the HTML report (self-contained, escaped,
// looked at in headless Chromium), JUnit XML, Gradescope's results.json against the
// fields of Gradescope's specification of results.json, and that gradings repeat exactly.
#include "grade_support.h"
#include "reports/html_report.h"
#include "test_support.h"

#include "cg/image.h"
#include "cg/scene.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <set>

using Catch::Matchers::Contains;

namespace {

namespace fs = std::filesystem;

// One grading with failures of every kind the report shows: a numeric test (worst input,
// lobe plot), a property test and an image test (student | reference | error).
// Each test case grades into a folder of its own (CTest runs them side by side).
const cg::test::Graded& failingRun() {
    static const cg::test::Graded g = cg::test::grade(
        "mutant_phong_exponent_on_nl",
        "reports-mutant-" + std::to_string(std::hash<std::string>{}(Catch::getResultCapture().getCurrentTestName())),
        "--only A1T1,A2T1,A2T2,A3.materials");
    return g;
}

size_t count(const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
    return n;
}

// The value of attribute `name` of one element's start tag (`<img src="..." ...>`).
std::string attribute(const std::string& element, const std::string& name) {
    for (size_t at = element.find(name + "=\""); at != std::string::npos; at = element.find(name + "=\"", at + 1)) {
        const char before = at == 0 ? ' ' : element[at - 1];
        if (before != ' ' && before != '\n' && before != '\t') continue;
        const size_t start = at + name.size() + 2;
        return element.substr(start, element.find('"', start) - start);
    }
    return "";
}

// Every start tag `<tag ...>` of `text`. A plain scan: std::regex recurses per character
// and overflows the stack on a report of a megabyte.
std::vector<std::string> elements(const std::string& text, const std::string& tag) {
    std::vector<std::string> found;
    const std::string open = "<" + tag;
    for (size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
        const char next = at + open.size() < text.size() ? text[at + open.size()] : '>';
        if (next != ' ' && next != '>' && next != '/' && next != '\n') continue;
        const size_t end = text.find('>', at);
        if (end == std::string::npos) break;
        found.push_back(text.substr(at, end - at + 1));
    }
    return found;
}

}  // namespace

TEST_CASE("the HTML report is one self-contained file: every image embedded, no script, no network", "[reports]") {
    const cg::test::Graded& g = failingRun();
    REQUIRE(g.exitCode == 0);
    const std::string html = cg::test::readText(g.reportDir + "/index.html");
    REQUIRE_FALSE(html.empty());
    CHECK_THAT(html, Contains("<!DOCTYPE html>"));
    CHECK(count(html, "<script") == 0);
    // Nothing is fetched: every src is a data: URI, no link leaves the page.
    for (const std::string& tag : {std::string("img"), std::string("link"), std::string("iframe"), std::string("object")}) {
        for (const std::string& e : elements(html, tag)) {
            INFO(e.substr(0, 200));
            const std::string src = attribute(e, "src");
            if (!src.empty()) CHECK(src.rfind("data:", 0) == 0);
            CHECK(attribute(e, "href").empty());
        }
    }
    CHECK(count(html, "http://") + count(html, "https://") == count(html, "http://www.w3.org/2000/svg"));
    // Every test is listed, and each one that lost points is shown in full.
    for (const auto& [id, t] : g.byId) {
        INFO(id);
        CHECK_THAT(html, Contains(">" + id + "<"));
    }
    CHECK(g.byId.at("A2T2.phong.random")["score"] == 0);
    CHECK_THAT(html, Contains("Where points were lost"));
    CHECK_THAT(html, Contains("likely cause"));
    CHECK_THAT(html, Contains("lobe plot"));
    CHECK(count(html, "src=\"data:image/svg+xml;base64,") >= 1);
    // The image test: the student's render, the reference and the error map.
    REQUIRE(g.byId.at("A3.materials.software")["score"] == 0);
    CHECK(count(html, "src=\"data:image/png;base64,") >= 3);
    CHECK_THAT(html, Contains("error map"));
    CHECK_THAT(html, Contains("Properties of your functions"));
}

// Each image opens large on a click, without a script: the figure is the target of the
// link around its image (report.css shows a targeted figure over the page) and holds a
// link back to its test; each image states its size, so that the page does not reflow
// while it loads and the reader sees it at the size it was graded at.
TEST_CASE("the HTML report: every image carries its size and opens large on a click", "[reports]") {
    const cg::test::Graded& g = failingRun();
    REQUIRE(g.exitCode == 0);
    const std::string html = cg::test::readText(g.reportDir + "/index.html");
    const std::vector<std::string> images = elements(html, "img");
    // The failing image test's render, reference and error map, and the lobe plot.
    REQUIRE(images.size() >= 4);
    std::set<std::string> ids;
    for (const std::string& img : images) {
        INFO(img.substr(0, 120) << "..." << img.substr(img.size() - std::min<size_t>(img.size(), 120)));
        CHECK(std::stoi("0" + attribute(img, "width")) > 0);
        CHECK(std::stoi("0" + attribute(img, "height")) > 0);
        // <figure class="zoom" id="X"><a class="open" href="#X"><img ...></a><a class="close" href="#T">
        const size_t at = html.find(img);
        const size_t figure = html.rfind("<figure", at);
        REQUIRE(figure != std::string::npos);
        const std::string figureTag = html.substr(figure, html.find('>', figure) - figure + 1);
        const std::string id = attribute(figureTag, "id");
        REQUIRE_FALSE(id.empty());
        CHECK(ids.insert(id).second);  // unique: each click opens its own image
        CHECK_THAT(attribute(figureTag, "class"), Contains("zoom"));
        const std::string between = html.substr(figure, at - figure);
        CHECK_THAT(between, Contains("<a class=\"open\" href=\"#" + id + "\""));
        const size_t close = html.find("<a class=\"close\" href=\"#", at);
        REQUIRE(close != std::string::npos);
        CHECK(close < html.find("</figure>", at));
        const std::string back = attribute(html.substr(close, html.find('>', close) - close + 1), "href").substr(1);
        CHECK(count(html, "id=\"" + back + "\"") == 1);  // back to a test that is on the page
    }
    // The lightbox is the stylesheet's: a targeted figure over the page, its image scaled up.
    CHECK_THAT(html, Contains("figure.zoom:target{position:fixed"));
    CHECK_THAT(html, Contains("image-rendering:pixelated"));
    // The failing image test's render, reference and error map, each at the scene's size.
    const cg::Scene scene = cg::loadScene(cg::test::sourcePath("meshes/scenes/a3_materials.json"));
    const std::string size = "width=\"" + std::to_string(scene.width) + "\" height=\"" + std::to_string(scene.height) + "\"";
    CHECK(count(html, size) >= 3);
    for (const char* which : {"-yours\"", "-reference\"", "-error\""}) {
        INFO(which);
        CHECK(count(html, which + std::string("><a class=\"open\"")) >= 1);
    }
}

TEST_CASE("the HTML report shows what a submission prints as text, never as markup", "[reports]") {
    cg::grader::TestResult r;
    r.id = "A1T1.reflection.random";
    r.name = "A1T1 <b>reflection</b>";
    r.status = cg::grader::Status::Failed;
    r.maxScore = 3;
    r.summary = "wrong at 1 of 1000 inputs";
    r.output = "<script>alert('x')</script><img src=x onerror=alert(1)> \x01\xff\xfe";
    r.details = "expected \"a\" & got 'b'";
    const std::string html = cg::grader::renderHtmlReport({r}, {}, cg::test::tempDir("reports-escape"));
    CHECK(count(html, "<script") == 0);
    CHECK(count(html, "<img src=x") == 0);
    CHECK_THAT(html, Contains("&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;"));
    CHECK_THAT(html, Contains("A1T1 &lt;b&gt;reflection&lt;/b&gt;"));
    CHECK_THAT(html, Contains("&quot;a&quot; &amp; got &#39;b&#39;"));
    // Invalid UTF-8 and control characters become U+FFFD.
    CHECK_THAT(html, Contains("\xEF\xBF\xBD"));
    CHECK(html.find('\x01') == std::string::npos);
    // A missing image is said to be missing; the report is still written.
    r.renderImage = "images/none.png";
    const std::string missing = cg::grader::renderHtmlReport({r}, {}, cg::test::tempDir("reports-escape"));
    CHECK_THAT(missing, Contains("images/none.png"));
}

TEST_CASE("the HTML report, opened from the file system in headless Chromium, shows its score and images",
          "[reports][chromium]") {
    std::string chromium;
    for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
        if (cg::test::run(std::string("command -v ") + name).exitCode == 0) {
            chromium = name;
            break;
        }
    }
    if (chromium.empty()) {
        WARN("skipped: no chromium on this machine (scripts/setup.sh --extra installs it)");
        return;
    }
    const cg::test::Graded& g = failingRun();
    REQUIRE(g.exitCode == 0);
    // A copy in a folder of its own, with nothing beside it: it needs nothing else.
    const std::string alone = cg::test::tempDir("reports-alone");
    fs::copy_file(g.reportDir + "/index.html", alone + "/index.html", fs::copy_options::overwrite_existing);
    const std::string shot = cg::test::tempDir("reports-screenshot") + "/report.png";
    fs::remove(shot);
    const cg::test::CommandResult r = cg::test::run(
        "timeout 120 " + chromium +
        " --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run --disable-extensions"
        " --user-data-dir=" + cg::test::tempDir("reports-chromium-profile") +
        " --window-size=1280,2400 --screenshot=" + shot + " file://" + alone + "/index.html");
    INFO(r.output.substr(0, 4000));
    REQUIRE(fs::exists(shot));
    const cg::Image image = cg::readPng(shot);
    CHECK(image.width == 1280);
    CHECK(image.height == 2400);
    // Not a blank page: light background, dark text, the green and red badges, the renders.
    size_t dark = 0, light = 0, red = 0, green = 0;
    for (const glm::vec3& p : image.pixels) {
        const float luma = 0.2126f * p.r + 0.7152f * p.g + 0.0722f * p.b;
        if (luma < 0.1f) ++dark;
        if (luma > 0.8f) ++light;
        if (p.r > 0.4f && p.g < 0.1f && p.b < 0.1f) ++red;
        if (p.g > 0.2f && p.r < 0.1f && p.b < 0.15f) ++green;
    }
    const double n = static_cast<double>(image.pixels.size());
    INFO("dark " << dark / n << ", light " << light / n << ", red " << red << ", green " << green);
    CHECK(light / n > 0.5);
    CHECK(dark / n > 0.005);
    CHECK(red > 200);
    CHECK(green > 200);
}

TEST_CASE("junit.xml has a testsuite per assignment and a testcase per test, failures with their reason",
          "[reports]") {
    const cg::test::Graded& g = failingRun();
    REQUIRE(g.exitCode == 0);
    const std::string xml = cg::test::readText(g.reportDir + "/junit.xml");
    REQUIRE_FALSE(xml.empty());
    CHECK(xml.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>", 0) == 0);
    REQUIRE(elements(xml, "testsuites").size() == 1);
    CHECK(count(xml, "</testsuites>") == 1);
    const std::vector<std::string> suites = elements(xml, "testsuite");
    REQUIRE_FALSE(suites.empty());
    size_t tests = 0, failures = 0, errors = 0, skipped = 0;
    for (const std::string& s : suites) {
        INFO(s);
        for (const char* a : {"name", "tests", "failures", "errors", "skipped", "time", "timestamp", "hostname"}) {
            CHECK_FALSE(attribute(s, a).empty());
        }
        tests += std::stoul(attribute(s, "tests"));
        failures += std::stoul(attribute(s, "failures"));
        errors += std::stoul(attribute(s, "errors"));
        skipped += std::stoul(attribute(s, "skipped"));
    }
    const std::vector<std::string> cases = elements(xml, "testcase");
    CHECK(cases.size() == g.byId.size());
    CHECK(tests == cases.size());
    size_t notPassed = 0;
    for (const auto& [id, t] : g.byId) {
        if (t["status"] != "passed") ++notPassed;
    }
    CHECK(failures + errors + skipped == notPassed);
    CHECK(elements(xml, "failure").size() + elements(xml, "error").size() + elements(xml, "skipped").size() == notPassed);
    for (const std::string& c : cases) {
        INFO(c);
        CHECK_FALSE(attribute(c, "name").empty());
        CHECK_FALSE(attribute(c, "classname").empty());
        CHECK_FALSE(attribute(c, "time").empty());
    }
    for (const std::string& f : elements(xml, "failure")) CHECK_FALSE(attribute(f, "message").empty());
    CHECK_THAT(xml, Contains("A2T2.phong.random"));
    // --junit writes the same file elsewhere.
    const std::string dir = cg::test::tempDir("reports-junit");
    const cg::test::Graded copy = cg::test::grade("solution", "reports-junit-copy",
                                                  "--only A1T1.reflection.random --junit " + dir + "/ci.xml");
    CHECK(copy.exitCode == 0);
    CHECK_THAT(cg::test::readText(dir + "/ci.xml"), Contains("A1T1.reflection.random"));
}

TEST_CASE("results.json uses only fields of Gradescope's specification, with values it accepts", "[reports]") {
    const cg::test::Graded& g = failingRun();
    REQUIRE(g.exitCode == 0);
    const nlohmann::json& r = g.results;
    const std::set<std::string> topLevel = {"score", "execution_time", "output", "output_format", "test_output_format",
                                            "test_name_format", "visibility", "stdout_visibility", "extra_data",
                                            "tests", "leaderboard"};
    const std::set<std::string> perTest = {"score", "max_score", "status", "name", "name_format", "number",
                                           "output", "output_format", "tags", "visibility", "extra_data"};
    const std::set<std::string> formats = {"text", "simple_format", "md", "html"};
    const std::set<std::string> visibilities = {"hidden", "after_due_date", "after_published", "visible"};
    for (const auto& [key, value] : r.items()) {
        INFO("top-level key " << key);
        CHECK(topLevel.count(key) == 1);
    }
    REQUIRE(r["tests"].is_array());
    REQUIRE(r["score"].is_number());
    REQUIRE(r["execution_time"].is_number());
    for (const char* key : {"output_format", "test_output_format", "test_name_format"}) {
        if (r.contains(key)) CHECK(formats.count(r[key].get<std::string>()) == 1);
    }
    for (const char* key : {"visibility", "stdout_visibility"}) {
        if (r.contains(key)) CHECK(visibilities.count(r[key].get<std::string>()) == 1);
    }
    double sum = 0;
    std::set<std::string> names;
    for (const nlohmann::json& t : r["tests"]) {
        INFO(t.dump().substr(0, 300));
        for (const auto& [key, value] : t.items()) CHECK(perTest.count(key) == 1);
        REQUIRE(t["score"].is_number());
        REQUIRE(t["max_score"].is_number());
        CHECK(t["score"].get<double>() >= 0);
        CHECK(t["score"].get<double>() <= t["max_score"].get<double>());
        CHECK((t["status"] == "passed" || t["status"] == "failed"));
        CHECK((t["status"] == "passed") == (t["score"] == t["max_score"]));
        CHECK(t["name"].is_string());
        CHECK(names.insert(t["name"].get<std::string>()).second);
        CHECK(t["output"].is_string());
        if (t.contains("output_format")) CHECK(formats.count(t["output_format"].get<std::string>()) == 1);
        if (t.contains("visibility")) CHECK(visibilities.count(t["visibility"].get<std::string>()) == 1);
        if (t.contains("tags")) CHECK(t["tags"].is_array());
        sum += t["score"].get<double>();
    }
    CHECK(r["score"].get<double>() == Approx(sum));
    // A test that lost points says why, in the field students see.
    CHECK_THAT(g.byId.at("A2T2.phong.random")["output"].get<std::string>(), Contains("likely cause"));
}

TEST_CASE("20 gradings of the same submission give identical scores, statuses and image metrics",
          "[reports][determinism][slow]") {
    // Numeric tests at seeded inputs, property tests, image tests on both paths, a failing
    // submission (so that the failures' worst inputs must repeat too), 2 at a time.
    const std::string only = "A1T1,A2T2,A2T11,A3.materials,A3.shading_modes";
    std::string first;
    for (int run = 0; run < 20; ++run) {
        const cg::test::Graded g = cg::test::grade("mutant_phong_exponent_on_nl", "determinism", "--only " + only);
        REQUIRE(g.exitCode == 0);
        std::string digest;
        for (const auto& [id, t] : g.byId) {
            digest += id + " " + t["status"].get<std::string>() + " " + t["score"].dump() + " " +
                      t["extra_data"].value("metrics", nlohmann::json::object()).dump() + "\n" +
                      t["output"].get<std::string>() + "\n";
        }
        INFO("run " << run);
        if (run == 0) {
            first = digest;
            REQUIRE(g.byId.size() >= 10);
        } else {
            REQUIRE(digest == first);
        }
    }
}
