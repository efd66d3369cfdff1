// Tests of cg::Mesh: the procedural meshes against their analytic surfaces, and
// loadObj on good files, on malformed ones (each must name its file and line) and
// on a large one (for speed).
#include "test_support.h"

#include <catch2/catch.hpp>

#include "cg/error.h"
#include "cg/mesh.h"
#include "cg/math.h"

#include <glm/geometric.hpp>

#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {


std::string dataFile(const std::string& name) { return std::string(CG_TEST_DATA_DIR) + "/obj/" + name; }
std::string meshFile(const std::string& name) { return std::string(CG_TEST_SOURCE_DIR) + "/meshes/obj/" + name; }

glm::dvec3 corner(const cg::Mesh& mesh, const glm::uvec3& t, int k) { return glm::dvec3(mesh.positions[t[k]]); }

// cross(p1 - p0, p2 - p0): twice the area times the unit normal of a CCW triangle.
glm::dvec3 areaVector(const cg::Mesh& mesh, const glm::uvec3& t) {
    return glm::cross(corner(mesh, t, 1) - corner(mesh, t, 0), corner(mesh, t, 2) - corner(mesh, t, 0));
}

double totalArea(const cg::Mesh& mesh) {
    double area = 0.0;
    for (const glm::uvec3& t : mesh.triangles) area += 0.5 * glm::length(areaVector(mesh, t));
    return area;
}

// What every mesh promises: indices in range, one unit normal per position, texcoords
// empty or one per position in [0, 1], no zero-area triangle, and every triangle
// counter-clockwise seen from outside, i.e. its face normal on the side of the
// vertex normals.
void checkWellFormed(const cg::Mesh& mesh) {
    INFO("mesh " << mesh.name << ": " << mesh.vertexCount() << " vertices, " << mesh.triangleCount() << " triangles");
    REQUIRE(mesh.triangleCount() > 0);
    REQUIRE(mesh.normals.size() == mesh.positions.size());
    REQUIRE((mesh.texcoords.empty() || mesh.texcoords.size() == mesh.positions.size()));

    size_t badNormals = 0, badTexcoords = 0, badIndices = 0, degenerate = 0, clockwise = 0;
    for (const glm::vec3& n : mesh.normals) badNormals += std::fabs(glm::length(n) - 1.0f) > 1e-5f;
    for (const glm::vec2& t : mesh.texcoords) badTexcoords += !(t.x >= 0 && t.x <= 1 && t.y >= 0 && t.y <= 1);
    glm::vec3 lo, hi;
    cg::bounds(mesh, lo, hi);
    const double scale = glm::length(glm::dvec3(hi - lo));
    for (const glm::uvec3& t : mesh.triangles) {
        if (t.x >= mesh.vertexCount() || t.y >= mesh.vertexCount() || t.z >= mesh.vertexCount()) {
            ++badIndices;
            continue;
        }
        const glm::dvec3 a = areaVector(mesh, t);
        const double length = glm::length(a);
        if (!(length > 1e-10 * scale * scale)) {
            ++degenerate;
            continue;
        }
        for (int k = 0; k < 3; ++k) clockwise += glm::dot(a / length, glm::dvec3(mesh.normals[t[k]])) <= 0.0;
    }
    CHECK(badNormals == 0);
    CHECK(badTexcoords == 0);
    CHECK(badIndices == 0);
    CHECK(degenerate == 0);
    CHECK(clockwise == 0);
}

// V - E + F of the surface, with vertices merged by position (so that seams, the
// UV sphere's poles and the cube's corners count once), and the number of edges
// not shared by exactly two triangles (0 for a closed surface).
struct Topology {
    long long vertices = 0, edges = 0, faces = 0;
    long long openEdges = 0;
    long long euler() const { return vertices - edges + faces; }
};

