#include "cg/mesh.h"

#include "cg/error.h"

#include <tiny_obj_loader.h>
// No TINYOBJLOADER_IMPLEMENTATION here: Debian's libtinyobjloader.so holds it.

#include <glm/geometric.hpp>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

// An OBJ file is read twice: once by our own validation pass, then by tinyobjloader.
//
// tinyobjloader (2.0.0rc10) is lenient where a course must not be: a number it cannot
// parse ("abc", "nan", "1,5") silently becomes 0, a face index past the end is only a
// warning (the index is passed on, for the caller to read out of bounds), a face with
// two vertices is dropped, and a concave polygon is triangulated wrongly (triangles go
// missing). The validation pass
// rejects all of these with the file and the line, so that whatever reaches
// tinyobjloader is something it reads correctly; tinyobjloader then does the parsing
// and the triangulation we keep.
//
// What the validation refuses, and why refusing is right (checked against the OBJ
// files of Debian's assimp-testmodels, tests/test_bad_inputs.cpp):
// - numbers that are not numbers ("3.1+e2" in assimp's number_formats.obj is not
//   3.1e2: tinyobjloader reads it as something else, silently);
// - concave polygons (assimp's concave_polygon.obj: tinyobjloader makes 44 of its 64
//   triangles, covering 7 times the polygon's area);
// - text that is not ASCII/UTF-8 (a UTF-16 file is all NUL bytes to tinyobjloader);
// - files without faces (point clouds, polylines): a Mesh is triangles;
// - faces of more than kMaxFaceCorners corners: tinyobjloader's ear clipping takes time
//   quadratic in them (a 20,000-corner face: 1 s; 100,000: 25 s).
// Everything else that is no triangle data (vp, cstype, deg, curv, curv2, surf, parm,
// trim, hole, end, con, mg, lod, usemap, bevel, c_interp, ...) passes through and is
// ignored by tinyobjloader, as are relative (negative) indices, which it resolves.
// Subdivision tags ('t') are blanked out before tinyobjloader sees them: it keeps up
// to 3 x 8192 values per tag line and copies every tag into every later shape, so that
// a 4 KB file of 't' and 'g' lines took 40 s and 4.9 GB (found by tests/fuzz/fuzz_obj).

namespace cg {

namespace {

bool isBlank(char c) { return c == ' ' || c == '\t'; }
// ASCII only, whatever the locale (std::isalpha follows it).
bool isLetter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool isDigit(char c) { return c >= '0' && c <= '9'; }

// For a number that from_chars found out of range: whether it is too small (it
// becomes 0, as in tinyobjloader) rather than too large. A negative exponent, or
// no digit other than 0 before the point, makes it small. (strtod could tell, but
// it follows the locale's decimal point.)
bool underflows(std::string_view number) {
    const size_t e = number.find_first_of("eE");
    if (e != std::string_view::npos) return e + 1 < number.size() && number[e + 1] == '-';
    for (char c : number.substr(0, number.find('.'))) {
        if (c >= '1' && c <= '9') return false;
    }
    return true;
}

// `text` made safe to quote in a message: printable ASCII as it is, other bytes as
// \xNN, at most 24 characters.
std::string quoted(std::string_view text) {
    std::string out = "'";
    for (size_t i = 0; i < text.size() && i < 24; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c >= 0x20 && c < 0x7f) {
            out += static_cast<char>(c);
        } else {
            char hex[8];
            std::snprintf(hex, sizeof hex, "\\x%02x", c);
            out += hex;
        }
    }
    if (text.size() > 24) out += "...";
    return out + "'";
}

// ---------------------------------------------------------------------------------
// The validation pass: one walk over the bytes, numbers parsed with std::from_chars
// (no streams, no locale), so that it costs a fraction of tinyobjloader's own pass.

// tinyobjloader triangulates a polygon of n corners in O(n^2) steps.
constexpr size_t kMaxFaceCorners = 4096;

class ObjValidator {
public:
    ObjValidator(const std::string& path, std::string_view text) : path_(path), text_(text) {}

    void run();

    size_t vertexCount() const { return positions_.size(); }
    size_t faceCount() const { return faces_; }
    // Offsets of the statements to hide from tinyobjloader (their keyword's first byte).
    const std::vector<size_t>& hidden() const { return hidden_; }

private:
    [[noreturn]] void fail(const std::string& what) const { cg::fail(path_, line_, what); }

