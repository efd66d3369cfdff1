// Clip space, the first stage of the rasterizer (see stages.h): which frustum planes each
// vertex is outside of, the perspective divide and the viewport transform, and the
// clipping of the few triangles that need it, in homogeneous coordinates, where the
// attributes are still linear.
#include <algorithm>
#include <cmath>
#include <limits>

#include "stages.h"

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#endif

namespace cg::raster::stages {

namespace {

// Vertices closer to the eye plane than this (w < kMinW, including w <= 0, which a
// vertex beyond the far plane can have) are clipped away, so that 1/w is finite.
constexpr float kMinW = 1e-30f;

// Rounds to the nearest integer (ties to even), without a library call in the vertex loop.
inline int32_t roundToInt(float v) {
#if defined(__SSE2__) || defined(_M_X64)
    return _mm_cvtss_si32(_mm_set_ss(v));
#else
    return static_cast<int32_t>(std::lrint(v));
#endif
}

// The perspective divide and the viewport transform; the image's row 0 is at the top,
// so y flips. Every vertex goes through this one function, the draw's and those made
// by clipping alike, so a vertex shared by two triangles lands on the same subpixel.
inline ScreenVertex toScreen(const glm::vec4& clip, const Viewport& viewport) {
    const float invW = 1.0f / clip.w;
    const float sx = (clip.x * invW + 1.0f) * viewport.halfWidth;
    const float sy = (1.0f - clip.y * invW) * viewport.halfHeight;
    ScreenVertex s;
    s.x = roundToInt(sx * float(kSubpixels));
    s.y = roundToInt(sy * float(kSubpixels));
    s.depth = clip.z * invW * 0.5f + 0.5f;
    s.invW = invW;
    return s;
}

// Written so that a NaN fails every "inside" comparison and goes to the clipper, which
// drops it.
inline uint8_t outcode(const glm::vec4& c, const Viewport& viewport) {
    uint8_t code = 0;
    if (c.x < -c.w) code |= kOutsideLeft;
    if (c.x > c.w) code |= kOutsideRight;
    if (c.y < -c.w) code |= kOutsideBottom;
    if (c.y > c.w) code |= kOutsideTop;
    if (c.z < -c.w) code |= kOutsideNear;
    if (c.z > c.w) code |= kOutsideFar;
    const bool drawable = c.z >= -c.w && c.w >= kMinW && c.w <= std::numeric_limits<float>::max() &&
                          std::fabs(c.x) <= viewport.guardX * c.w && std::fabs(c.y) <= viewport.guardY * c.w;
    if (!drawable) code |= kNeedsClipping;
    return code;
}

// A plane of clip space: inside where dot(normal, clip) + offset >= 0.
struct ClipPlane {
    glm::vec4 normal;
    float offset;
};

inline float distanceTo(const ClipPlane& plane, const glm::vec4& c) {
    return plane.normal.x * c.x + plane.normal.y * c.y + plane.normal.z * c.z + plane.normal.w * c.w +
           plane.offset;
}

constexpr int kMaxPolygon = 3 + 6;  // a triangle clipped by 6 planes

// Sutherland–Hodgman: the part of the polygon inside the plane, attributes interpolated
// linearly in clip space (where they are linear). The point where an edge crosses the
// plane is computed from its inside end towards its outside end, whichever way the
// polygon runs, so that the neighbour sharing the edge gets the very same vertex.
int clipPolygon(const Vertex* in, int count, Vertex* out, const ClipPlane& plane, int attributeCount) {
    int n = 0;
    for (int i = 0; i < count; ++i) {
        const Vertex& a = in[i];
        const Vertex& b = in[(i + 1) % count];
        const float da = distanceTo(plane, a.clip), db = distanceTo(plane, b.clip);
        if (da >= 0.0f) out[n++] = a;
        if ((da >= 0.0f) != (db >= 0.0f)) {
            const bool aInside = da >= 0.0f;
            const Vertex& inside = aInside ? a : b;
            const Vertex& outside = aInside ? b : a;
            const float dIn = aInside ? da : db, dOut = aInside ? db : da;
            const float s = dIn / (dIn - dOut);
            Vertex& v = out[n++];
            v.clip = inside.clip + s * (outside.clip - inside.clip);
            for (int k = 0; k < attributeCount; ++k) {
                v.attributes[k] = inside.attributes[k] + s * (outside.attributes[k] - inside.attributes[k]);
            }
        }
    }
    return n;
}

}  // namespace

void projectVertices(DrawState& draw, const Viewport& viewport, size_t first, size_t end) {
    for (size_t i = first; i < end; ++i) {
        const glm::vec4 c = draw.vertices[i].clip;
        draw.outcodes[i] = outcode(c, viewport);
        draw.screen[i] = toScreen(c, viewport);  // used only when no clipping is needed
    }
}

void clipTriangle(Chunk& chunk, const FrameGeometry& frame, const DrawState& draw, glm::uvec3 indices,
                  uint32_t triangle) {
    const int attributeCount = draw.options.attributeCount;
    Vertex polygon[2][kMaxPolygon];
    bool behindNear = false, nearEye = false, left = false, right = false, bottom = false, top = false;
    for (int k = 0; k < 3; ++k) {
        const Vertex& v = draw.vertices[indices[k]];
        const glm::vec4 c = v.clip;
        if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z) || !std::isfinite(c.w)) {
            ++chunk.culled;
            return;
        }
        behindNear |= c.z < -c.w;
        nearEye |= c.w < kMinW;
        left |= -c.x > frame.viewport.guardX * c.w;
        right |= c.x > frame.viewport.guardX * c.w;
        bottom |= -c.y > frame.viewport.guardY * c.w;
        top |= c.y > frame.viewport.guardY * c.w;
        polygon[0][k].clip = c;
        std::copy(v.attributes, v.attributes + attributeCount, polygon[0][k].attributes);
    }
    const float gx = frame.viewport.guardX, gy = frame.viewport.guardY;
    const std::pair<bool, ClipPlane> planes[] = {
        {behindNear, {{0, 0, 1, 1}, 0.0f}},  // z >= -w
        {nearEye, {{0, 0, 0, 1}, -kMinW}},   // w >= kMinW
        {left, {{1, 0, 0, gx}, 0.0f}},       // x >= -G w
        {right, {{-1, 0, 0, gx}, 0.0f}},     // x <= G w
        {bottom, {{0, 1, 0, gy}, 0.0f}},     // y >= -G w
        {top, {{0, -1, 0, gy}, 0.0f}},       // y <= G w
    };
    int n = 3, current = 0;
    for (const auto& [needed, plane] : planes) {
        if (!needed) continue;
        n = clipPolygon(polygon[current], n, polygon[1 - current], plane, attributeCount);
        current = 1 - current;
        if (n < 3) break;
    }
    if (n < 3) {  // nothing left inside the planes
        ++chunk.culled;
        return;
    }

    ScreenVertex screen[kMaxPolygon];
    for (int i = 0; i < n; ++i) {
        screen[i] = toScreen(polygon[current][i].clip, frame.viewport);
        // A guard against what rounding could still do at the edges of float: beyond
        // this the edge functions could overflow.
        constexpr float kLimit = float(1 << 29);
        const float sx = float(screen[i].x), sy = float(screen[i].y);
        if (!(std::fabs(sx) < kLimit && std::fabs(sy) < kLimit && std::isfinite(screen[i].invW))) {
            ++chunk.culled;
            return;
        }
    }
    const uint32_t base = static_cast<uint32_t>(chunk.clippedVertices.size());
    for (int i = 0; i < n; ++i) {
        chunk.clippedVertices.push_back(polygon[current][i]);
        chunk.clippedScreen.push_back(screen[i]);
    }
    for (int i = 1; i + 1 < n; ++i) {
        ++chunk.clipped;
        setupTriangle(chunk, frame, draw.options.cullBackFaces, screen[0], screen[i], screen[i + 1],
                      kClippedVertex | base, kClippedVertex | (base + i), kClippedVertex | (base + i + 1),
                      triangle);
    }
}

}  // namespace cg::raster::stages