Topology topology(const cg::Mesh& mesh) {
    std::map<std::tuple<float, float, float>, size_t> ids;
    std::vector<size_t> idOf;
    for (const glm::vec3& p : mesh.positions) idOf.push_back(ids.emplace(std::make_tuple(p.x, p.y, p.z), ids.size()).first->second);
    std::map<std::pair<size_t, size_t>, int> edgeUses;
    for (const glm::uvec3& t : mesh.triangles) {
        for (int k = 0; k < 3; ++k) {
            const size_t a = idOf[t[k]], b = idOf[t[(k + 1) % 3]];
            ++edgeUses[std::minmax(a, b)];
        }
    }
    Topology topo;
    topo.vertices = static_cast<long long>(ids.size());
    topo.edges = static_cast<long long>(edgeUses.size());
    topo.faces = static_cast<long long>(mesh.triangles.size());
    for (const auto& use : edgeUses) topo.openEdges += use.second != 2;
    return topo;
}

// Writes `text` to <build>/test-tmp/<name> and returns the path: for content that a
// checked-in file could lose (git may turn CRLF into LF).
std::string writeTemp(const std::string& name, const std::string& text) {
    const std::filesystem::path dir = std::filesystem::path(CG_TEST_BINARY_DIR) / "test-tmp";
    std::filesystem::create_directories(dir);
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
}


}  // namespace

// ---------------------------------------------------------------------------------
// Procedural meshes

TEST_CASE("mesh: uv sphere has analytic normals, CCW triangles and Euler characteristic 2", "[mesh]") {
    for (auto [segments, rings] : {std::pair{3, 2}, {4, 3}, {16, 8}, {64, 31}}) {
        for (float radius : {1.0f, 0.25f, 40.0f}) {
            const cg::Mesh sphere = cg::makeUvSphere(segments, rings, radius);
            INFO("segments " << segments << ", rings " << rings << ", radius " << radius);
            checkWellFormed(sphere);
            CHECK(sphere.texcoords.size() == sphere.positions.size());
            CHECK(sphere.triangleCount() == size_t(2 * segments * (rings - 1)));
            size_t off = 0;
            for (size_t i = 0; i < sphere.vertexCount(); ++i) {
                const glm::vec3 p = sphere.positions[i];
                off += std::fabs(glm::length(p) - radius) > 1e-5f * radius ||
                       glm::length(sphere.normals[i] - p / radius) > 1e-5f;
            }
            CHECK(off == 0);
            const Topology topo = topology(sphere);
            CHECK(topo.openEdges == 0);
            CHECK(topo.euler() == 2);
            CHECK(topo.vertices == (rings - 1) * segments + 2);
        }
    }
}

TEST_CASE("mesh: uv sphere area converges to 4 pi r^2", "[mesh]") {
    const float radius = 1.5f;
    const double exact = 4.0 * cg::kPi * radius * radius;
    double previousError = exact;
    for (int segments : {8, 16, 32, 64, 128, 256}) {
        const double error = exact - totalArea(cg::makeUvSphere(segments, segments / 2, radius));
        INFO("segments " << segments << ": area error " << error);
        // Flat triangles inscribed in the sphere: a little less area, quartering as
        // the triangles halve in size (second order).
        CHECK(error > 0.0);
        CHECK(error < 0.3 * previousError);
        previousError = error;
    }
    CHECK(previousError < 1e-3 * exact);
}

TEST_CASE("mesh: icosphere has 10 * 4^n + 2 vertices on the sphere", "[mesh]") {
    for (int n = 0; n <= 5; ++n) {
        const float radius = 2.0f;
        const cg::Mesh ico = cg::makeIcosphere(n, radius);
        INFO("subdivisions " << n);
        checkWellFormed(ico);
        const size_t expected = 10 * (size_t(1) << (2 * n)) + 2;
        CHECK(ico.vertexCount() == expected);
        CHECK(ico.triangleCount() == 20 * (size_t(1) << (2 * n)));
        size_t off = 0;
        for (size_t i = 0; i < ico.vertexCount(); ++i) {
            const glm::vec3 p = ico.positions[i];
            off += std::fabs(glm::length(p) - radius) > 1e-5f * radius ||
                   glm::length(ico.normals[i] - p / radius) > 1e-5f;
        }
        CHECK(off == 0);
        const Topology topo = topology(ico);
        CHECK(topo.vertices == static_cast<long long>(expected));  // no duplicates to merge
        CHECK(topo.openEdges == 0);
        CHECK(topo.euler() == 2);
    }
    // All twenty faces of the icosahedron are equilateral with the same edge.
    const cg::Mesh ico = cg::makeIcosphere(0);
    const double edge = 4.0 / std::sqrt(10.0 + 2.0 * std::sqrt(5.0));  // for circumradius 1
    for (const glm::uvec3& t : ico.triangles) {
        for (int k = 0; k < 3; ++k) {
            CHECK(glm::distance(ico.positions[t[k]], ico.positions[t[(k + 1) % 3]]) == Approx(edge).epsilon(1e-6));
        }
    }
}

