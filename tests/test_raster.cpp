// Tests of the software rasterizer (cg/raster/rasterizer.h): the fill rule (meshes are
// watertight and nothing is drawn twice), coverage against a per-pixel evaluation of the
// edge functions, the pixel-centre rule, the depth test, culling, near-plane clipping,
// perspective-correct and affine interpolation, huge triangles, determinism across
// thread counts, the statistics, and wrong input.
//
// Coverage is read from the image: a fragment stage that returns white on a black
// background. Shading is deferred (each pixel is shaded once, whatever the overdraw),
// so "covered exactly once" is checked by drawing each triangle in a frame of its own
// and adding up the masks.
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "cg/error.h"
#include "cg/image.h"
#include "cg/mesh.h"
#include "cg/raster/rasterizer.h"
#include "cg/math.h"

using cg::raster::DrawOptions;
using cg::raster::Interpolation;
using cg::raster::Rasterizer;
using cg::raster::Vertex;

namespace {


glm::vec3 white(const float*, uint32_t, const void*) {
    return glm::vec3(1.0f);
}
glm::vec3 firstThree(const float* a, uint32_t, const void*) {
    return glm::vec3(a[0], a[1], a[2]);
}
glm::vec3 firstOne(const float* a, uint32_t, const void*) {
    return glm::vec3(a[0], 0.0f, 0.0f);
}

// A vertex at pixel coordinates (x right, y down: as the image is indexed), at depth
// `depth` in [0, 1], with the clip coordinates scaled by w (the same point on the screen).
Vertex atPixel(int width, int height, double x, double y, double depth = 0.5, double w = 1.0) {
    Vertex v;
    v.clip = glm::vec4(float((2.0 * x / width - 1.0) * w), float((1.0 - 2.0 * y / height) * w),
                       float((2.0 * depth - 1.0) * w), float(w));
    return v;
}

DrawOptions noCulling(int attributeCount = 0) {
    DrawOptions o;
    o.cullBackFaces = false;
    o.attributeCount = attributeCount;
    return o;
}

// Which pixels are not the (black) background.
std::vector<int> coverage(const cg::Image& image) {
    std::vector<int> mask(image.pixels.size());
    for (size_t i = 0; i < mask.size(); ++i) mask[i] = image.pixels[i] != glm::vec3(0.0f) ? 1 : 0;
    return mask;
}

// How many of the triangles cover each pixel, each drawn in a frame of its own.
std::vector<int> coverageCount(Rasterizer& r, int width, int height, const std::vector<Vertex>& vertices,
                               const std::vector<glm::uvec3>& triangles) {
    std::vector<int> count(size_t(width) * size_t(height), 0);
    for (const glm::uvec3& t : triangles) {
        r.begin(width, height, glm::vec3(0.0f));
        r.draw(vertices, {t}, noCulling(), white, nullptr);
        const std::vector<int> mask = coverage(r.finish());
        for (size_t i = 0; i < count.size(); ++i) count[i] += mask[i];
    }
    return count;
}

// How far an interpolated value may be from the analytic one: the vertices are snapped
// to 1/256 pixel, which moves what the triangle shows by up to that much (a bit more,
// with three vertices): 1/128 of the value's change over one pixel, plus float rounding.
double snappingTolerance(double value, double valueNextX, double valueNextY) {
    return (std::fabs(valueNextX - value) + std::fabs(valueNextY - value)) / 128.0 +
           1e-5 * std::max(1.0, std::fabs(value));
}

// Checks that every pixel is covered exactly once, naming the first that is not.
void requireCoveredOnce(const std::vector<int>& count, int width) {
    int wrong = 0;
    for (size_t i = 0; i < count.size(); ++i) {
        if (count[i] != 1) {
            if (wrong++ == 0) {
                UNSCOPED_INFO("pixel (" << i % size_t(width) << ", " << i / size_t(width) << ") is covered "
                                        << count[i] << " times");
            }
        }
    }
    CHECK(wrong == 0);
}

// A grid of (cols + 1) x (rows + 1) vertices over [x0, x1] x [y0, y1] in pixels, inner
// vertices moved by up to `jitter` pixels; each cell split into two triangles along a
// diagonal chosen at random.
void grid(int width, int height, int cols, int rows, double x0, double y0, double x1, double y1,
          double jitter, unsigned seed, std::vector<Vertex>& vertices, std::vector<glm::uvec3>& triangles) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> offset(-jitter, jitter);
    vertices.clear();
    triangles.clear();
    for (int j = 0; j <= rows; ++j) {
        for (int i = 0; i <= cols; ++i) {
            double x = x0 + (x1 - x0) * i / cols, y = y0 + (y1 - y0) * j / rows;
            if (i > 0 && i < cols && j > 0 && j < rows) {
                x += offset(rng);
                y += offset(rng);
            }
            vertices.push_back(atPixel(width, height, x, y));
        }
    }
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < cols; ++i) {
            const unsigned a = unsigned(j * (cols + 1) + i), b = a + 1, c = a + unsigned(cols + 1), d = c + 1;
            if (rng() & 1u) {
                triangles.push_back({a, b, d});
                triangles.push_back({a, d, c});
            } else {
                triangles.push_back({a, b, c});
                triangles.push_back({b, d, c});
            }
        }
    }
}

