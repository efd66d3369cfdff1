#pragma once
// Triangle meshes: loaded from OBJ files or made procedurally, with one index per
// vertex (position, normal and texcoord share it), ready for the rasterizer and GL.
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace cg {

struct Mesh {
    std::string name;
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;    // unit length, one per position
    std::vector<glm::vec2> texcoords;  // empty, or one per position
    std::vector<glm::uvec3> triangles; // counter-clockwise seen from outside

    size_t vertexCount() const { return positions.size(); }
    size_t triangleCount() const { return triangles.size(); }
};

// Loads an OBJ file (positions, normals, texcoords; polygons triangulated; negative
// indices resolved). Vertex normals are generated (area-weighted) when the file has
// none. Throws cg::Error naming the file and the line for a missing file, a number
// that does not parse, or a face that refers to a vertex that does not exist:
// "meshes/bunny.obj:1042: face refers to vertex 9001 of 2503".
Mesh loadObj(const std::string& path);

// The same from OBJ text in memory (for tests and fuzzing): messages name
// `nameForMessages` where loadObj names the path ("<nameForMessages>:<line>: ..."),
// and the mesh is named after its stem. loadObj is readFile + parseObj.
Mesh parseObj(const std::string& text, const std::string& nameForMessages);

// Procedural meshes, unit sized and centred at the origin, with exact (analytic) normals.
Mesh makeUvSphere(int segments, int rings, float radius = 1.0f);   // segments >= 3, rings >= 2
Mesh makeIcosphere(int subdivisions, float radius = 1.0f);         // 0 = icosahedron
Mesh makePlane(float size = 2.0f, int divisions = 1);             // in y = 0, normal +y
Mesh makeCube(float size = 2.0f);                                  // flat faces, 24 vertices
Mesh makeTorus(float majorRadius, float minorRadius, int segments, int sides); // around +y

// Area-weighted vertex normals from the triangles; a vertex touched only by degenerate
// triangles gets (0, 1, 0), never NaN.
void computeVertexNormals(Mesh& mesh);

// Axis-aligned bounds of the positions.
void bounds(const Mesh& mesh, glm::vec3& lo, glm::vec3& hi);

}  // namespace cg