TEST_CASE("mesh: plane lies in y = 0 with normal +y and CCW seen from +y", "[mesh]") {
    for (int divisions : {1, 2, 7}) {
        const float size = 3.0f;
        const cg::Mesh plane = cg::makePlane(size, divisions);
        INFO("divisions " << divisions);
        checkWellFormed(plane);
        CHECK(plane.vertexCount() == size_t((divisions + 1) * (divisions + 1)));
        CHECK(plane.triangleCount() == size_t(2 * divisions * divisions));
        for (const glm::vec3& n : plane.normals) CHECK(n == glm::vec3(0, 1, 0));
        for (const glm::uvec3& t : plane.triangles) CHECK(areaVector(plane, t).y > 0.0);
        glm::vec3 lo, hi;
        cg::bounds(plane, lo, hi);
        CHECK(lo == glm::vec3(-1.5f, 0.0f, -1.5f));
        CHECK(hi == glm::vec3(1.5f, 0.0f, 1.5f));
        CHECK(totalArea(plane) == Approx(size * size));
        const Topology topo = topology(plane);
        CHECK(topo.euler() == 1);  // a disc
    }
}

TEST_CASE("mesh: cube has 24 vertices, 12 triangles and flat faces", "[mesh]") {
    const cg::Mesh cube = cg::makeCube(2.0f);
    checkWellFormed(cube);
    CHECK(cube.vertexCount() == 24);
    CHECK(cube.triangleCount() == 12);
    // Flat: the normals of a triangle's corners are its face normal, an axis.
    for (const glm::uvec3& t : cube.triangles) {
        const glm::dvec3 face = glm::normalize(areaVector(cube, t));
        for (int k = 0; k < 3; ++k) CHECK(glm::length(glm::dvec3(cube.normals[t[k]]) - face) < 1e-12);
        CHECK(std::fabs(face.x) + std::fabs(face.y) + std::fabs(face.z) == Approx(1.0));
    }
    glm::vec3 lo, hi;
    cg::bounds(cube, lo, hi);
    CHECK(lo == glm::vec3(-1.0f));
    CHECK(hi == glm::vec3(1.0f));
    CHECK(totalArea(cube) == Approx(24.0));
    const Topology topo = topology(cube);
    CHECK(topo.vertices == 8);
    CHECK(topo.openEdges == 0);
    CHECK(topo.euler() == 2);
}

TEST_CASE("mesh: torus normals point away from the tube centre, Euler characteristic 0", "[mesh]") {
    for (auto [R, r] : {std::pair{1.0f, 0.25f}, {2.0f, 1.5f}}) {
        for (auto [segments, sides] : {std::pair{3, 3}, {32, 12}}) {
            const cg::Mesh torus = cg::makeTorus(R, r, segments, sides);
            INFO("R " << R << ", r " << r << ", segments " << segments << ", sides " << sides);
            checkWellFormed(torus);
            size_t off = 0;
            for (size_t i = 0; i < torus.vertexCount(); ++i) {
                const glm::vec3 p = torus.positions[i];
                // The tube centre nearest p: on the circle of radius R in y = 0.
                const glm::vec3 centre = R * glm::normalize(glm::vec3(p.x, 0.0f, p.z));
                off += std::fabs(glm::distance(p, centre) - r) > 1e-5f ||
                       glm::length(torus.normals[i] - glm::normalize(p - centre)) > 1e-5f;
            }
            CHECK(off == 0);
            const Topology topo = topology(torus);
            CHECK(topo.vertices == segments * sides);
            CHECK(topo.openEdges == 0);
            CHECK(topo.euler() == 0);
        }
    }
    // Its area tends to 4 pi^2 R r (Pappus).
    CHECK(totalArea(cg::makeTorus(2.0f, 0.5f, 256, 128)) == Approx(4.0 * cg::kPi * cg::kPi * 2.0 * 0.5).epsilon(1e-3));
}