// The quad [x0, x1] x [y0, y1] in pixels as two triangles, front-facing (counter-clockwise
// in normalized device coordinates, where y points up).
void addRectangle(int width, int height, double x0, double y0, double x1, double y1,
                  std::vector<Vertex>& vertices, std::vector<glm::uvec3>& triangles, double depth = 0.5) {
    const unsigned base = unsigned(vertices.size());
    vertices.push_back(atPixel(width, height, x0, y1, depth));  // bottom left on the screen
    vertices.push_back(atPixel(width, height, x1, y1, depth));
    vertices.push_back(atPixel(width, height, x1, y0, depth));
    vertices.push_back(atPixel(width, height, x0, y0, depth));
    triangles.push_back({base, base + 1, base + 2});
    triangles.push_back({base, base + 2, base + 3});
}

// The point where the ray through (x, y) on the screen (in pixels; a pixel's centre is at
// + 0.5) meets the plane dot(n, p) = d, for a camera at the origin looking down -z with
// the given vertical field of view.
glm::dvec3 rayHit(int width, int height, double x, double y, double fovY, glm::dvec3 n, double d) {
    const double ndcX = 2.0 * x / width - 1.0, ndcY = 1.0 - 2.0 * y / height;
    const double t = std::tan(fovY / 2);
    const glm::dvec3 direction(ndcX * t * width / height, ndcY * t, -1.0);
    return direction * (d / glm::dot(n, direction));
}

bool allFinite(const cg::Image& image) {
    for (const glm::vec3& p : image.pixels) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return false;
    }
    return true;
}

}  // namespace

TEST_CASE("raster: fill rule: a jittered grid of triangles covers every pixel exactly once", "[raster]") {
    Rasterizer r(2);
    // Sizes that cross tile boundaries (64 pixels), odd cell sizes and subpixel jitter;
    // the outer vertices lie beyond the image, so the grid covers all of it.
    struct Case {
        int width, height, cols, rows;
        double jitter;
        unsigned seed;
    };
    const Case cases[] = {
        {37, 29, 5, 4, 2.3, 1}, {150, 90, 7, 5, 6.0, 2}, {70, 70, 3, 9, 0.004, 3}, {96, 80, 12, 10, 1.7, 4}};
    for (const Case& c : cases) {
        INFO(c.width << "x" << c.height << ", " << c.cols << "x" << c.rows << " cells");
        std::vector<Vertex> vertices;
        std::vector<glm::uvec3> triangles;
        grid(c.width, c.height, c.cols, c.rows, -1.3, -2.1, c.width + 0.7, c.height + 1.9, c.jitter, c.seed,
             vertices, triangles);
        requireCoveredOnce(coverageCount(r, c.width, c.height, vertices, triangles), c.width);
    }
}

TEST_CASE(
    "raster: fill rule: edges through pixel centres and a fan around a vertex cover every pixel exactly once",
    "[raster]") {
    Rasterizer r(2);
    const int width = 80, height = 72;
    std::vector<Vertex> vertices;
    std::vector<glm::uvec3> triangles;
    SECTION("a grid with its vertices on pixel centres") {
        // Every horizontal, vertical and diagonal edge passes through pixel centres: only
        // the top-left rule decides who owns them.
        grid(width, height, 12, 11, -8.5, -7.5, width + 7.5, height + 8.5, 0.0, 5, vertices,
             triangles);  // 8 px cells
        requireCoveredOnce(coverageCount(r, width, height, vertices, triangles), width);
    }
    SECTION("a fan around a pixel centre and around a pixel corner") {
        for (const glm::dvec2 centre :
             {glm::dvec2(40.5, 33.5), glm::dvec2(64.0, 64.0), glm::dvec2(17.25, 50.125)}) {
            vertices.clear();
            triangles.clear();
            vertices.push_back(atPixel(width, height, centre.x, centre.y));
            const int spokes = 24;
            for (int i = 0; i < spokes; ++i) {
                // Spokes every 15 degrees (some horizontal, vertical, at 45 degrees), far out.
                const double a = 2.0 * cg::kPi * i / spokes;
                vertices.push_back(
                    atPixel(width, height, centre.x + 300.0 * std::cos(a), centre.y + 300.0 * std::sin(a)));
            }
            for (int i = 0; i < spokes; ++i) {
                triangles.push_back({0u, unsigned(1 + i), unsigned(1 + (i + 1) % spokes)});
            }
            INFO("fan around (" << centre.x << ", " << centre.y << ")");
            requireCoveredOnce(coverageCount(r, width, height, vertices, triangles), width);
        }
    }
}

