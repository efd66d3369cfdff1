#pragma once
// The stages of the software rasterizer (cg/raster/rasterizer.h) and what they hand each
// other; private to the files of this folder, one stage of the lecture's pipeline each:
//
//   clip.cpp        clip space: outcodes, the perspective divide and the viewport,
//                   homogeneous clipping (near plane, guard band)
//   setup.cpp       triangle setup: culling, bounds, coverage of small triangles, the
//                   depth plane, a chunk of triangles at a time
//   tiles.cpp       binning into screen tiles, then per tile the fill (edge functions)
//                   and the depth test, which leave the visible triangle of each pixel
//   shade.cpp       deferred shading: per visible pixel the attributes, interpolated
//                   perspective-correct or affine, and the draw's fragment stage
//   rasterizer.cpp  the Rasterizer: begin(), draw() and finish() run the stages on the
//                   thread pool (cg/parallel.h)
//
// The edge functions and the fill rule are here, inline: setup, binning and the fill
// all evaluate them, and they must agree to the bit.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <utility>
#include <vector>

#include "cg/raster/rasterizer.h"

namespace cg::raster::stages {

// Screen positions are snapped to 1/256 pixel (8 bits below the pixel, as GPUs do), so
// that the edge functions are exact integers and two triangles that share an edge see
// exactly the same edge.
constexpr int kSubpixelBits = 8;
constexpr int64_t kSubpixels = int64_t(1) << kSubpixelBits;
constexpr int64_t kHalfPixel = kSubpixels / 2;  // pixel centres are at (x + 0.5, y + 0.5)

// Tiles: the unit of parallel work and of the per-pixel buffers, which a tile keeps in
// the core's cache. Blocks: the unit inside a tile that a triangle covers wholly, misses
// wholly or covers in part, so that big triangles are not tested pixel by pixel.
constexpr int kTileBits = 6;
constexpr int kTileSize = 1 << kTileBits;  // 64 x 64 pixels
constexpr int kBlockSize = 8;
// A tile's per-pixel buffers have kBlockSize columns more than the tile, so that a row
// of kBlockSize pixels can start at any column; what lands there is never shaded.
constexpr int kTileStride = kTileSize + kBlockSize;
constexpr int kTileBufferSize = kTileStride * kTileSize;

// Triangles whose bounds hold at most 4 x 4 pixel centres (most of them in a dense
// mesh) have their coverage found once at setup: one that covers no pixel centre costs
// nothing more, the others are rasterized from a bit mask.
constexpr int kSmallSize = 4;

// Triangles are set up in chunks of fixed size; a covered pixel names its triangle by
// (chunk, index in the chunk) in 32 bits. Clipping makes at most 7 triangles of one (a
// 9-gon after 6 planes), so an index fits in kLocalBits.
constexpr uint32_t kChunkSize = 2048;
constexpr int kLocalBits = 14;
constexpr uint32_t kLocalMask = (1u << kLocalBits) - 1;
constexpr uint32_t kMaxChunks = (1u << (32 - kLocalBits)) - 1;  // the all-ones id is kNoTriangle
constexpr uint32_t kNoTriangle = 0xFFFFFFFFu;
static_assert(7 * kChunkSize <= kLocalMask + 1, "a chunk's clipped triangles must fit its index bits");

// A vertex reference with this bit set names a vertex made by clipping (in its chunk),
// else a vertex of the draw.
constexpr uint32_t kClippedVertex = 0x80000000u;

// The guard band: triangles are not clipped at the sides of the view, only at the near
// plane; their bounds are clamped to the image and the tiles. Only a triangle with a
// vertex so far out that the fixed-point edge functions could overflow is clipped, at
// the guard-band planes |x|, |y| <= G w with G = 2^20 / (image width or height): then
// |screen x| <= 2^19 + 2^13 pixels, fixed-point coordinates stay below 2^28 and the
// products in the edge functions below 2^58, far from the int64 limit.
constexpr float kGuardBandPixels = float(1 << 20);
constexpr int kMaxImageSize = 16384;

// Outcodes: which frustum planes a vertex is outside of, and whether its triangle has to
// go through the clipper.
enum : uint8_t {
    kOutsideLeft = 1,
    kOutsideRight = 2,
    kOutsideBottom = 4,
    kOutsideTop = 8,
    kOutsideNear = 16,
    kOutsideFar = 32,
    kOutsideFrustum = 63,
    kNeedsClipping = 64,  // behind the near plane, beyond the guard band, w < kMinW, or not a number
};

// A vertex on the screen: x right and y down in 1/256 pixels, depth in [0, 1].
struct ScreenVertex {
    int32_t x, y;
    float depth;
    float invW;
};

struct Viewport {
    float halfWidth, halfHeight;
    float guardX, guardY;  // the guard band in normalized device coordinates
};

// A triangle ready to rasterize and to shade, oriented so that its area is positive in
// the y-down screen space (64 bytes, one cache line).
struct SetupTriangle {
    int32_t x[3], y[3];  // 1/256 pixels
    // Depth is affine in screen space: depth(x, y) = (origin + dy (y - minY)) + dx (x - minX),
    // always evaluated in that order so that every path gives the same float.
    float depthOrigin, depthDx, depthDy;
    uint32_t vertex[3];  // kClippedVertex | index into the chunk's vertices, or index into the draw's
    uint32_t triangle;   // into the draw's triangle list
    uint16_t minX, minY, maxX, maxY;  // the pixels whose centres the bounds hold, clamped to the image
    uint32_t coverage;  // small triangles: bit 4 (y - minY) + (x - minX) per covered pixel; else 0
};

// The edge functions of a triangle: E_k(p) = a_k (p.x - x) + b_k (p.y - y) for the edge
// opposite vertex k, positive inside; it is twice the area of the triangle that p makes
// with the edge, so E_k / area is the barycentric coordinate of vertex k.
struct Edges {
    int64_t a[3], b[3];   // per 1/256 pixel in x and in y
    int64_t bias[3];      // 0 for a top or left edge, -1 else: the fill rule
    int64_t atOrigin[3];  // E_k + bias_k at the centre of pixel (x0, y0)
};

// The top-left rule (Direct3D's, for y down): a pixel centre exactly on an edge belongs
// to the triangle if the edge is a top edge (horizontal, the triangle below it) or a left
// edge. With positive area in y-down space the vertices run clockwise on the screen, so
// an edge going up (dy < 0) is a left edge and one going right along a row (dy = 0,
// dx > 0) is a top edge. Two triangles sharing an edge run it in opposite directions,
// so exactly one of them owns a centre on it.
inline int64_t fillRuleBias(int64_t dx, int64_t dy) {
    return (dy < 0 || (dy == 0 && dx > 0)) ? 0 : -1;
}

inline Edges makeEdges(const SetupTriangle& t, int x0, int y0) {
    Edges e;
    const int64_t px = int64_t(x0) * kSubpixels + kHalfPixel;
    const int64_t py = int64_t(y0) * kSubpixels + kHalfPixel;
    for (int k = 0; k < 3; ++k) {
        const int from = (k + 1) % 3, to = (k + 2) % 3;
        const int64_t dx = int64_t(t.x[to]) - t.x[from];
        const int64_t dy = int64_t(t.y[to]) - t.y[from];
        e.a[k] = -dy;
        e.b[k] = dx;
        e.bias[k] = fillRuleBias(dx, dy);
        e.atOrigin[k] = e.a[k] * (px - t.x[from]) + e.b[k] * (py - t.y[from]) + e.bias[k];
    }
    return e;
}

// A draw, kept until finish().
struct DrawState {
    std::vector<Vertex> vertices;
    std::vector<ScreenVertex> screen;  // one per vertex
    std::vector<uint8_t> outcodes;     // one per vertex
    DrawOptions options;
    FragmentFunction fragment = nullptr;
    const void* user = nullptr;
};

// A run of kChunkSize submitted triangles (fewer at a draw's end), set up and binned by
// one thread.
struct Chunk {
    uint32_t draw = 0;
    std::vector<SetupTriangle> triangles;
    std::vector<Vertex> clippedVertices;  // made by clipping
    std::vector<ScreenVertex> clippedScreen;
    // The indices of the triangles touching tile t are binItems[binStart[t] .. binStart[t + 1]).
    std::vector<uint32_t> binStart;
    std::vector<uint16_t> binItems;
    uint64_t culled = 0, clipped = 0;
    int64_t badTriangle = -1;  // the first triangle with an index out of range
};

// What binning a chunk needs, kept from chunk to chunk.
struct BinningScratch {
    std::vector<std::pair<uint32_t, uint16_t>> binned;  // (tile, triangle)
    std::vector<uint32_t> cursor;                       // per tile
};

struct FrameGeometry {
    int width = 0, height = 0;
    int tilesX = 0, tilesY = 0;
    Viewport viewport{};
};

struct TileBounds {
    int x0, y0, x1, y1;  // inclusive, in pixels
};

// The pixels of tile `tile` (numbered row by row), cut to the image.
inline TileBounds tileBounds(const FrameGeometry& frame, size_t tile) {
    const int tx = int(tile % size_t(frame.tilesX)), ty = int(tile / size_t(frame.tilesX));
    TileBounds bounds;
    bounds.x0 = tx * kTileSize;
    bounds.y0 = ty * kTileSize;
    bounds.x1 = std::min(bounds.x0 + kTileSize, frame.width) - 1;
    bounds.y1 = std::min(bounds.y0 + kTileSize, frame.height) - 1;
    return bounds;
}

// What shading a pixel of one triangle needs, made once for a run of its pixels.
struct ShadingSetup {
    uint32_t id = kNoTriangle;
    // The edge functions of vertices 1 and 2 (see Edges): E_k(p) = a_k p.x + b_k p.y + c_k.
    int64_t a1 = 0, b1 = 0, c1 = 0, a2 = 0, b2 = 0, c2 = 0;
    int64_t area = 1;
    float inverseArea = 1.0f;
    float invW[3] = {};
    // The attributes at vertex 0, and those at vertices 1 and 2 minus those at 0; zero
    // beyond the draw's count, up to the width the shading routine interpolates.
    float base[kMaxAttributes] = {};
    float delta1[kMaxAttributes] = {}, delta2[kMaxAttributes] = {};
    FragmentFunction fragment = nullptr;
    const void* user = nullptr;
    uint32_t triangle = 0;
    void (*shade)(const ShadingSetup&, int x0, int x1, int y, glm::vec3* row) = nullptr;
};

// Recently shaded triangles, by id: a triangle's pixels come in several runs (one per
// row), and each would otherwise set it up again.
constexpr int kShadingCacheSize = 64;

// ---------------------------------------------------------------------------------
// The stages

// clip.cpp: the outcodes and screen positions of the draw's vertices [first, end).
void projectVertices(DrawState& draw, const Viewport& viewport, size_t first, size_t end);

// clip.cpp: the slow path, for a triangle with a vertex behind the near plane (or beyond
// the guard band, or not a number): clipped in clip space, then set up as a fan.
void clipTriangle(Chunk& chunk, const FrameGeometry& frame, const DrawState& draw, glm::uvec3 indices,
                  uint32_t triangle);

// setup.cpp: sets up one triangle on the screen (r0..r2: where its attributes are) and
// appends it to the chunk, unless it is culled or covers no pixel centre.
void setupTriangle(Chunk& chunk, const FrameGeometry& frame, bool cullBackFaces, const ScreenVertex& s0,
                   const ScreenVertex& v1, const ScreenVertex& v2, uint32_t r0, uint32_t r1, uint32_t r2,
                   uint32_t triangle);

// setup.cpp: sets up the triangles [first, first + count) of a draw into the chunk; stops
// at the first with a vertex index out of range (chunk.badTriangle).
void setupChunk(Chunk& chunk, const FrameGeometry& frame, const DrawState& draw, const glm::uvec3* triangles,
                size_t first, size_t count);

// tiles.cpp: bins the chunk's set-up triangles to the tiles they touch.
void binChunk(Chunk& chunk, const FrameGeometry& frame, BinningScratch& scratch);

// tiles.cpp: the visible triangle of each pixel of the tile (ids: the tile's
// kTileBufferSize entries), from the bins of chunks [0, chunkCount) in submission order;
// depth is the thread's scratch. Returns whether any triangle touched the tile (else
// nothing is written).
bool rasterizeTile(const Chunk* chunks, size_t chunkCount, const FrameGeometry& frame, size_t tile,
                   float* depth, uint32_t* ids);

// shade.cpp: shades each covered pixel of the tile once, into target; cache is the
// thread's (kShadingCacheSize entries). Returns the number of pixels shaded.
uint64_t shadeTile(const Chunk* chunks, const DrawState* draws, const FrameGeometry& frame, size_t tile,
                   const uint32_t* ids, ShadingSetup* cache, Image& target);

}  // namespace cg::raster::stages