TEST_CASE("mesh: procedural meshes reject bad arguments, naming the argument", "[mesh]") {
    CHECK_THAT(cg::test::errorOf([] { cg::makeUvSphere(2, 8); }), Contains("segments is 2") && Contains("at least 3"));
    CHECK_THAT(cg::test::errorOf([] { cg::makeUvSphere(8, 1); }), Contains("rings is 1") && Contains("at least 2"));
    CHECK_THAT(cg::test::errorOf([] { cg::makeUvSphere(8, 4, 0.0f); }), Contains("radius"));
    CHECK_THAT(cg::test::errorOf([] { cg::makeUvSphere(8, 4, -1.0f); }), Contains("radius"));
    CHECK_THAT(cg::test::errorOf([] { cg::makeUvSphere(8, 4, std::nanf("")); }), Contains("radius"));
    CHECK_THAT(cg::test::errorOf([] { cg::makeUvSphere(1 << 20, 1 << 20); }), Contains("32-bit"));
    CHECK_THAT(cg::test::errorOf([] { cg::makeIcosphere(-1); }), Contains("subdivisions is -1") && Contains("0"));
    CHECK_THAT(cg::test::errorOf([] { cg::makeIcosphere(9); }), Contains("subdivisions is 9") && Contains("to 8"));
    CHECK_THAT(cg::test::errorOf([] { cg::makeIcosphere(2, INFINITY); }), Contains("radius"));
    CHECK_THAT(cg::test::errorOf([] { cg::makePlane(0.0f); }), Contains("size"));
    CHECK_THAT(cg::test::errorOf([] { cg::makePlane(1.0f, 0); }), Contains("divisions is 0"));
    CHECK_THAT(cg::test::errorOf([] { cg::makeCube(-2.0f); }), Contains("size"));
    CHECK_THAT(cg::test::errorOf([] { cg::makeTorus(1.0f, 1.0f, 8, 8); }), Contains("minorRadius") && Contains("smaller"));
    CHECK_THAT(cg::test::errorOf([] { cg::makeTorus(1.0f, 0.0f, 8, 8); }), Contains("minorRadius"));
    CHECK_THAT(cg::test::errorOf([] { cg::makeTorus(0.0f, 0.5f, 8, 8); }), Contains("majorRadius"));
    CHECK_THAT(cg::test::errorOf([] { cg::makeTorus(1.0f, 0.5f, 2, 8); }), Contains("segments is 2"));
    CHECK_THAT(cg::test::errorOf([] { cg::makeTorus(1.0f, 0.5f, 8, 2); }), Contains("sides is 2"));
    CHECK_NOTHROW(cg::makeIcosphere(8));
}