TEST_CASE(
    "raster: coverage matches a per-pixel evaluation of the edge functions, for triangles of every size",
    "[raster]") {
    // The image is 256 pixels square and the vertices sit on the 1/256-pixel grid, so the
    // clip coordinates, the viewport transform and the snapping are all exact: the
    // reference knows the fixed-point vertices. Small, narrow, large and huge triangles go
    // through different paths of the rasterizer (and across tiles); all must agree with
    // the definition: a pixel centre is covered when every edge function is positive, or
    // zero on a top or left edge.
    const int size = 256;
    Rasterizer r(2);
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int checked = 0;
    for (int t = 0; t < 400; ++t) {
        const double extent = std::pow(2.0, -1.0 + 10.0 * unit(rng));  // 0.5 to 512 pixels
        const double cx = -32.0 + (size + 64.0) * unit(rng), cy = -32.0 + (size + 64.0) * unit(rng);
        int64_t fx[3], fy[3];  // in 1/256 pixels, y down
        std::vector<Vertex> vertices(3);
        for (int k = 0; k < 3; ++k) {
            fx[k] = int64_t(std::floor((cx + extent * (unit(rng) - 0.5)) * 256.0));
            fy[k] = int64_t(std::floor((cy + extent * (unit(rng) - 0.5)) * 256.0));
            if (t % 3 == 0) {  // on pixel centres: edges through centres, where the fill rule decides
                fx[k] = (fx[k] >> 8) * 256 + 128;
                fy[k] = (fy[k] >> 8) * 256 + 128;
            }
            if (t % 7 == 0 && k == 2) fy[k] = fy[1];   // some horizontal edges
            if (t % 11 == 0 && k == 2) fx[k] = fx[0];  // and some vertical ones
            vertices[size_t(k)] = atPixel(size, size, double(fx[k]) / 256.0, double(fy[k]) / 256.0);
        }
        r.begin(size, size, glm::vec3(0.0f));
        r.draw(vertices, {{0, 1, 2}}, noCulling(), white, nullptr);
        const std::vector<int> mask = coverage(r.finish());

        // The reference: orient the triangle to positive area (y down), then the edge
        // functions with the top-left rule.
        int64_t area = (fx[1] - fx[0]) * (fy[2] - fy[0]) - (fy[1] - fy[0]) * (fx[2] - fx[0]);
        if (area < 0) {
            std::swap(fx[1], fx[2]);
            std::swap(fy[1], fy[2]);
            area = -area;
        }
        int wrong = 0, covered = 0;
        for (int y = 0; y < size; ++y) {
            for (int x = 0; x < size; ++x) {
                const int64_t px = 256 * x + 128, py = 256 * y + 128;
                bool inside = area > 0;
                for (int k = 0; k < 3; ++k) {
                    const int a = (k + 1) % 3, b = (k + 2) % 3;
                    const int64_t dx = fx[b] - fx[a], dy = fy[b] - fy[a];
                    const int64_t e = dx * (py - fy[a]) - dy * (px - fx[a]);
                    const bool topLeft = dy < 0 || (dy == 0 && dx > 0);
                    inside = inside && (e > 0 || (e == 0 && topLeft));
                }
                covered += inside;
                if (inside != (mask[size_t(y) * size + size_t(x)] != 0) && wrong++ == 0) {
                    UNSCOPED_INFO("triangle " << t << " (extent " << extent << " px): pixel (" << x << ", "
                                              << y << ") is " << (inside ? "inside" : "outside"));
                }
            }
        }
        CHECK(wrong == 0);
        checked += covered;
    }
    CHECK(checked > 100000);
}

TEST_CASE(
    "raster: pixel-centre rule: axis-aligned rectangles cover exactly the pixels whose centres they hold",
    "[raster]") {
    Rasterizer r(1);
    const int width = 32, height = 24;
    struct Case {
        double x0, y0, x1, y1;
        int px0, py0, px1, py1;  // the covered pixels, inclusive; px0 > px1 for none
    };
    const Case cases[] = {
        {2, 3, 7, 5, 2, 3, 6, 4},                  // integer bounds: centres well inside
        {2.5, 3.5, 7.5, 5.5, 2, 3, 6, 4},          // centres on all four edges: left and top own them
        {2.3, 3.3, 7.7, 5.7, 2, 3, 7, 5},          // subpixel bounds
        {2.3, 1, 2.7, 9, 2, 1, 2, 8},              // a column one pixel wide
        {2.6, 1, 3.4, 9, 1, 0, 0, -1},             // between the centres 2.5 and 3.5: nothing
        {10.5, 10.5, 11.5, 11.5, 10, 10, 10, 10},  // one pixel, its centre at the top-left corner
        {-5, -5, 3, 40, 0, 0, 2, 23},              // cut by the image's edges
        {0, 0, 32, 24, 0, 0, 31, 23},              // the whole image
    };
    for (const Case& c : cases) {
        INFO("rectangle [" << c.x0 << ", " << c.x1 << "] x [" << c.y0 << ", " << c.y1 << "]");
        std::vector<Vertex> vertices;
        std::vector<glm::uvec3> triangles;
        addRectangle(width, height, c.x0, c.y0, c.x1, c.y1, vertices, triangles);
        r.begin(width, height, glm::vec3(0.0f));
        r.draw(vertices, triangles, DrawOptions{}, white, nullptr);
        const cg::Image image = r.finish();
        int wrong = 0, covered = 0;
        for (int y = 0; y < height; ++y) {
            for (int x = 0; x < width; ++x) {
                const bool expected = x >= c.px0 && x <= c.px1 && y >= c.py0 && y <= c.py1;
                const bool is = image.at(x, y) != glm::vec3(0.0f);
                covered += is;
                if (is != expected && wrong++ == 0) UNSCOPED_INFO("pixel (" << x << ", " << y << ") differs");
            }
        }
        CHECK(wrong == 0);
        const int expectedCount = c.px0 > c.px1 ? 0 : (c.px1 - c.px0 + 1) * (c.py1 - c.py0 + 1);
        CHECK(covered == expectedCount);
        CHECK(r.statistics().fragmentsShaded == uint64_t(expectedCount));
    }
}