    void statement(const char* begin, const char* end);
    void vertexData(std::string_view keyword, const char* begin, const char* end);
    void element(std::string_view keyword, const char* begin, const char* end);
    float number(std::string_view field, std::string_view keyword);
    // A 1-based (or negative, relative) OBJ index of one of `count` items of `kind`,
    // resolved to 0-based; `owner` (face, polyline, point) names it in messages.
    size_t index(std::string_view digits, std::string_view field, size_t count, const char* kind,
                 const char* owner);
    void requireConvex(const std::vector<size_t>& corners);

    const std::string& path_;
    std::string_view text_;
    int line_ = 0;
    std::vector<glm::vec3> positions_;  // kept for the convexity check of polygons
    size_t normals_ = 0;
    size_t texcoords_ = 0;
    size_t faces_ = 0;
    std::vector<size_t> corners_;  // reused by every face
    std::vector<size_t> hidden_;
};

void ObjValidator::run() {
    const char* p = text_.data();
    const char* const end = p + text_.size();
    while (p < end) {
        ++line_;
        const char* const begin = p;
        // Up to the line's end, refusing control characters: they do not occur in
        // an OBJ file, but in every binary one (a PNG renamed to .obj, a .blend).
        while (p < end) {
            const auto c = static_cast<unsigned char>(*p);
            if ((c >= 0x20 && c != 0x7f) || c == '\t') {
                ++p;
            } else if (c == '\n' || c == '\r') {
                break;
            } else {
                char hex[8];
                std::snprintf(hex, sizeof hex, "0x%02x", c);
                // UTF-16 puts a NUL byte next to every ASCII character.
                const bool utf16 = c == 0 && text_.size() >= 2 &&
                                   (text_.compare(0, 2, "\xFE\xFF") == 0 || text_.compare(0, 2, "\xFF\xFE") == 0 ||
                                    text_[0] == '\0' || text_[1] == '\0');
                fail(std::string("byte ") + hex + " is not text; an OBJ file is text" +
                     (utf16 ? " (this one looks like UTF-16: save it as UTF-8 or ASCII)" : " (is this a binary file?)"));
            }
        }
        statement(begin, p);
        // "\n", "\r\n" and a lone "\r" each end a line, as for tinyobjloader, so
        // that both count lines alike.
        if (p < end) {
            const char terminator = *p++;
            if (terminator == '\r' && p < end && *p == '\n') ++p;
        }
    }
}

void ObjValidator::statement(const char* begin, const char* end) {
    while (begin < end && isBlank(*begin)) ++begin;
    if (begin == end || *begin == '#') return;  // blank line, comment

    const char* keywordEnd = begin;
    while (keywordEnd < end && !isBlank(*keywordEnd)) ++keywordEnd;
    const std::string_view keyword(begin, static_cast<size_t>(keywordEnd - begin));

    // OBJ keywords are words (v, vt, f, usemtl, c_interp); anything else at the start
    // of a line means this is not an OBJ file, or a broken one.
    bool word = !keyword.empty() && isLetter(keyword[0]);
    for (char c : keyword) word = word && (isLetter(c) || isDigit(c));
    if (!word) {
        fail("line starts with " + quoted(keyword) +
             ", which is not an OBJ statement (v, vt, vn, f, o, g, ...): is this an OBJ file?");
    }

    const char* last = end;
    while (last > keywordEnd && isBlank(last[-1])) --last;
    if (last > keywordEnd && last[-1] == '\\') {
        // tinyobjloader reads a line at a time and would take the '\' for a number.
        fail("line continuation ('\\' at the end of a line) is not supported; join this line with the next");
    }

    if (keyword == "v" || keyword == "vn" || keyword == "vt") {
        vertexData(keyword, keywordEnd, end);
    } else if (keyword == "f" || keyword == "l" || keyword == "p") {
        element(keyword, keywordEnd, end);
    } else if (keyword == "t" || keyword == "vw") {
        // 't' (tinyobjloader's subdivision tags) and 'vw' (its skin weights) carry nothing
        // the framework draws, and tinyobjloader's readers of both trust their numbers.
        hidden_.push_back(static_cast<size_t>(begin - text_.data()));
    }
    // Everything else (o, g, s, usemtl, mtllib, vp, curves, ...) does not change the
    // triangles and is left to tinyobjloader, which ignores what it does not know.
}

// Splits off the next blank-separated field of [p, end); false at the end.
bool nextField(const char*& p, const char* end, std::string_view& field) {
    while (p < end && isBlank(*p)) ++p;
    if (p == end) return false;
    const char* start = p;
    while (p < end && !isBlank(*p)) ++p;
    field = std::string_view(start, static_cast<size_t>(p - start));
    return true;
}

void ObjValidator::vertexData(std::string_view keyword, const char* begin, const char* end) {
    // A comment may follow the numbers (tinyobjloader ignores what follows them).
    if (const void* hash = std::memchr(begin, '#', static_cast<size_t>(end - begin))) {
        end = static_cast<const char*>(hash);
    }
    float values[7];
    size_t count = 0;
    std::string_view field;
    for (const char* p = begin; nextField(p, end, field);) {
        const float value = number(field, keyword);
        if (count < 7) values[count] = value;
        ++count;
    }

    if (keyword == "v") {
        // x y z, and optionally w or (tinyobjloader's extension) a colour r g b.
        if (count != 3 && count != 4 && count != 6) {
            fail("'v' has " + std::to_string(count) + " numbers; it needs x y z (optionally w, or r g b)");
        }
        positions_.emplace_back(values[0], values[1], values[2]);
    } else if (keyword == "vn") {
        if (count != 3) fail("'vn' has " + std::to_string(count) + " numbers; it needs x y z");
        ++normals_;
    } else {
        if (count < 1 || count > 3) {
            fail("'vt' has " + std::to_string(count) + " numbers; it needs u, u v or u v w");
        }
        ++texcoords_;
    }
}

float ObjValidator::number(std::string_view field, std::string_view keyword) {
    const char* p = field.data();
    const char* const end = p + field.size();
    // from_chars takes no '+', an OBJ file (and tinyobjloader) may.
    if (end - p > 1 && *p == '+' && p[1] != '+' && p[1] != '-') ++p;
    double value = 0.0;
    const auto [stop, ec] = std::from_chars(p, end, value);
    // The messages are made only when needed: this runs for every number of the file.
    auto needs = [&] { return "; '" + std::string(keyword) + "' needs numbers"; };
    if (ec == std::errc::invalid_argument || stop != end) {
        fail(quoted(field) + " is not a number" + needs());
    }
    if (ec == std::errc::result_out_of_range) {
        if (underflows(field)) return 0.0f;
        fail(quoted(field) + " is not a finite number" + needs());
    }
    if (!std::isfinite(value)) fail(quoted(field) + " is not a finite number" + needs());
    // tinyobjloader scales the digits by 10^exponent on its own: "0e400" is 0 x inf = NaN
    // there (found by fuzz_obj).
    if (const size_t e = field.find_first_of("eE"); e != std::string_view::npos && value == 0.0) {
        int exponent = 0;
        const char* x = field.data() + e + 1;
        if (x < end && *x == '+') ++x;
        if (std::from_chars(x, end, exponent).ec != std::errc() || exponent > 308) {
            fail(quoted(field) + " is 0 with an exponent over 308, which tinyobjloader reads as NaN; write 0" +
                 needs());
        }
    }
    if (std::fabs(value) > double(std::numeric_limits<float>::max())) {
        fail(quoted(field) + " is too large for a float" + needs());
    }
    return static_cast<float>(value);
}

size_t ObjValidator::index(std::string_view digits, std::string_view field, size_t count, const char* kind,
                           const char* owner) {
    const char* p = digits.data();
    const char* const end = p + digits.size();
    if (end - p > 1 && *p == '+' && p[1] != '+' && p[1] != '-') ++p;
    long long value = 0;
    const auto [stop, ec] = std::from_chars(p, end, value);
    if (digits.empty() || ec == std::errc::invalid_argument || stop != end) {
        fail(quoted(field) + " is not a vertex reference; write v, v/vt, v//vn or v/vt/vn with whole numbers");
    }
    auto refers = [&] { return std::string(owner) + " refers to " + kind + " "; };
    if (ec == std::errc::result_out_of_range) {
        fail(refers() + std::string(digits) + " of " + std::to_string(count));
    }
    if (value == 0) {
        fail(refers() + "0; OBJ indices start at 1 (negative ones count back from the latest " + kind + ")");
    }
    if (value > 0) {
        if (static_cast<unsigned long long>(value) > count) {
            fail(refers() + std::to_string(value) + " of " + std::to_string(count));
        }
        return static_cast<size_t>(value - 1);
    }
    // Negative: relative to the end of the list as it is at this line.
    if (static_cast<unsigned long long>(-(value + 1)) + 1 > count) {
        fail(refers() + std::to_string(value) + ", counting back from the latest, but only " +
             std::to_string(count) + " come before this line");
    }
    return count - static_cast<size_t>(-(value + 1)) - 1;
}

void ObjValidator::element(std::string_view keyword, const char* begin, const char* end) {
    const bool face = keyword == "f";
    const char* const name = face ? "face" : keyword == "l" ? "polyline" : "point";
    if (std::memchr(begin, '#', static_cast<size_t>(end - begin)) != nullptr) {
        // tinyobjloader reads "#" after indices as index 0 and gives up.
        fail(std::string("a comment after the indices of '") + std::string(keyword) +
             "' is not supported; put it on a line of its own");
    }

    corners_.clear();
    int firstForm = -1;  // 0: v, 1: v/vt, 2: v//vn, 3: v/vt/vn
    std::string_view field;
    for (const char* p = begin; nextField(p, end, field);) {
        // Up to three parts separated by '/': v, vt (may be empty), vn.
        std::string_view parts[3];
        size_t partCount = 0;
        size_t start = 0;
        for (;;) {
            const size_t slash = field.find('/', start);
            const std::string_view part = field.substr(start, slash == std::string_view::npos ? slash : slash - start);
            if (partCount == 3) {
                fail(quoted(field) + " has more than three parts; write v, v/vt, v//vn or v/vt/vn");
            }
            parts[partCount++] = part;
            if (slash == std::string_view::npos) break;
            start = slash + 1;
        }
        const bool hasTexcoord = partCount >= 2 && !parts[1].empty();
        const bool hasNormal = partCount == 3;
        if (partCount == 2 && parts[1].empty()) {
            fail(quoted(field) + " ends with '/'; write v, v/vt, v//vn or v/vt/vn");
        }
        const int form = (hasTexcoord ? 1 : 0) + (hasNormal ? 2 : 0);
        if (firstForm < 0) {
            firstForm = form;
        } else if (form != firstForm) {
            static const char* const forms[] = {"v", "v/vt", "v//vn", "v/vt/vn"};
            fail(std::string(name) + " mixes the forms " + forms[firstForm] + " and " + forms[form] +
                 " (in " + quoted(field) + "); use one form for all its vertices");
        }

        corners_.push_back(index(parts[0], field, positions_.size(), "vertex", name));
        if (hasTexcoord) index(parts[1], field, texcoords_, "texcoord", name);
        if (hasNormal) index(parts[2], field, normals_, "normal", name);
    }

    if (!face) return;  // lines and points are accepted and not drawn
    if (corners_.size() < 3) {
        fail("face has " + std::to_string(corners_.size()) + (corners_.size() == 1 ? " vertex" : " vertices") +
             "; a face needs at least 3");
    }
    if (corners_.size() > kMaxFaceCorners) {
        fail("face has " + std::to_string(corners_.size()) + " vertices, more than the " +
             std::to_string(kMaxFaceCorners) +
             " tinyobjloader triangulates in reasonable time; triangulate the mesh when exporting it");
    }
    if (corners_.size() >= 4) requireConvex(corners_);
    ++faces_;
}

// tinyobjloader splits a quad along its shorter diagonal and clips ears off larger
// polygons with a convexity test that is wrong for concave ones (triangles go
// missing). Both are right for convex polygons, so those are the ones accepted.
void ObjValidator::requireConvex(const std::vector<size_t>& corners) {
    const size_t n = corners.size();
    auto at = [&](size_t i) { return glm::dvec3(positions_[corners[i % n]]); };
    // Newell's normal, relative to the first corner to keep far-off faces accurate.
    glm::dvec3 normal(0.0);
    const glm::dvec3 origin = at(0);
    for (size_t i = 1; i + 1 < n; ++i) normal += glm::cross(at(i) - origin, at(i + 1) - origin);
    const double area2 = glm::length(normal);
    if (area2 > 0.0) normal /= area2;

    // A corner turns the wrong way when the sine of its turn, measured along the
    // face's normal, is negative; 1e-5 leaves room for rounding in nearly straight
    // corners and slightly non-planar quads. Without a normal (zero area) any turn
    // is wrong: a bow tie, whose halves cancel. Corners all in a line pass; their
    // triangles have no area to get wrong.
    constexpr double kStraight = 1e-5;
    for (size_t i = 0; i < n; ++i) {
        const glm::dvec3 in = at(i + 1) - at(i);
        const glm::dvec3 out = at(i + 2) - at(i + 1);
        const glm::dvec3 turn = glm::cross(in, out);
        const double limit = kStraight * glm::length(in) * glm::length(out);
        if (area2 > 0.0 ? glm::dot(turn, normal) < -limit : glm::length(turn) > limit) {
            fail("face with " + std::to_string(n) +
                 " vertices is not convex, and tinyobjloader triangulates only convex polygons "
                 "correctly; triangulate the mesh when exporting it");
        }
    }
}

// ---------------------------------------------------------------------------------

std::string readFile(const std::string& path) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!file) fail(path, 0, std::string("cannot open: ") + std::strerror(errno));
    std::string text;
    std::error_code noSize;
    const auto size = std::filesystem::file_size(path, noSize);
    if (!noSize) text.reserve(static_cast<size_t>(size));
    char chunk[1 << 16];
    for (size_t got; (got = std::fread(chunk, 1, sizeof chunk, file.get())) > 0;) text.append(chunk, got);
    // A directory opens on Linux but does not read (EISDIR).
    if (std::ferror(file.get())) fail(path, 0, std::string("cannot read: ") + std::strerror(errno));
    return text;
}

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