TEST_CASE("mesh: computeVertexNormals weights by area and never gives NaN", "[mesh]") {
    // A roof: a large triangle facing +y and a small one facing +x share vertex 0.
    cg::Mesh roof;
    roof.positions = {{0, 0, 0}, {4, 0, 0}, {0, 0, -4}, {0, -1, 0}, {0, 0, -1}};
    roof.triangles = {{0, 1, 2}, {0, 3, 4}};
    cg::computeVertexNormals(roof);
    REQUIRE(roof.normals.size() == 5);
    // Sum of cross products: (0, 16, 0) + (1, 0, 0).
    CHECK(glm::length(roof.normals[0] - glm::normalize(glm::vec3(1, 16, 0))) < 1e-6f);
    CHECK(roof.normals[1] == glm::vec3(0, 1, 0));
    CHECK(glm::length(roof.normals[3] - glm::vec3(1, 0, 0)) < 1e-6f);

    // Degenerate triangles and an unused vertex: +y, not NaN.
    cg::Mesh broken;
    broken.positions = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {5, 5, 5}};
    broken.triangles = {{0, 1, 2}, {1, 1, 1}};
    cg::computeVertexNormals(broken);
    for (const glm::vec3& n : broken.normals) CHECK(n == glm::vec3(0, 1, 0));

    // On a fine sphere the result approaches the analytic normals.
    cg::Mesh sphere = cg::makeIcosphere(4);
    const std::vector<glm::vec3> analytic = sphere.normals;
    cg::computeVertexNormals(sphere);
    for (size_t i = 0; i < analytic.size(); ++i) CHECK(glm::dot(sphere.normals[i], analytic[i]) > 0.9999f);

    cg::Mesh outOfRange;
    outOfRange.positions = {{0, 0, 0}};
    outOfRange.triangles = {{0, 0, 3}};
    CHECK_THROWS_AS(cg::computeVertexNormals(outOfRange), cg::Error);
}

TEST_CASE("mesh: bounds of positions, zero for an empty mesh", "[mesh]") {
    cg::Mesh mesh;
    glm::vec3 lo(7.0f), hi(7.0f);
    cg::bounds(mesh, lo, hi);
    CHECK(lo == glm::vec3(0.0f));
    CHECK(hi == glm::vec3(0.0f));
    mesh.positions = {{1, -2, 3}, {-4, 5, 0.5f}, {0, 0, 9}};
    cg::bounds(mesh, lo, hi);
    CHECK(lo == glm::vec3(-4, -2, 0.5f));
    CHECK(hi == glm::vec3(1, 5, 9));
    cg::bounds(cg::makeUvSphere(16, 8, 2.0f), lo, hi);
    CHECK(lo.y == -2.0f);
    CHECK(hi.y == 2.0f);
}

// ---------------------------------------------------------------------------------
// loadObj

TEST_CASE("mesh: cube.obj and tetrahedron.obj load, with generated normals pointing out", "[mesh][obj]") {
    const cg::Mesh cube = cg::loadObj(meshFile("cube.obj"));
    checkWellFormed(cube);
    CHECK(cube.name == "cube");
    CHECK(cube.triangleCount() == 12);
    CHECK(cube.vertexCount() == 24);  // 8 positions x 3 face normals
    CHECK(cube.texcoords.size() == 24);
    CHECK(totalArea(cube) == Approx(6.0));
    glm::vec3 lo, hi;
    cg::bounds(cube, lo, hi);
    CHECK(lo == glm::vec3(-0.5f));
    CHECK(hi == glm::vec3(0.5f));
    CHECK(topology(cube).euler() == 2);

    const cg::Mesh tetra = cg::loadObj(meshFile("tetrahedron.obj"));
    checkWellFormed(tetra);
    CHECK(tetra.name == "tetrahedron");
    CHECK(tetra.triangleCount() == 4);
    CHECK(tetra.vertexCount() == 4);
    CHECK(tetra.texcoords.empty());
    // The four faces are alike, so each generated normal points from the centre
    // through its vertex.
    for (size_t i = 0; i < tetra.vertexCount(); ++i) {
        CHECK(glm::length(tetra.normals[i] - glm::normalize(tetra.positions[i])) < 1e-5f);
    }
    CHECK(topology(tetra).euler() == 2);
}

TEST_CASE("mesh: obj quads and convex n-gons are triangulated", "[mesh][obj]") {
    const cg::Mesh quad = cg::loadObj(dataFile("quad.obj"));
    checkWellFormed(quad);
    CHECK(quad.triangleCount() == 2);
    CHECK(quad.vertexCount() == 4);
    CHECK(totalArea(quad) == Approx(4.0));
    for (const glm::uvec3& t : quad.triangles) CHECK(areaVector(quad, t).y > 0.0);

    const cg::Mesh ngons = cg::loadObj(dataFile("ngons.obj"));
    checkWellFormed(ngons);
    CHECK(ngons.triangleCount() == 3 + 4);
    // Pentagon of circumradius 1: (5/2) sin 72 deg; the hexagon: 3. Equal areas
    // summed with and without orientation: no triangle is missing or flipped.
    const double area = 2.5 * std::sin(2.0 * cg::kPi / 5.0) + 3.0;
    CHECK(totalArea(ngons) == Approx(area).epsilon(1e-5));
    glm::dvec3 oriented(0.0);
    for (const glm::uvec3& t : ngons.triangles) oriented += 0.5 * areaVector(ngons, t);
    CHECK(oriented.z == Approx(area).epsilon(1e-5));
    for (const glm::vec3& n : ngons.normals) CHECK(glm::length(n - glm::vec3(0, 0, 1)) < 1e-6f);
}