TEST_CASE("raster: depth test: the nearer triangle wins whatever the order", "[raster]") {
    Rasterizer r(2);
    const int width = 100, height = 80;
    auto red = [](const float*, uint32_t, const void*) { return glm::vec3(1, 0, 0); };
    auto blue = [](const float*, uint32_t, const void*) { return glm::vec3(0, 0, 1); };
    // Two rectangles overlapping in [40, 60] x [20, 50]; the red one is nearer.
    std::vector<Vertex> nearVertices, farVertices;
    std::vector<glm::uvec3> nearTriangles, farTriangles;
    addRectangle(width, height, 10, 20, 60, 50, nearVertices, nearTriangles, 0.3);
    addRectangle(width, height, 40, 10, 90, 70, farVertices, farTriangles, 0.7);
    for (const bool nearFirst : {true, false}) {
        INFO((nearFirst ? "near drawn first" : "far drawn first"));
        r.begin(width, height, glm::vec3(0.0f));
        if (nearFirst) r.draw(nearVertices, nearTriangles, DrawOptions{}, red, nullptr);
        r.draw(farVertices, farTriangles, DrawOptions{}, blue, nullptr);
        if (!nearFirst) r.draw(nearVertices, nearTriangles, DrawOptions{}, red, nullptr);
        const cg::Image image = r.finish();
        CHECK(image.at(50, 30) == glm::vec3(1, 0, 0));  // the overlap
        CHECK(image.at(20, 30) == glm::vec3(1, 0, 0));
        CHECK(image.at(80, 30) == glm::vec3(0, 0, 1));
        CHECK(image.at(50, 60) == glm::vec3(0, 0, 1));
        CHECK(image.at(5, 5) == glm::vec3(0.0f));
        CHECK(r.statistics().fragmentsShaded == uint64_t(50 * 30 + 50 * 60 - 20 * 30));
    }
    SECTION("a depth plane that tilts: the surfaces cross, each wins on its side") {
        // A rectangle at depth 0.5 and one going from depth 0.2 (left) to 0.8 (right).
        std::vector<Vertex> tilted;
        std::vector<glm::uvec3> triangles;
        addRectangle(width, height, 0, 0, 100, 80, tilted, triangles);
        for (Vertex& v : tilted) v.clip.z = v.clip.x < 0 ? -0.6f : 0.6f;  // w = 1: depth 0.2 or 0.8
        std::vector<Vertex> flat;
        std::vector<glm::uvec3> flatTriangles;
        addRectangle(width, height, 0, 0, 100, 80, flat, flatTriangles, 0.5);
        r.begin(width, height, glm::vec3(0.0f));
        r.draw(flat, flatTriangles, DrawOptions{}, blue, nullptr);
        r.draw(tilted, triangles, DrawOptions{}, red, nullptr);
        const cg::Image image = r.finish();
        for (int y = 0; y < height; y += 7) {
            CHECK(image.at(30, y) == glm::vec3(1, 0, 0));
            CHECK(image.at(70, y) == glm::vec3(0, 0, 1));
        }
    }
}

TEST_CASE(
    "raster: back faces (clockwise in normalized device coordinates) are culled, and kept with culling off",
    "[raster]") {
    Rasterizer r(2);
    const int width = 64, height = 64;
    // Counter-clockwise in NDC (y up): (-0.5, -0.5), (0.5, -0.5), (0, 0.5).
    std::vector<Vertex> vertices(3);
    vertices[0].clip = glm::vec4(-0.5f, -0.5f, 0.0f, 1.0f);
    vertices[1].clip = glm::vec4(0.5f, -0.5f, 0.0f, 1.0f);
    vertices[2].clip = glm::vec4(0.0f, 0.5f, 0.0f, 1.0f);
    const std::vector<glm::uvec3> front = {{0, 1, 2}}, back = {{0, 2, 1}};

    auto count = [&](const std::vector<glm::uvec3>& triangles, bool cull) {
        DrawOptions o;
        o.cullBackFaces = cull;
        r.begin(width, height, glm::vec3(0.0f));
        r.draw(vertices, triangles, o, white, nullptr);
        const std::vector<int> mask = coverage(r.finish());
        int n = 0;
        for (int m : mask) n += m;
        return n;
    };
    const int frontPixels = count(front, true);
    CHECK(frontPixels > 400);  // about a quarter of the image's 4096 pixels
    CHECK(r.statistics().trianglesCulled == 0);
    CHECK(count(back, true) == 0);
    CHECK(r.statistics().trianglesCulled == 1);
    CHECK(count(back, false) == frontPixels);
    CHECK(count(front, false) == frontPixels);
    CHECK(r.statistics().trianglesCulled == 0);

    // The apex is at the top of the image: row 0 is the top, NDC y points up.
    r.begin(width, height, glm::vec3(0.0f));
    r.draw(vertices, front, DrawOptions{}, white, nullptr);
    const cg::Image image = r.finish();
    CHECK(image.at(32, 20) == glm::vec3(1.0f));
    CHECK(image.at(32, 44) == glm::vec3(1.0f));
    CHECK(image.at(20, 20) == glm::vec3(0.0f));
    CHECK(image.at(20, 44) == glm::vec3(1.0f));
}

