#include "cg/mesh.h"

#include "cg/error.h"
#include "cg/math.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

// Every procedural mesh follows the same conventions, so that one set of tests checks
// them all:
// - triangles are counter-clockwise seen from outside, so the face normal
//   normalize(cross(p1 - p0, p2 - p0)) agrees with the vertex normals;
// - normals are the exact (analytic) ones of the smooth surface, computed in double
//   and normalized before they are rounded to float;
// - texcoords (where there are any) are in [0, 1], u growing to the right and v
//   upwards when the surface is seen from outside, as a texture image is seen;
// - a seam is closed exactly: the positions on both sides are computed from the same
//   angle, so counting unique positions gives the closed surface.

namespace cg {

namespace {


[[noreturn]] void badArgument(const char* function, const std::string& what) {
    throw Error(std::string(function) + ": " + what);
}

void requireAtLeast(const char* function, const char* name, int value, int minimum) {
    if (value < minimum) {
        badArgument(function, std::string(name) + " is " + std::to_string(value) +
                                  "; it must be at least " + std::to_string(minimum));
    }
}

// `!(value > 0)` is true for NaN as well.
void requirePositive(const char* function, const char* name, float value) {
    if (!(value > 0.0f) || !std::isfinite(value)) {
        badArgument(function, std::string(name) + " is " + std::to_string(value) +
                                  "; it must be a finite number > 0");
    }
}

// Indices are 32-bit: refuse sizes whose vertex count would not fit, before trying
// to allocate them.
void requireIndexable(const char* function, double vertexCount) {
    if (vertexCount > double(std::numeric_limits<uint32_t>::max())) {
        badArgument(function, "the arguments ask for " + std::to_string(vertexCount) +
                                  " vertices, more than 32-bit indices can address; "
                                  "use fewer segments");
    }
}

glm::vec3 toFloat(double x, double y, double z) {
    return glm::vec3(float(x), float(y), float(z));
}

// The unit vector of (x, y, z), normalized in double: sin and cos in float would
// leave normals up to a few ulps off unit length.
glm::vec3 unitFloat(double x, double y, double z) {
    const double length = std::sqrt(x * x + y * y + z * z);
    return toFloat(x / length, y / length, z / length);
}

}  // namespace

// ---------------------------------------------------------------------------------
// UV sphere: latitude theta from 0 (north pole, +y) to pi, longitude phi around +y.
// p = r (sin theta cos phi, cos theta, -sin theta sin phi); the minus sign on z makes
// u = phi / 2pi grow to the right seen from outside (with +z it would be mirrored).
// Each ring of the interior has segments + 1 vertices (the seam at u = 0 and u = 1);
// each pole has one vertex per segment, at the middle u of its triangle, so that the
// caps are triangle fans without zero-area triangles and still get a sensible u.
Mesh makeUvSphere(int segments, int rings, float radius) {
    const char* fn = "makeUvSphere";
    requireAtLeast(fn, "segments", segments, 3);
    requireAtLeast(fn, "rings", rings, 2);
    requirePositive(fn, "radius", radius);
    requireIndexable(fn, 2.0 * segments + double(rings - 1) * (segments + 1));

    Mesh mesh;
    mesh.name = "uv_sphere";
    const auto S = static_cast<uint32_t>(segments);
    const auto R = static_cast<uint32_t>(rings);

    auto addVertex = [&](double theta, uint32_t segment, double u) {
        // Longitude from `segment % S`: the seam vertex (segment == S) gets the very
        // same position as segment 0, so the sphere is closed exactly.
        const double phi = 2.0 * kPi * double(segment % S) / double(S);
        const glm::vec3 n =
            unitFloat(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
        mesh.positions.push_back(n * radius);
        mesh.normals.push_back(n);
        mesh.texcoords.emplace_back(float(u), float(1.0 - theta / kPi));
    };

    // The poles: exactly (0, +-r, 0), one vertex per segment.
    auto addPole = [&](bool north) {
        for (uint32_t j = 0; j < S; ++j) {
            const glm::vec3 n(0.0f, north ? 1.0f : -1.0f, 0.0f);
            mesh.positions.push_back(n * radius);
            mesh.normals.push_back(n);
            mesh.texcoords.emplace_back(float((j + 0.5) / S), north ? 1.0f : 0.0f);
        }
    };

    addPole(true);
    const uint32_t firstRing = S;
    for (uint32_t i = 1; i < R; ++i) {
        const double theta = kPi * double(i) / double(R);
        for (uint32_t j = 0; j <= S; ++j) addVertex(theta, j, double(j) / double(S));
    }
    const uint32_t southPole = static_cast<uint32_t>(mesh.positions.size());
    addPole(false);

    // Ring i (1 .. R-1), segment j (0 .. S).
    auto ringVertex = [&](uint32_t i, uint32_t j) { return firstRing + (i - 1) * (S + 1) + j; };

    // Quad (a, b, c, d) = (i, j), (i+1, j), (i+1, j+1), (i, j+1): b lies south of a,
    // d east of a, and cross(south, east) points outwards, so (a, b, c) and (a, c, d)
    // are counter-clockwise seen from outside.
    for (uint32_t j = 0; j < S; ++j) {
        mesh.triangles.emplace_back(j, ringVertex(1, j), ringVertex(1, j + 1));
    }
    for (uint32_t i = 1; i + 1 < R; ++i) {
        for (uint32_t j = 0; j < S; ++j) {
            const uint32_t a = ringVertex(i, j), b = ringVertex(i + 1, j);
            const uint32_t c = ringVertex(i + 1, j + 1), d = ringVertex(i, j + 1);
            mesh.triangles.emplace_back(a, b, c);
            mesh.triangles.emplace_back(a, c, d);
        }
    }
    for (uint32_t j = 0; j < S; ++j) {
        mesh.triangles.emplace_back(ringVertex(R - 1, j), southPole + j, ringVertex(R - 1, j + 1));
    }
    return mesh;
}

// ---------------------------------------------------------------------------------
// Icosphere: the regular icosahedron, each subdivision splitting every triangle into
// four at its edge midpoints, which are pushed out onto the sphere. A midpoint is
// made once per edge (the edge-midpoint map), so the mesh stays closed and has
// 10 * 4^n + 2 vertices. No texcoords: a u seam would split vertices and a sphere
// to be textured is what makeUvSphere is for.
Mesh makeIcosphere(int subdivisions, float radius) {
    const char* fn = "makeIcosphere";
    if (subdivisions < 0 || subdivisions > 8) {
        badArgument(fn, "subdivisions is " + std::to_string(subdivisions) +
                            "; it must be 0 (the icosahedron) to 8 (1.3 million triangles)");
    }
    requirePositive(fn, "radius", radius);

    // Unit directions in double until the end, so that repeated midpoints do not
    // accumulate float rounding.
    struct Dir {
        double x, y, z;
    };
    auto unit = [](double x, double y, double z) {
        const double length = std::sqrt(x * x + y * y + z * z);
        return Dir{x / length, y / length, z / length};
    };

    // The 12 vertices (0, +-1, +-g), (+-1, +-g, 0), (+-g, 0, +-1), g the golden ratio.
    const double g = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<Dir> dirs = {
        unit(-1, g, 0), unit(1, g, 0),  unit(-1, -g, 0), unit(1, -g, 0),
        unit(0, -1, g), unit(0, 1, g),  unit(0, -1, -g), unit(0, 1, -g),
        unit(g, 0, -1), unit(g, 0, 1),  unit(-g, 0, -1), unit(-g, 0, 1),
    };
    // The 20 faces, counter-clockwise seen from outside.
    std::vector<glm::uvec3> faces = {
        {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
        {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
        {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
        {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1},
    };

    for (int level = 0; level < subdivisions; ++level) {
        // Key: the edge's two vertex indices, smaller first, packed in 64 bits.
        std::unordered_map<uint64_t, uint32_t> midpoints;
        midpoints.reserve(faces.size() * 3 / 2);
        auto midpoint = [&](uint32_t a, uint32_t b) {
            const uint64_t key = a < b ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a);
            const auto found = midpoints.find(key);
            if (found != midpoints.end()) return found->second;
            const Dir& p = dirs[a];
            const Dir& q = dirs[b];
            dirs.push_back(unit(p.x + q.x, p.y + q.y, p.z + q.z));
            const auto index = static_cast<uint32_t>(dirs.size() - 1);
            midpoints.emplace(key, index);
            return index;
        };
        std::vector<glm::uvec3> finer;
        finer.reserve(faces.size() * 4);
        for (const glm::uvec3& f : faces) {
            const uint32_t ab = midpoint(f.x, f.y), bc = midpoint(f.y, f.z), ca = midpoint(f.z, f.x);
            // The corner triangles and the middle one keep the parent's orientation.
            finer.emplace_back(f.x, ab, ca);
            finer.emplace_back(f.y, bc, ab);
            finer.emplace_back(f.z, ca, bc);
            finer.emplace_back(ab, bc, ca);
        }
        faces.swap(finer);
    }

    Mesh mesh;
    mesh.name = "icosphere";
    mesh.positions.reserve(dirs.size());
    mesh.normals.reserve(dirs.size());
    for (const Dir& d : dirs) {
        const glm::vec3 n = toFloat(d.x, d.y, d.z);
        mesh.normals.push_back(n);
        mesh.positions.push_back(n * radius);
    }
    mesh.triangles = std::move(faces);
    return mesh;
}

// ---------------------------------------------------------------------------------
// Plane: size x size in y = 0, centred at the origin, divisions x divisions quads.
// Seen from +y with -z up (a camera above it looking down), u grows along +x and v
// along -z, and the triangles are counter-clockwise: cross(+x, -z) = +y.
Mesh makePlane(float size, int divisions) {
    const char* fn = "makePlane";
    requirePositive(fn, "size", size);
    requireAtLeast(fn, "divisions", divisions, 1);
    requireIndexable(fn, (double(divisions) + 1.0) * (double(divisions) + 1.0));

    Mesh mesh;
    mesh.name = "plane";
    const auto D = static_cast<uint32_t>(divisions);
    for (uint32_t row = 0; row <= D; ++row) {      // row 0 at z = +size/2 (v = 0)
        const double v = double(row) / double(D);
        for (uint32_t col = 0; col <= D; ++col) {  // col 0 at x = -size/2 (u = 0)
            const double u = double(col) / double(D);
            mesh.positions.push_back(toFloat((u - 0.5) * size, 0.0, (0.5 - v) * size));
            mesh.normals.emplace_back(0.0f, 1.0f, 0.0f);
            mesh.texcoords.emplace_back(float(u), float(v));
        }
    }
    auto vertex = [&](uint32_t row, uint32_t col) { return row * (D + 1) + col; };
    for (uint32_t row = 0; row < D; ++row) {
        for (uint32_t col = 0; col < D; ++col) {
            // a, b along +x; d above a along -z.
            const uint32_t a = vertex(row, col), b = vertex(row, col + 1);
            const uint32_t c = vertex(row + 1, col + 1), d = vertex(row + 1, col);
            mesh.triangles.emplace_back(a, b, c);
            mesh.triangles.emplace_back(a, c, d);
        }
    }
    return mesh;
}

// ---------------------------------------------------------------------------------
// Cube: from -size/2 to size/2, four vertices per face so that each face is flat
// (its own normal) and has the whole texture.
Mesh makeCube(float size) {
    requirePositive("makeCube", "size", size);

    // Per face: the outward normal n and the axes u (right) and v (up) as the face is
    // seen from outside; u x v = n makes (-u-v, +u-v, +u+v, -u+v) counter-clockwise.
    struct Face {
        glm::vec3 n, u, v;
    };
    const std::array<Face, 6> faces = {{
        {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}},
        {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}},
        {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},
        {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
    }};
    const std::array<glm::vec2, 4> corners = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};

    Mesh mesh;
    mesh.name = "cube";
    const float half = 0.5f * size;
    for (const Face& face : faces) {
        const auto first = static_cast<uint32_t>(mesh.positions.size());
        for (const glm::vec2& t : corners) {
            const glm::vec3 p = face.n + (2.0f * t.x - 1.0f) * face.u + (2.0f * t.y - 1.0f) * face.v;
            mesh.positions.push_back(half * p);
            mesh.normals.push_back(face.n);
            mesh.texcoords.push_back(t);
        }
        mesh.triangles.emplace_back(first, first + 1, first + 2);
        mesh.triangles.emplace_back(first, first + 2, first + 3);
    }
    return mesh;
}

// ---------------------------------------------------------------------------------
// Torus around +y: the tube's centre runs on the circle of radius R in y = 0,
// c(phi) = R (cos phi, 0, -sin phi) (the sign as for the sphere, so u grows to the
// right seen from outside), and p = c + r (cos theta e + sin theta y), e the unit
// vector from the axis to c. The normal is (p - c) / r = cos theta e + sin theta y.
// phi (u) takes `segments` steps, theta (v) `sides`; seams are duplicated.
Mesh makeTorus(float majorRadius, float minorRadius, int segments, int sides) {
    const char* fn = "makeTorus";
    requirePositive(fn, "majorRadius", majorRadius);
    requirePositive(fn, "minorRadius", minorRadius);
    if (!(minorRadius < majorRadius)) {
        // r >= R: the tube passes through the axis and the surface intersects itself.
        badArgument(fn, "minorRadius " + std::to_string(minorRadius) +
                            " must be smaller than majorRadius " + std::to_string(majorRadius) +
                            " (or the tube crosses the axis and the torus intersects itself)");
    }
    requireAtLeast(fn, "segments", segments, 3);
    requireAtLeast(fn, "sides", sides, 3);
    requireIndexable(fn, (double(segments) + 1.0) * (double(sides) + 1.0));

    Mesh mesh;
    mesh.name = "torus";
    const auto S = static_cast<uint32_t>(segments);
    const auto T = static_cast<uint32_t>(sides);
    for (uint32_t j = 0; j <= S; ++j) {
        // Angles from `j % S` and `k % T`: seam vertices repeat the positions exactly.
        const double phi = 2.0 * kPi * double(j % S) / double(S);
        const double ex = std::cos(phi), ez = -std::sin(phi);
        for (uint32_t k = 0; k <= T; ++k) {
            const double theta = 2.0 * kPi * double(k % T) / double(T);
            const double nx = std::cos(theta) * ex, ny = std::sin(theta), nz = std::cos(theta) * ez;
            const double ring = majorRadius + minorRadius * std::cos(theta);
            mesh.positions.push_back(toFloat(ring * ex, minorRadius * ny, ring * ez));
            mesh.normals.push_back(unitFloat(nx, ny, nz));
            mesh.texcoords.emplace_back(float(double(j) / S), float(double(k) / T));
        }
    }
    // Quad (a, b, c, d) = (j, k), (j+1, k), (j+1, k+1), (j, k+1): cross(dp/dphi,
    // dp/dtheta) points out of the tube, so (a, b, c) and (a, c, d) are
    // counter-clockwise seen from outside.
    auto vertex = [&](uint32_t j, uint32_t k) { return j * (T + 1) + k; };
    for (uint32_t j = 0; j < S; ++j) {
        for (uint32_t k = 0; k < T; ++k) {
            const uint32_t a = vertex(j, k), b = vertex(j + 1, k);
            const uint32_t c = vertex(j + 1, k + 1), d = vertex(j, k + 1);
            mesh.triangles.emplace_back(a, b, c);
            mesh.triangles.emplace_back(a, c, d);
        }
    }
    return mesh;
}

// ---------------------------------------------------------------------------------
// The unnormalized cross product of two edges is twice the triangle's area times its
// unit normal, so summing them weights each face by its area; a sliver triangle
// adds next to nothing. A vertex whose sum is zero (only degenerate triangles, or
// none) gets +y: any unit vector is better than the NaN that normalize(0) gives.
void computeVertexNormals(Mesh& mesh) {
    const size_t count = mesh.positions.size();
    std::vector<glm::dvec3> sums(count, glm::dvec3(0.0));
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        const glm::uvec3& tri = mesh.triangles[t];
        for (int k = 0; k < 3; ++k) {
            if (tri[k] >= count) {
                throw Error("computeVertexNormals: triangle " + std::to_string(t) + " refers to vertex " +
                            std::to_string(tri[k]) + " of " + std::to_string(count) +
                            " (indices start at 0)");
            }
        }
        const glm::dvec3 p0(mesh.positions[tri.x]);
        const glm::dvec3 weighted = glm::cross(glm::dvec3(mesh.positions[tri.y]) - p0,
                                               glm::dvec3(mesh.positions[tri.z]) - p0);
        sums[tri.x] += weighted;
        sums[tri.y] += weighted;
        sums[tri.z] += weighted;
    }
    mesh.normals.resize(count);
    for (size_t i = 0; i < count; ++i) {
        const double length = glm::length(sums[i]);
        mesh.normals[i] = length > 0.0 && std::isfinite(length) ? glm::vec3(sums[i] / length)
                                                                : glm::vec3(0.0f, 1.0f, 0.0f);
    }
}

void bounds(const Mesh& mesh, glm::vec3& lo, glm::vec3& hi) {
    if (mesh.positions.empty()) {
        lo = hi = glm::vec3(0.0f);
        return;
    }
    lo = hi = mesh.positions.front();
    for (const glm::vec3& p : mesh.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
}

}  // namespace cg