TEST_CASE("mesh: obj negative indices, CRLF, comments and ignored statements", "[mesh][obj]") {
    const cg::Mesh negative = cg::loadObj(dataFile("negative_indices.obj"));
    checkWellFormed(negative);
    REQUIRE(negative.triangleCount() == 2);
    CHECK(negative.vertexCount() == 4);
    // Each texcoord was written equal to its position's x y.
    for (size_t i = 0; i < negative.vertexCount(); ++i) {
        CHECK(negative.texcoords[i] == glm::vec2(negative.positions[i].x, negative.positions[i].y));
    }
    CHECK(totalArea(negative) == Approx(1.0));

    const cg::Mesh statements = cg::loadObj(dataFile("statements.obj"));
    checkWellFormed(statements);
    CHECK(statements.name == "statements");
    CHECK(statements.triangleCount() == 2);  // l and p make none
    CHECK(statements.vertexCount() == 4);
    CHECK(statements.texcoords.empty());
    CHECK(totalArea(statements) == Approx(1.0));

    // Line numbers count "\r\n" and a lone "\r" (old Mac files) as one line end each.
    const std::string crlf = writeTemp("crlf.obj", "v 0 0 0\r\nv 1 0 0\r\n\r\nv 0 1 0\r\nf 1 2 9\r\n");
    CHECK_THAT(cg::test::errorOf([&] { cg::loadObj(crlf); }), StartsWith(crlf + ":5: ") && Contains("vertex 9 of 3"));
    const std::string cr = writeTemp("cr.obj", "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 9\r");
    CHECK_THAT(cg::test::errorOf([&] { cg::loadObj(cr); }), StartsWith(cr + ":4: ") && Contains("vertex 9 of 3"));
    // A UTF-8 byte order mark and a last line without its newline.
    const cg::Mesh bom = cg::loadObj(writeTemp("bom.obj", "\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3"));
    CHECK(bom.triangleCount() == 1);
    CHECK(bom.vertexCount() == 3);
}

TEST_CASE("mesh: obj file normals are normalized, missing or zero ones generated", "[mesh][obj]") {
    const cg::Mesh mesh = cg::loadObj(dataFile("partial_normals.obj"));
    checkWellFormed(mesh);
    CHECK(mesh.triangleCount() == 2);
    // Position 1 appears with two texcoords (and with and without a normal): split.
    CHECK(mesh.vertexCount() == 6);
    for (const glm::vec3& n : mesh.normals) {
        CHECK(std::isfinite(n.x));
        CHECK(glm::length(n - glm::vec3(0, 0, 1)) < 1e-6f);
    }
    CHECK(mesh.texcoords.size() == 6);
}