TEST_CASE(
    "raster: near-plane clipping: the visible part is drawn with the right attributes, a triangle behind "
    "is dropped",
    "[raster]") {
    Rasterizer r(2);
    const int width = 96, height = 64;
    const double fovY = glm::radians(60.0);
    const glm::mat4 projection = glm::perspective(float(fovY), float(width) / float(height), 0.1f, 100.0f);
    // A ground triangle at y = -0.5 reaching behind the camera (at the origin, looking
    // down -z); its attributes are its world position.
    const glm::vec3 world[3] = {{-2.0f, -0.5f, -4.0f}, {2.0f, -0.5f, -4.0f}, {0.0f, -0.5f, 3.0f}};
    std::vector<Vertex> vertices(3);
    for (int k = 0; k < 3; ++k) {
        vertices[size_t(k)].clip = projection * glm::vec4(world[k], 1.0f);
        for (int c = 0; c < 3; ++c) vertices[size_t(k)].attributes[c] = world[k][c];
    }
    REQUIRE(vertices[2].clip.w < 0.0f);  // truly behind the eye
    r.begin(width, height, glm::vec3(0.0f));
    r.draw(vertices, {{0, 1, 2}}, noCulling(3), firstThree, nullptr);
    const cg::Image image = r.finish();
    REQUIRE(allFinite(image));
    CHECK(r.statistics().trianglesClipped >= 1);
    CHECK(r.statistics().trianglesClipped <= 2);

    // Every pixel below the horizon whose ray meets the triangle shows that point.
    int checked = 0, wrong = 0;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const glm::vec3 c = image.at(x, y);
            const bool covered = c != glm::vec3(0.0f);
            const double ndcY = 1.0 - 2.0 * (y + 0.5) / height;
            if (ndcY >= -0.05) {  // at or above the horizon (and the grazing rows next to it)
                if (covered && ndcY >= 0.0) ++wrong;
                continue;
            }
            const glm::dvec3 p = rayHit(width, height, x + 0.5, y + 0.5, fovY, glm::dvec3(0, 1, 0), -0.5);
            const glm::dvec3 px = rayHit(width, height, x + 1.5, y + 0.5, fovY, glm::dvec3(0, 1, 0), -0.5);
            const glm::dvec3 py = rayHit(width, height, x + 0.5, y + 1.5, fovY, glm::dvec3(0, 1, 0), -0.5);
            // Inside the triangle (in x-z), with a margin of a pixel's footprint.
            const double footprint = 2.0 * -p.z / height;
            auto side = [&](glm::vec3 a, glm::vec3 b) {
                return ((b.x - a.x) * (p.z - a.z) - (b.z - a.z) * (p.x - a.x)) /
                       std::hypot(double(b.x - a.x), double(b.z - a.z));
            };
            // Signed distances to the edges, positive inside (the vertices run clockwise in x-z).
            const double s0 = side(world[0], world[1]), s1 = side(world[1], world[2]),
                         s2 = side(world[2], world[0]);
            const bool inside = s0 > footprint && s1 > footprint && s2 > footprint;
            const bool outside = s0 < -footprint || s1 < -footprint || s2 < -footprint;
            if (inside != outside) {
                if (covered != inside && wrong++ == 0) {
                    UNSCOPED_INFO("pixel (" << x << ", " << y << ") is " << (covered ? "" : "not ")
                                            << "covered");
                }
                if (inside) {
                    ++checked;
                    if (c.y != -0.5f) ++wrong;  // constant along the clipped edges as well
                    if (std::fabs(c.x - p.x) > snappingTolerance(p.x, px.x, py.x) ||
                        std::fabs(c.z - p.z) > snappingTolerance(p.z, px.z, py.z)) {
                        if (wrong++ == 0) {
                            UNSCOPED_INFO("pixel (" << x << ", " << y << ") shows (" << c.x << ", " << c.z
                                                    << "), the ray meets (" << p.x << ", " << p.z << ")");
                        }
                    }
                }
            }
        }
    }
    CHECK(wrong == 0);
    CHECK(checked > 1000);

    SECTION("a triangle wholly behind the near plane is dropped") {
        std::vector<Vertex> behind(3);
        const glm::vec3 p[3] = {{-1, -1, -0.05f}, {1, -1, -0.05f}, {0, 1, 2.0f}};
        for (int k = 0; k < 3; ++k) behind[size_t(k)].clip = projection * glm::vec4(p[k], 1.0f);
        r.begin(width, height, glm::vec3(0.0f));
        r.draw(behind, {{0, 1, 2}}, noCulling(), white, nullptr);
        const cg::Image none = r.finish();
        CHECK(r.statistics().trianglesCulled == 1);
        CHECK(r.statistics().trianglesClipped == 0);
        CHECK(r.statistics().fragmentsShaded == 0);
        for (const glm::vec3& q : none.pixels) REQUIRE(q == glm::vec3(0.0f));
    }
}

TEST_CASE(
    "raster: perspective-correct interpolation matches the analytic value, affine interpolation does not",
    "[raster]") {
    Rasterizer r(2);
    const int width = 128, height = 96;
    const double fovY = glm::radians(50.0);
    const glm::mat4 projection = glm::perspective(float(fovY), float(width) / float(height), 0.5f, 50.0f);
    // A floor quad at y = -1 from z = -1.5 to z = -30, steeply slanted to the view; the
    // attribute is a texture coordinate v along it.
    const float zNear = -1.5f, zFar = -30.0f;
    const glm::vec3 corners[4] = {{-4, -1, zNear}, {4, -1, zNear}, {4, -1, zFar}, {-4, -1, zFar}};
    const float v[4] = {0.0f, 0.0f, 1.0f, 1.0f};
    std::vector<Vertex> vertices(4);
    for (int k = 0; k < 4; ++k) {
        vertices[size_t(k)].clip = projection * glm::vec4(corners[k], 1.0f);
        vertices[size_t(k)].attributes[0] = v[k];
    }
    const std::vector<glm::uvec3> triangles = {{0, 1, 2}, {0, 2, 3}};  // counter-clockwise seen from above

    auto render = [&](Interpolation mode) {
        DrawOptions o;
        o.attributeCount = 1;
        o.interpolation = mode;
        r.begin(width, height, glm::vec3(-1.0f));
        r.draw(vertices, triangles, o, firstOne, nullptr);
        return r.finish();
    };
    const cg::Image perspective = render(Interpolation::Perspective);
    const cg::Image affine = render(Interpolation::Affine);
    REQUIRE(allFinite(perspective));
    REQUIRE(allFinite(affine));
    int checked = 0;
    double largestError = 0.0, largestAffineError = 0.0;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            auto expected = [&](double sx, double sy) {
                return (rayHit(width, height, sx, sy, fovY, glm::dvec3(0, 1, 0), -1.0).z - zNear) /
                       (zFar - zNear);
            };
            const glm::dvec3 p = rayHit(width, height, x + 0.5, y + 0.5, fovY, glm::dvec3(0, 1, 0), -1.0);
            const double margin = 0.2;  // well inside the quad
            if (!(p.z < zNear - margin && p.z > zFar + margin && std::fabs(p.x) < 4 - margin)) continue;
            const double analytic = expected(x + 0.5, y + 0.5);
            REQUIRE(perspective.at(x, y).x >= 0.0f);  // covered
            const double tolerance =
                snappingTolerance(analytic, expected(x + 1.5, y + 0.5), expected(x + 0.5, y + 1.5));
            largestError = std::max(largestError, std::fabs(perspective.at(x, y).x - analytic) / tolerance);
            largestAffineError = std::max(largestAffineError, std::fabs(affine.at(x, y).x - analytic));
            ++checked;
        }
    }
    CHECK(checked > 2000);
    CHECK(largestError <= 1.0);       // in units of the snapping tolerance
    CHECK(largestAffineError > 0.1);  // the distortion affine interpolation is shown for
}