// The text by value: it is edited (a byte order mark dropped, 't' statements hidden)
// before tinyobjloader reads it. `path` only names it in messages.
Mesh parseObjText(std::string text, const std::string& path) {
    // A UTF-8 byte order mark (some Windows tools write one) would make tinyobjloader
    // skip the first line, and with it a vertex.
    if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
    if (text.empty()) fail(path, 0, "is empty; an OBJ file lists vertices ('v') and faces ('f')");
    {
        ObjValidator validator(path, text);
        validator.run();
        if (validator.faceCount() == 0) {
            fail(path, 0, "has no faces ('f' lines), only " + std::to_string(validator.vertexCount()) +
                              " vertices; there is nothing to draw");
        }
        // A comment now, on the same line: line numbers stay as they were.
        for (size_t offset : validator.hidden()) text[offset] = '#';
    }

    // Materials are the scene file's business: tinyobjloader gets an empty .mtl, so
    // that an `mtllib` it cannot find is not even looked for.
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromString(text, std::string(), config)) {
        // Not expected once the validation has passed; kept so that nothing is silent.
        std::string why = reader.Error();
        while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
        fail(path, 0, "tinyobjloader: " + why);
    }
    std::string().swap(text);
    const tinyobj::attrib_t& attrib = reader.GetAttrib();

    // One vertex per distinct (position, normal, texcoord) triple. The vertices made
    // from one file position are chained from head[position]: seams make only a few
    // per position, so walking the chain is cheaper than hashing triples.
    struct Corner {
        int normal, texcoord;
        uint32_t next;
    };
    const size_t positionCount = attrib.vertices.size() / 3;
    const size_t normalCount = attrib.normals.size() / 3;
    const size_t texcoordCount = attrib.texcoords.size() / 2;
    std::vector<uint32_t> head(positionCount, kNone);
    std::vector<Corner> corners;
    std::vector<uint32_t> positionOf;
    size_t triangleCount = 0;
    for (const tinyobj::shape_t& shape : reader.GetShapes()) triangleCount += shape.mesh.indices.size() / 3;
    corners.reserve(positionCount);
    positionOf.reserve(positionCount);

    Mesh mesh;
    mesh.name = std::filesystem::path(path).stem().string();
    mesh.triangles.reserve(triangleCount);
    bool anyTexcoord = false;
    for (const tinyobj::shape_t& shape : reader.GetShapes()) {
        const std::vector<tinyobj::index_t>& indices = shape.mesh.indices;
        for (size_t i = 0; i + 2 < indices.size(); i += 3) {
            glm::uvec3 triangle;
            for (int k = 0; k < 3; ++k) {
                const tinyobj::index_t& ix = indices[i + static_cast<size_t>(k)];
                // Validated above; checked again because a wrong index here would
                // write out of bounds, not just draw a wrong triangle.
                if (ix.vertex_index < 0 || size_t(ix.vertex_index) >= positionCount ||
                    ix.normal_index >= int(normalCount) || ix.texcoord_index >= int(texcoordCount)) {
                    fail(path, 0, "tinyobjloader returned an index out of range (did the file change while it was read?)");
                }
                const auto position = static_cast<uint32_t>(ix.vertex_index);
                uint32_t vertex = head[position];
                while (vertex != kNone &&
                       (corners[vertex].normal != ix.normal_index || corners[vertex].texcoord != ix.texcoord_index)) {
                    vertex = corners[vertex].next;
                }
                if (vertex == kNone) {
                    vertex = static_cast<uint32_t>(corners.size());
                    corners.push_back({ix.normal_index, ix.texcoord_index, head[position]});
                    positionOf.push_back(position);
                    head[position] = vertex;
                    anyTexcoord = anyTexcoord || ix.texcoord_index >= 0;
                }
                triangle[k] = vertex;
            }
            mesh.triangles.push_back(triangle);
        }
    }
    if (mesh.triangles.empty()) {
        // Possible only if tinyobjloader drops every polygon (all of them degenerate).
        fail(path, 0, "has no faces that make triangles; there is nothing to draw");
    }

    const size_t vertexCount = corners.size();
    mesh.positions.resize(vertexCount);
    mesh.normals.resize(vertexCount);
    if (anyTexcoord) mesh.texcoords.resize(vertexCount, glm::vec2(0.0f));
    std::vector<bool> generate(vertexCount, false);
    bool anyGenerated = false;
    for (size_t v = 0; v < vertexCount; ++v) {
        const size_t p = positionOf[v];
        mesh.positions[v] = glm::vec3(attrib.vertices[3 * p], attrib.vertices[3 * p + 1], attrib.vertices[3 * p + 2]);
        const Corner& c = corners[v];
        if (c.texcoord >= 0) {
            const auto t = static_cast<size_t>(c.texcoord);
            mesh.texcoords[v] = glm::vec2(attrib.texcoords[2 * t], attrib.texcoords[2 * t + 1]);
        }
        if (c.normal >= 0) {
            const auto n = static_cast<size_t>(c.normal);
            const glm::dvec3 fileNormal(attrib.normals[3 * n], attrib.normals[3 * n + 1], attrib.normals[3 * n + 2]);
            // In double: the square of a tiny but valid normal (1e-30) underflows in float.
            const double length = glm::length(fileNormal);
            if (length > 0.0) {
                mesh.normals[v] = glm::vec3(fileNormal / length);
                continue;
            }
            // A zero-length normal in the file: as if there were none.
        }
        generate[v] = true;
        anyGenerated = true;
    }

    if (anyGenerated) {
        // Area-weighted normals (as computeVertexNormals), summed per file position
        // rather than per vertex, so that a texcoord seam does not split the shading.
        std::vector<glm::dvec3> sums(positionCount, glm::dvec3(0.0));
        for (const glm::uvec3& t : mesh.triangles) {
            const glm::dvec3 p0(mesh.positions[t.x]);
            const glm::dvec3 weighted =
                glm::cross(glm::dvec3(mesh.positions[t.y]) - p0, glm::dvec3(mesh.positions[t.z]) - p0);
            for (int k = 0; k < 3; ++k) sums[positionOf[t[k]]] += weighted;
        }
        for (size_t v = 0; v < vertexCount; ++v) {
            if (!generate[v]) continue;
            const glm::dvec3& sum = sums[positionOf[v]];
            const double length = glm::length(sum);
            // Only degenerate triangles around it: +y, never NaN.
            mesh.normals[v] = length > 0.0 && std::isfinite(length) ? glm::vec3(sum / length)
                                                                    : glm::vec3(0.0f, 1.0f, 0.0f);
        }
    }
    return mesh;
}

}  // namespace

Mesh parseObj(const std::string& text, const std::string& nameForMessages) {
    return parseObjText(text, nameForMessages);
}

Mesh loadObj(const std::string& path) { return parseObjText(readFile(path), path); }

}  // namespace cg
