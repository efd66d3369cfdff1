// Triangle setup (see stages.h): culling, the pixel bounds, the coverage of small
// triangles, and the depth plane, from the snapped screen positions; triangles that need
// clipping go through clip.cpp first. The edge functions and the top-left fill rule it
// evaluates are in stages.h.
#include <algorithm>

#include "stages.h"

namespace cg::raster::stages {

namespace {

// floor(a / 2^kSubpixelBits), also for negative a.
inline int64_t floorToPixel(int64_t a) {
    return a >= 0 ? a / kSubpixels : -((-a + kSubpixels - 1) / kSubpixels);
}

}  // namespace

void setupTriangle(Chunk& chunk, const FrameGeometry& frame, bool cullBackFaces, const ScreenVertex& s0,
                   const ScreenVertex& v1, const ScreenVertex& v2, uint32_t r0, uint32_t r1, uint32_t r2,
                   uint32_t triangle) {
    // Twice the signed area, in y-down screen space: with |coordinates| < 2^28 (the guard
    // band) the products stay below 2^58, far from the int64 limit.
    int64_t area =
        (int64_t(v1.x) - s0.x) * (int64_t(v2.y) - s0.y) - (int64_t(v1.y) - s0.y) * (int64_t(v2.x) - s0.x);
    if (area == 0) {  // zero area after snapping: it covers nothing
        ++chunk.culled;
        return;
    }
    // Counter-clockwise in normalized device coordinates (y up) is clockwise once y points
    // down: a front face has negative area here.
    const bool front = area < 0;
    if (!front && cullBackFaces) {
        ++chunk.culled;
        return;
    }
    // One orientation for the rest: positive area.
    const ScreenVertex& s1 = front ? v2 : v1;
    const ScreenVertex& s2 = front ? v1 : v2;
    if (front) {
        std::swap(r1, r2);
        area = -area;
    }

    // The pixel centres inside the bounds: the first centre at or after the minimum, the
    // last at or before the maximum.
    const int64_t lowX = std::min({s0.x, s1.x, s2.x}), highX = std::max({s0.x, s1.x, s2.x});
    const int64_t lowY = std::min({s0.y, s1.y, s2.y}), highY = std::max({s0.y, s1.y, s2.y});
    const int64_t minX = std::max<int64_t>(floorToPixel(lowX - kHalfPixel + kSubpixels - 1), 0);
    const int64_t maxX = std::min<int64_t>(floorToPixel(highX - kHalfPixel), frame.width - 1);
    const int64_t minY = std::max<int64_t>(floorToPixel(lowY - kHalfPixel + kSubpixels - 1), 0);
    const int64_t maxY = std::min<int64_t>(floorToPixel(highY - kHalfPixel), frame.height - 1);
    if (minX > maxX || minY > maxY) return;  // between pixel centres, or off the image

    SetupTriangle t;
    t.x[0] = s0.x, t.x[1] = s1.x, t.x[2] = s2.x;
    t.y[0] = s0.y, t.y[1] = s1.y, t.y[2] = s2.y;
    t.vertex[0] = r0, t.vertex[1] = r1, t.vertex[2] = r2;
    t.triangle = triangle;
    t.minX = uint16_t(minX), t.maxX = uint16_t(maxX);
    t.minY = uint16_t(minY), t.maxY = uint16_t(maxY);

    const Edges e = makeEdges(t, int(minX), int(minY));
    t.coverage = 0;
    if (maxX - minX < kSmallSize && maxY - minY < kSmallSize) {
        int64_t row0 = e.atOrigin[0], row1 = e.atOrigin[1], row2 = e.atOrigin[2];
        for (int j = 0; j <= maxY - minY; ++j) {
            int64_t e0 = row0, e1 = row1, e2 = row2;
            for (int i = 0; i <= maxX - minX; ++i) {
                t.coverage |= uint32_t((e0 | e1 | e2) >= 0) << (j * kSmallSize + i);
                e0 += e.a[0] * kSubpixels;
                e1 += e.a[1] * kSubpixels;
                e2 += e.a[2] * kSubpixels;
            }
            row0 += e.b[0] * kSubpixels;
            row1 += e.b[1] * kSubpixels;
            row2 += e.b[2] * kSubpixels;
        }
        if (t.coverage == 0) return;  // a sliver between pixel centres
    }

    // The depth plane from the barycentrics, depth = z0 + (z1 - z0) b1 + (z2 - z0) b2, in
    // double: the origin is the first pixel centre of the bounds.
    const double inverseArea = 1.0 / double(area);
    const double dz1 = double(s1.depth) - s0.depth, dz2 = double(s2.depth) - s0.depth;
    const double origin =
        s0.depth +
        (dz1 * double(e.atOrigin[1] - e.bias[1]) + dz2 * double(e.atOrigin[2] - e.bias[2])) * inverseArea;
    t.depthOrigin = float(origin);
    t.depthDx = float((dz1 * double(e.a[1]) + dz2 * double(e.a[2])) * double(kSubpixels) * inverseArea);
    t.depthDy = float((dz1 * double(e.b[1]) + dz2 * double(e.b[2])) * double(kSubpixels) * inverseArea);
    chunk.triangles.push_back(t);
}

void setupChunk(Chunk& chunk, const FrameGeometry& frame, const DrawState& draw, const glm::uvec3* triangles,
                size_t first, size_t count) {
    chunk.triangles.clear();
    chunk.clippedVertices.clear();
    chunk.clippedScreen.clear();
    chunk.culled = chunk.clipped = 0;
    chunk.badTriangle = -1;
    const size_t vertexCount = draw.vertices.size();
    const ScreenVertex* screen = draw.screen.data();
    const uint8_t* outcodes = draw.outcodes.data();
    const bool cull = draw.options.cullBackFaces;
    for (size_t t = first; t < first + count; ++t) {
        const glm::uvec3 v = triangles[t];
        if (v.x >= vertexCount || v.y >= vertexCount || v.z >= vertexCount) {
            chunk.badTriangle = static_cast<int64_t>(t);
            return;
        }
        const uint8_t o0 = outcodes[v.x], o1 = outcodes[v.y], o2 = outcodes[v.z];
        if (o0 & o1 & o2 & kOutsideFrustum) {  // wholly outside one plane
            ++chunk.culled;
            continue;
        }
        if ((o0 | o1 | o2) & kNeedsClipping) {
            clipTriangle(chunk, frame, draw, v, static_cast<uint32_t>(t));
            continue;
        }
        setupTriangle(chunk, frame, cull, screen[v.x], screen[v.y], screen[v.z], v.x, v.y, v.z,
                      static_cast<uint32_t>(t));
    }
}

}  // namespace cg::raster::stages
