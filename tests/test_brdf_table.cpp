// Tests of the framework's measured-table type and its .cgbrdf file (cg/brdf_table.h,
// data/README.md): a table survives save and load exactly, the bundled tables load, and
// every kind of broken file is refused with an error that names the file and says what
// to do.
#include "cg/brdf_table.h"
#include "cg/error.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace {

std::string tempPath(const std::string& name) { return std::string(CG_TEST_BINARY_DIR) + "/test_brdf_table_" + name; }

std::string readAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void writeAll(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out << bytes;
}

cg::MeasuredBrdf sampleTable() {
    cg::MeasuredBrdf t = cg::MeasuredBrdf::fromFunction(5, 4, [](float ti, float to, float dp) {
        return glm::vec3(0.1f + ti, 0.2f + to, 0.3f + dp);
    });
    for (int i = 0; i < 5; ++i) {
        for (int j = i; j < 5; ++j) {
            for (int k = 0; k < 4; ++k) t.set(i, j, k, t.value(i, j, k), glm::vec3(0.01f * (i + j + k)));
        }
    }
    t.header["name"] = "round trip";
    t.header["sample"] = {{"roughness_m", 0.3}};
    return t;
}

// The byte offset of the first float (after the two header lines).
std::size_t dataStart(const std::string& bytes) { return bytes.find('\n', bytes.find('\n') + 1) + 1; }

void putFloat(std::string& bytes, std::size_t at, float f) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    for (int b = 0; b < 4; ++b) bytes[at + b] = static_cast<char>((bits >> (8 * b)) & 0xff);
}

}  // namespace

TEST_CASE("brdf table: save and load give back every node, standard error and the header", "[brdf_table]") {
    const cg::MeasuredBrdf t = sampleTable();
    const std::string path = tempPath("round_trip.cgbrdf");
    t.save(path);
    const std::string bytes = readAll(path);
    CHECK(bytes.rfind("CGBRDF 1\n", 0) == 0);
    CHECK(bytes.size() - dataStart(bytes) == 5u * 5u * 4u * 3u * 4u * 2u);  // values, then errors, float32
    const cg::MeasuredBrdf back = cg::MeasuredBrdf::load(path);
    REQUIRE(back.thetaCount() == 5);
    REQUIRE(back.phiCount() == 4);
    for (int i = 0; i < 5; ++i) {
        for (int j = 0; j < 5; ++j) {
            for (int k = 0; k < 4; ++k) {
                if (i > j) {
                    CHECK(std::isnan(back.value(i, j, k).x));  // never stored
                    CHECK(back.symmetric(i, j, k) == back.value(j, i, k));
                    continue;
                }
                CHECK(back.value(i, j, k) == t.value(i, j, k));
                CHECK(back.standardError(i, j, k) == t.standardError(i, j, k));
            }
        }
    }
    CHECK(back.header == t.header);
    // Node (i, j, k) is at (i · N + j) · P + k, the contract's layout.
    CHECK(back.view().node(1, 3, 2) == t.value(1, 3, 2));
    CHECK(back.thetaAt(4) == Approx(3.14159265f / 2.0f));
    CHECK(back.phiAt(3) == Approx(3.14159265f));
}

TEST_CASE("brdf table: the bundled tables in data/ load, with what made them in their header", "[brdf_table]") {
    for (const char* name : {"rough_gold", "glossy_plastic", "beckmann_m05"}) {
        const std::string path = std::string(CG_TEST_SOURCE_DIR) + "/data/" + name + ".cgbrdf";
        INFO(path);
        const cg::MeasuredBrdf t = cg::MeasuredBrdf::load(path);
        CHECK(t.thetaCount() == 19);
        CHECK(t.phiCount() == 19);
        CHECK(t.header.at("sample").contains("roughness_m"));
        CHECK(t.header.at("measurement").at("rays").get<long long>() > 0);
        for (int i = 0; i < 19; ++i) {
            for (int j = i; j < 19; ++j) {
                for (int k = 0; k < 19; ++k) {
                    const glm::vec3 v = t.value(i, j, k), e = t.standardError(i, j, k);
                    REQUIRE((v.x >= 0.0f && v.y >= 0.0f && v.z >= 0.0f));
                    REQUIRE((e.x >= 0.0f && e.y >= 0.0f && e.z >= 0.0f));
                }
            }
        }
    }
}

TEST_CASE("brdf table: broken files are refused, naming the file and what to do", "[brdf_table]") {
    const std::string good = tempPath("good.cgbrdf");
    sampleTable().save(good);
    const std::string bytes = readAll(good);
    const std::size_t start = dataStart(bytes);
    const std::string json = bytes.substr(bytes.find('\n') + 1, start - bytes.find('\n') - 2);

    struct Case {
        const char* name;
        std::string content;
        const char* what;  // part of the message
        const char* todo;  // what to do
    };
    std::string negative = bytes, nan = bytes, undeclared = bytes;
    putFloat(negative, start + 4, -1.0f);                        // node (0, 0, 0), green
    putFloat(nan, start + (1 * 4 + 2) * 12, std::numeric_limits<float>::quiet_NaN());  // node (0, 1, 2)
    std::string bigJson = json;
    bigJson.replace(bigJson.find("\"theta_count\":5"), 15, "\"theta_count\":500");
    const Case cases[] = {
        {"magic", "CGBRDF 2\n" + bytes.substr(bytes.find('\n') + 1), ":1: not a .cgbrdf table", "data/README.md"},
        {"json", "CGBRDF 1\n{\"theta_count\": 5,\n" + bytes.substr(start), ":2: the header is not valid JSON",
         "data/README.md"},
        {"counts", "CGBRDF 1\n{\"units\": \"1/sr\"}\n" + bytes.substr(start), ":2: the header needs integer",
         "data/README.md"},
        {"truncated", bytes.substr(0, bytes.size() - 7), "truncated", "cg-measure"},
        {"resolution", "CGBRDF 1\n" + bigJson + "\n" + bytes.substr(start), "not 500 × 4", "data/README.md"},
        {"negative", negative, "node (θi 0, θo 0, Δφ 0) is not a finite, non-negative value", "cg-measure"},
        {"nan", nan, "node (θi 0, θo 1, Δφ 2) is not a finite, non-negative value", "cg-measure"},
        {"trailing", bytes + "xyz", "bytes after its last node", "cg-measure"},
        {"empty", "", "not a .cgbrdf table", "data/README.md"},
    };
    for (const Case& c : cases) {
        const std::string path = tempPath(std::string("bad_") + c.name + ".cgbrdf");
        writeAll(path, c.content);
        INFO("case " << c.name);
        try {
            cg::MeasuredBrdf::load(path);
            FAIL("loaded a broken file");
        } catch (const cg::Error& e) {
            const std::string message = e.what();
            INFO(message);
            CHECK(message.find(std::string("test_brdf_table_bad_") + c.name + ".cgbrdf") != std::string::npos);
            CHECK(message.find(c.what) != std::string::npos);
            CHECK(message.find(c.todo) != std::string::npos);
        }
    }
    // A node where i > j is never read: whatever it holds, the file loads.
    std::string ignored = bytes;
    putFloat(ignored, start + (1 * 5 * 4 + 0) * 12, -5.0f);  // node (1, 0, 0)
    const std::string path = tempPath("ignored.cgbrdf");
    writeAll(path, ignored);
    CHECK(std::isnan(cg::MeasuredBrdf::load(path).value(1, 0, 0).x));
    CHECK_THROWS_WITH(cg::MeasuredBrdf::load(tempPath("missing.cgbrdf")), Catch::Contains("cannot open"));
}