TEST_CASE("raster: a constant attribute stays exactly constant", "[raster]") {
    Rasterizer r(2);
    const int width = 90, height = 70;
    const float values[3] = {0.3f, -1234.567f, 1e-7f};
    const glm::mat4 projection =
        glm::perspective(glm::radians(70.0f), float(width) / float(height), 0.1f, 10.0f);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-3.0f, 3.0f);
    std::vector<Vertex> vertices;
    std::vector<glm::uvec3> triangles;
    for (int t = 0; t < 60; ++t) {  // random triangles in front of and behind the camera: some are clipped
        for (int k = 0; k < 3; ++k) {
            Vertex vertex;
            vertex.clip = projection * glm::vec4(u(rng), u(rng), u(rng) - 2.0f, 1.0f);
            for (int c = 0; c < 3; ++c) vertex.attributes[c] = values[c];
            vertices.push_back(vertex);
        }
        triangles.push_back({unsigned(3 * t), unsigned(3 * t + 1), unsigned(3 * t + 2)});
    }
    for (const Interpolation mode : {Interpolation::Perspective, Interpolation::Affine}) {
        DrawOptions o = noCulling(3);
        o.interpolation = mode;
        r.begin(width, height, glm::vec3(values[0], values[1], values[2]));
        r.draw(vertices, triangles, o, firstThree, nullptr);
        const cg::Image image = r.finish();
        CHECK(r.statistics().trianglesClipped > 0);
        CHECK(r.statistics().fragmentsShaded > 1000);
        int wrong = 0;
        for (const glm::vec3& p : image.pixels) wrong += p != glm::vec3(values[0], values[1], values[2]);
        CHECK(wrong == 0);
    }
}

namespace {

// A scene with all the paths: a sphere of small triangles, big overlapping ones,
// triangles crossing the near plane, attributes; rendered with the given threads.
struct SceneResult {
    cg::Image image;
    cg::raster::Statistics stats;
};

glm::vec3 shadeScene(const float* a, uint32_t triangle, const void*) {
    return glm::vec3(a[0] * a[3], a[1] + float(triangle % 7) * 0.01f, a[2]);
}

SceneResult renderScene(int threads, int width, int height) {
    Rasterizer r(threads);
    const glm::mat4 projection =
        glm::perspective(glm::radians(60.0f), float(width) / float(height), 0.1f, 50.0f);
    const glm::mat4 view = glm::lookAt(glm::vec3(0.3f, 0.4f, 2.5f), glm::vec3(0.0f), glm::vec3(0, 1, 0));
    r.begin(width, height, glm::vec3(0.1f, 0.2f, 0.3f));
    const cg::Mesh sphere = cg::makeUvSphere(96, 48);
    std::vector<Vertex> vertices(sphere.vertexCount());
    for (size_t i = 0; i < vertices.size(); ++i) {
        vertices[i].clip = projection * view * glm::vec4(sphere.positions[i], 1.0f);
        for (int c = 0; c < 3; ++c) vertices[i].attributes[c] = sphere.normals[i][c] * 0.5f + 0.5f;
        vertices[i].attributes[3] = sphere.positions[i].y;
    }
    DrawOptions o;
    o.attributeCount = 4;
    r.draw(vertices, sphere.triangles, o, shadeScene, nullptr);

    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-4.0f, 4.0f);
    std::vector<Vertex> loose;
    std::vector<glm::uvec3> triangles;
    for (int t = 0; t < 300; ++t) {
        for (int k = 0; k < 3; ++k) {
            Vertex v;
            v.clip = projection * view * glm::vec4(u(rng), u(rng), u(rng), 1.0f);
            for (int c = 0; c < 4; ++c) v.attributes[c] = u(rng);
            loose.push_back(v);
        }
        triangles.push_back({unsigned(3 * t), unsigned(3 * t + 1), unsigned(3 * t + 2)});
    }
    o.cullBackFaces = false;
    o.interpolation = Interpolation::Affine;
    r.draw(loose, triangles, o, shadeScene, nullptr);
    SceneResult result;
    result.image = r.finish();
    result.stats = r.statistics();
    return result;
}

}  // namespace

TEST_CASE("raster: the image is bit-identical for 1, 2 and 4 threads", "[raster]") {
    for (const glm::ivec2 size : {glm::ivec2(200, 150), glm::ivec2(333, 257)}) {
        const SceneResult one = renderScene(1, size.x, size.y);
        REQUIRE(one.stats.fragmentsShaded > 10000);
        REQUIRE(one.stats.trianglesClipped > 0);
        for (const int threads : {2, 4}) {
            INFO(threads << " threads, " << size.x << "x" << size.y);
            const SceneResult many = renderScene(threads, size.x, size.y);
            REQUIRE(many.image.pixels.size() == one.image.pixels.size());
            CHECK(std::memcmp(many.image.pixels.data(), one.image.pixels.data(),
                              one.image.pixels.size() * sizeof(glm::vec3)) == 0);
            CHECK(many.stats.trianglesIn == one.stats.trianglesIn);
            CHECK(many.stats.trianglesCulled == one.stats.trianglesCulled);
            CHECK(many.stats.trianglesClipped == one.stats.trianglesClipped);
            CHECK(many.stats.fragmentsShaded == one.stats.fragmentsShaded);
        }
    }
    Rasterizer all(0);
    CHECK(all.threads() >= 1);
    CHECK(Rasterizer(3).threads() == 3);
}