TEST_CASE("mesh: malformed obj files throw cg::Error naming the file and the line", "[mesh][obj]") {
    struct Case {
        const char* file;
        int line;          // 0: the message names the file only
        const char* says;  // part of the message
    };
    const Case cases[] = {
        {"bad_index.obj", 7, "face refers to vertex 9 of 4"},
        {"index_zero.obj", 4, "vertex 0; OBJ indices start at 1"},
        {"bad_number.obj", 3, "'abc' is not a number"},
        {"decimal_comma.obj", 2, "'1,5' is not a number"},
        {"two_vertex_face.obj", 6, "face has 2 vertices; a face needs at least 3"},
        {"nan.obj", 3, "'nan' is not a finite number"},
        {"inf.obj", 4, "'1e999' is not a finite number"},
        {"bad_texcoord_index.obj", 6, "face refers to texcoord 3 of 2"},
        {"bad_normal_index.obj", 6, "face refers to normal 2 of 1"},
        {"negative_out_of_range.obj", 4, "face refers to vertex -4, counting back"},
        {"forward_reference.obj", 2, "face refers to vertex 1 of 0"},
        {"mixed_forms.obj", 6, "face mixes the forms v/vt and v//vn"},
        {"continuation.obj", 4, "line continuation"},
        {"concave.obj", 8, "not convex"},
        {"comment_after_face.obj", 4, "comment after the indices"},
        {"vn_two_numbers.obj", 4, "'vn' has 2 numbers"},
        {"first_problem.obj", 4, "'x' is not a number"},
        {"binary_png.obj", 1, "not an OBJ statement"},
        {"binary_nul.obj", 3, "byte 0x00 is not text"},
        {"no_faces.obj", 0, "has no faces"},
        {"empty.obj", 0, "is empty"},
        {"does_not_exist.obj", 0, "cannot open: No such file or directory"},
    };
    for (const Case& c : cases) {
        const std::string path = dataFile(c.file);
        const std::string where = c.line > 0 ? path + ":" + std::to_string(c.line) + ": " : path + ": ";
        INFO(c.file);
        CHECK_THAT(cg::test::errorOf([&] { cg::loadObj(path); }), StartsWith(where) && Contains(c.says));
    }
    // A folder opens but does not read.
    CHECK_THAT(cg::test::errorOf([] { cg::loadObj(CG_TEST_DATA_DIR); }), Contains("cannot read"));
}

TEST_CASE("mesh: a 1M-triangle obj loads in about a second", "[mesh][obj]") {
    // A height field of n x n quads (2 n^2 triangles), positions only, as the big
    // scanned meshes (the Stanford bunny, the dragon) come: the normals are generated.
    const int n = 708;  // 1,002,528 triangles
    std::string path;
    {
        // to_chars rather than snprintf: writing the file should not take longer
        // than reading it.
        std::string text;
        text.reserve(size_t(30) * size_t(n + 1) * size_t(n + 1) + size_t(44) * size_t(n) * size_t(n));
        char buffer[32];
        auto put = [&](auto value, auto... format) {
            text.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, value, format...).ptr);
        };
        for (int i = 0; i <= n; ++i) {
            for (int j = 0; j <= n; ++j) {
                const float x = float(j) / n, z = float(i) / n;
                text += "v ";
                put(x, std::chars_format::fixed, 5);
                text += ' ';
                put(0.1f * std::sin(6.0f * x) * std::cos(5.0f * z), std::chars_format::fixed, 5);
                text += ' ';
                put(-z, std::chars_format::fixed, 5);
                text += '\n';
            }
        }
        auto triangle = [&](int a, int b, int c) {
            text += "f ";
            put(a);
            text += ' ';
            put(b);
            text += ' ';
            put(c);
            text += '\n';
        };
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) {
                const int a = i * (n + 1) + j + 1, b = a + 1, c = a + n + 2, d = a + n + 1;
                triangle(a, b, c);
                triangle(a, c, d);
            }
        }
        path = writeTemp("grid_1m.obj", text);
    }

    const auto start = std::chrono::steady_clock::now();
    const cg::Mesh mesh = cg::loadObj(path);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    WARN("loadObj of " << mesh.triangleCount() << " triangles took " << seconds << " s");
    CHECK(mesh.triangleCount() == size_t(2) * n * n);
    CHECK(mesh.vertexCount() == size_t(n + 1) * (n + 1));
    CHECK(mesh.texcoords.empty());
    size_t upward = 0;
    for (const glm::vec3& normal : mesh.normals) {
        upward += normal.y > 0.5f && std::fabs(glm::length(normal) - 1.0f) < 1e-5f;
    }
    CHECK(upward == mesh.vertexCount());
    // Generous for slow or busy CI machines; on a desktop it takes about a second.
    CHECK(seconds < 10.0);
    std::filesystem::remove(path);
}