TEST_CASE("raster: huge triangles (coordinates of 1e6 w) cover the screen without overflow", "[raster]") {
    Rasterizer r(2);
    const int width = 130, height = 130;
    const float big = 1e6f;
    for (const float w : {1.0f, 3.0f, 0.01f}) {
        INFO("w = " << w);
        // One triangle holding the whole view, with a constant and a linear attribute.
        std::vector<Vertex> vertices(3);
        vertices[0].clip = glm::vec4(-big, -big, 0.0f, 1.0f) * w;
        vertices[1].clip = glm::vec4(3 * big, -big, 0.0f, 1.0f) * w;
        vertices[2].clip = glm::vec4(-big, 3 * big, 0.0f, 1.0f) * w;
        for (int k = 0; k < 3; ++k) {
            vertices[size_t(k)].attributes[0] = 0.75f;
            vertices[size_t(k)].attributes[1] = vertices[size_t(k)].clip.x / w;  // NDC x: -1e6 or 3e6
        }
        r.begin(width, height, glm::vec3(-1.0f));
        r.draw(vertices, {{0, 1, 2}}, DrawOptions{2}, firstThree, nullptr);
        const cg::Image image = r.finish();
        CHECK(r.statistics().fragmentsShaded == uint64_t(width * height));
        int wrong = 0;
        double largestError = 0.0;
        for (int y = 0; y < height; ++y) {
            for (int x = 0; x < width; ++x) {
                const glm::vec3 p = image.at(x, y);
                const double ndcX = 2.0 * (x + 0.5) / width - 1.0;
                wrong += p.x != 0.75f || !std::isfinite(p.y);
                largestError = std::max(largestError, std::fabs(p.y - ndcX));
            }
        }
        CHECK(wrong == 0);
        // Float attributes of a huge triangle hold about 7 digits of its 4e6 range: NDC x
        // comes out to within a few hundredths, not wildly off.
        CHECK(largestError < 0.1);
    }
    SECTION("vertices at infinity or not a number drop their triangle, and nothing else") {
        const float inf = std::numeric_limits<float>::infinity(),
                    nan = std::numeric_limits<float>::quiet_NaN();
        std::vector<Vertex> vertices;
        std::vector<glm::uvec3> triangles;
        addRectangle(width, height, 10, 10, 20, 20, vertices, triangles);  // 100 pixels
        for (const glm::vec4 bad : {glm::vec4(nan, 0, 0, 1), glm::vec4(inf, 0, 0, 1), glm::vec4(0, 0, 0, inf),
                                    glm::vec4(0, 0, nan, 1), glm::vec4(0, -inf, 0, 1)}) {
            const unsigned base = unsigned(vertices.size());
            vertices.push_back(atPixel(width, height, 30, 30));
            vertices.push_back(atPixel(width, height, 90, 40));
            vertices.push_back(Vertex{bad, {}});
            triangles.push_back({base, base + 1, base + 2});
        }
        r.begin(width, height, glm::vec3(0.0f));
        r.draw(vertices, triangles, noCulling(), white, nullptr);
        const cg::Image image = r.finish();
        CHECK(r.statistics().fragmentsShaded == 100);
        CHECK(r.statistics().trianglesCulled == 5);
        CHECK(allFinite(image));
    }
    SECTION("two huge triangles meeting on the screen's diagonal cover it exactly once") {
        std::vector<Vertex> vertices(4);
        vertices[0].clip = glm::vec4(-big, -big, 0.0f, 1.0f);
        vertices[1].clip = glm::vec4(big, big, 0.0f, 1.0f);
        vertices[2].clip = glm::vec4(-big, big, 0.0f, 1.0f);
        vertices[3].clip = glm::vec4(big, -big, 0.0f, 1.0f);
        const std::vector<glm::uvec3> triangles = {{0, 1, 2}, {0, 3, 1}};
        const std::vector<int> count = coverageCount(r, width, height, vertices, triangles);
        requireCoveredOnce(count, width);
        // The first one holds the pixels above the diagonal y = x of NDC: x + y < width - 1.
        r.begin(width, height, glm::vec3(0.0f));
        r.draw(vertices, {triangles[0]}, DrawOptions{}, white, nullptr);
        const cg::Image image = r.finish();
        int wrong = 0;
        for (int y = 0; y < height; ++y) {
            for (int x = 0; x < width; ++x) {
                if (x + y == width - 1) continue;  // centres on the edge: the fill rule's
                wrong += (image.at(x, y) != glm::vec3(0.0f)) != (x + y < width - 1);
            }
        }
        CHECK(wrong == 0);
    }
}

TEST_CASE("raster: statistics count what was submitted, culled, clipped and shaded", "[raster]") {
    Rasterizer r(2);
    const int width = 64, height = 48;
    std::vector<Vertex> vertices;
    std::vector<glm::uvec3> triangles;
    addRectangle(width, height, 8, 8, 40, 24, vertices, triangles);     // 2 front faces, 32 x 16 pixels
    addRectangle(width, height, 100, 8, 140, 24, vertices, triangles);  // 2 outside the frustum
    const unsigned b = unsigned(vertices.size());
    addRectangle(width, height, 0, 30, 10, 40, vertices, triangles);
    std::swap(triangles.back().y, triangles.back().z);  // 1 back face (and 1 front)
    vertices.push_back(atPixel(width, height, 5, 5));   // 1 of zero area
    vertices.push_back(atPixel(width, height, 10, 10));
    vertices.push_back(atPixel(width, height, 20, 20));
    triangles.push_back({b + 4, b + 5, b + 6});
    std::vector<Vertex> crossing(3);  // 1 crossing the near plane: two triangles made
    crossing[0].clip = glm::vec4(-0.5f, -0.5f, -2.0f, 1.0f);
    crossing[1].clip = glm::vec4(0.5f, -0.5f, 0.5f, 1.0f);
    crossing[2].clip = glm::vec4(0.0f, 0.5f, 0.5f, 1.0f);

    std::atomic<int> calls{0};
    auto counting = [](const float*, uint32_t, const void* user) {
        static_cast<std::atomic<int>*>(const_cast<void*>(user))->fetch_add(1, std::memory_order_relaxed);
        return glm::vec3(1.0f);
    };
    r.begin(width, height, glm::vec3(0.0f));
    r.draw(vertices, triangles, DrawOptions{}, counting, &calls);
    CHECK(r.statistics().trianglesIn == 7);
    CHECK(r.statistics().trianglesCulled == 4);
    CHECK(r.statistics().trianglesClipped == 0);
    r.draw(crossing, {{0, 1, 2}}, DrawOptions{}, counting, &calls);
    CHECK(r.statistics().trianglesIn == 8);
    CHECK(r.statistics().trianglesClipped == 2);
    CHECK(r.statistics().trianglesCulled == 4);
    // Overdraw: five full-screen rectangles at once; each pixel is shaded once all the same.
    std::vector<Vertex> full;
    std::vector<glm::uvec3> fullTriangles;
    for (int i = 0; i < 5; ++i)
        addRectangle(width, height, -1, -1, 65, 49, full, fullTriangles, 0.9 - 0.1 * i);
    r.draw(full, fullTriangles, DrawOptions{}, counting, &calls);
    const cg::Image image = r.finish();
    CHECK(r.statistics().trianglesIn == 18);
    CHECK(r.statistics().fragmentsShaded == uint64_t(width * height));
    CHECK(calls.load() == width * height);

    // Without the full-screen rectangles: exactly the rectangle's pixels and the clipped
    // triangle's (and the front half of the small rectangle).
    calls = 0;
    r.begin(width, height, glm::vec3(0.0f));
    r.draw(vertices, triangles, DrawOptions{}, counting, &calls);
    const std::vector<int> mask = coverage(r.finish());
    int covered = 0;
    for (int m : mask) covered += m;
    CHECK(r.statistics().fragmentsShaded == uint64_t(covered));
    CHECK(calls.load() == covered);
    // The small rectangle's back half is culled; its front half, below the diagonal
    // x + y = 40, owns the 10 centres on it (for that half the diagonal is a left edge).
    CHECK(covered == 32 * 16 + 45 + 10);
    CHECK(r.statistics().trianglesCulled == 4);
}

TEST_CASE("raster: begin() with a new size, frames in a row, and wrong input", "[raster]") {
    Rasterizer r(2);
    for (const glm::ivec2 size : {glm::ivec2(64, 64), glm::ivec2(200, 100), glm::ivec2(1, 1),
                                  glm::ivec2(65, 129), glm::ivec2(64, 64)}) {
        INFO(size.x << "x" << size.y);
        std::vector<Vertex> vertices;
        std::vector<glm::uvec3> triangles;
        addRectangle(size.x, size.y, 0, 0, size.x, size.y, vertices, triangles);
        r.begin(size.x, size.y, glm::vec3(0.0f));
        r.draw(vertices, triangles, DrawOptions{}, white, nullptr);
        const cg::Image image = r.finish();
        REQUIRE(image.width == size.x);
        REQUIRE(image.height == size.y);
        const std::vector<int> mask = coverage(image);
        int covered = 0;
        for (int m : mask) covered += m;
        CHECK(covered == size.x * size.y);
        // A frame with nothing drawn is the background.
        r.begin(size.x, size.y, glm::vec3(0.25f));
        const cg::Image empty = r.finish();
        CHECK(empty.width == size.x);
        for (const glm::vec3& p : empty.pixels) REQUIRE(p == glm::vec3(0.25f));
        CHECK(r.statistics().fragmentsShaded == 0);
    }

    std::vector<Vertex> vertices(3);
    CHECK_THROWS_AS(r.draw(vertices, {{0, 1, 2}}, DrawOptions{}, white, nullptr), cg::Error);  // no begin()
    CHECK_THROWS_AS(r.finish(), cg::Error);
    CHECK_THROWS_AS(r.begin(0, 10, glm::vec3(0.0f)), cg::Error);
    CHECK_THROWS_AS(Rasterizer(-1), cg::Error);
    r.begin(10, 10, glm::vec3(0.0f));
    CHECK_THROWS_WITH(r.draw(vertices, {{0, 1, 3}}, DrawOptions{}, white, nullptr),
                      Catch::Matchers::Contains("triangle 0 (0, 1, 3)"));
    DrawOptions tooMany;
    tooMany.attributeCount = cg::raster::kMaxAttributes + 1;
    CHECK_THROWS_AS(r.draw(vertices, {{0, 1, 2}}, tooMany, white, nullptr), cg::Error);
    CHECK_NOTHROW(r.finish());
}
