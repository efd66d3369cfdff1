// Deferred shading (see stages.h): once visibility is known, each covered pixel is shaded
// once, from its triangle's barycentrics at the pixel centre: the attributes interpolated
// perspective-correct (a/w and 1/w, divided per pixel) or affine, then the draw's
// fragment stage.
#include <limits>

#include "stages.h"

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#endif

namespace cg::raster::stages {

namespace {

// Shades the pixels [x0, x1) of row y (at most a tile's width), all of one triangle:
// the barycentrics of each pixel centre, from the exact edge functions at the run's
// first pixel and their steps along the row; the attributes interpolated with them; the
// draw's fragment stage. The weights of the whole run come first, in loops the compiler
// vectorizes (in groups of 4, past the run's end too: a tile's row holds them).
// kWidth attributes are interpolated (0, 4 or 8: the draw's count rounded up, as fixed
// lengths vectorize), so that a draw with no attributes pays for no barycentrics.
template <bool kPerspective, int kWidth>
void shadeRun(const ShadingSetup& s, int x0, int x1, int y, glm::vec3* row) {
    float attributes[kMaxAttributes] = {};
    const int n = x1 - x0;
    if (kWidth == 0) {
        for (int i = 0; i < n; ++i) row[x0 + i] = s.fragment(attributes, s.triangle, s.user);
        return;
    }
    const int64_t px = int64_t(x0) * kSubpixels + kHalfPixel, py = int64_t(y) * kSubpixels + kHalfPixel;
    const int64_t e1 = s.a1 * px + s.b1 * py + s.c1, e2 = s.a2 * px + s.b2 * py + s.c2;
    const float w1Start = float(e1) * s.inverseArea, w2Start = float(e2) * s.inverseArea;
    const float w0Start = float(s.area - e1 - e2) * s.inverseArea;
    const float w1Step = float(s.a1 * kSubpixels) * s.inverseArea,
                w2Step = float(s.a2 * kSubpixels) * s.inverseArea;
    const float w0Step = -float((s.a1 + s.a2) * kSubpixels) * s.inverseArea;
    float weight1[kTileSize], weight2[kTileSize];
    constexpr int kGroup = 4;                          // one vector of floats
    for (int group = 0; group < n; group += kGroup) {  // whole groups: loops of fixed length
        for (int j = 0; j < kGroup; ++j) {
            const int i = group + j;
            const float w1 = w1Start + float(i) * w1Step, w2 = w2Start + float(i) * w2Step;
            if (kPerspective) {
                // (sum b_k a_k / w_k) / (sum b_k / w_k), written as weights on the
                // differences to vertex 0, so that an attribute that is the same at the
                // three vertices comes out exactly that value. FLT_MIN added to the sum
                // (lost in rounding unless the sum underflowed) keeps r finite: the
                // weights are then 0, vertex 0's attributes. No branch: it vectorizes.
                const float q0 = (w0Start + float(i) * w0Step) * s.invW[0];
                const float q1 = w1 * s.invW[1], q2 = w2 * s.invW[2];
                const float r = 1.0f / (q0 + q1 + q2 + std::numeric_limits<float>::min());
                weight1[i] = q1 * r;
                weight2[i] = q2 * r;
            } else {
                weight1[i] = w1;
                weight2[i] = w2;
            }
        }
    }
    for (int i = 0; i < n; ++i) {
        for (int k = 0; k < kWidth; ++k)
            attributes[k] = s.base[k] + weight1[i] * s.delta1[k] + weight2[i] * s.delta2[k];
        row[x0 + i] = s.fragment(attributes, s.triangle, s.user);
    }
}

// Whether the kBlockSize ids from `ids` on are all background.
inline bool allBackground(const uint32_t* ids) {
    uint32_t all = kNoTriangle;
    for (int i = 0; i < kBlockSize; ++i) all &= ids[i];
    return all == kNoTriangle;
}

// The end of the run of pixels with this id that starts at x, at most last + 1. Four ids
// at a time where the machine compares them at once: a run's end is then one branch the
// processor mispredicts, not one per pixel.
inline int runEnd(const uint32_t* row, int x, int last, uint32_t id) {
#if defined(__SSE2__) || defined(_M_X64)
    static constexpr int8_t kTrailingOnes[16] = {0, 1, 0, 2, 0, 1, 0, 3, 0, 1, 0, 2, 0, 1, 0, 4};
    const __m128i wanted = _mm_set1_epi32(int32_t(id));
    for (; x + 3 <= last; x += 4) {
        const __m128i ids = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x));
        const int same = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(ids, wanted)));
        if (same != 0xF) return x + kTrailingOnes[same];
    }
#endif
    while (x <= last && row[x] == id) ++x;
    return x;
}

// The shading setup of triangle `id` (chunk and index): its edge functions, 1/w at the
// vertices and the attribute differences.
void prepareShading(ShadingSetup& s, uint32_t id, const Chunk* chunks, const DrawState* draws) {
    const Chunk& chunk = chunks[id >> kLocalBits];
    const SetupTriangle& t = chunk.triangles[id & kLocalMask];
    const DrawState& draw = draws[chunk.draw];
    s.id = id;
    s.fragment = draw.fragment;
    s.user = draw.user;
    s.triangle = t.triangle;
    const int count = draw.options.attributeCount;
    const bool perspective = draw.options.interpolation == Interpolation::Perspective;
    if (count == 0) {  // a flat colour needs no barycentrics
        s.shade = shadeRun<false, 0>;
        return;
    }
    const int width = count <= 4 ? 4 : 8;
    s.shade = perspective ? (width == 4 ? shadeRun<true, 4> : shadeRun<true, 8>)
                          : (width == 4 ? shadeRun<false, 4> : shadeRun<false, 8>);
    // E_1 is the edge from vertex 2 to vertex 0, E_2 the one from 0 to 1 (see makeEdges).
    s.a1 = int64_t(t.y[2]) - t.y[0];
    s.b1 = int64_t(t.x[0]) - t.x[2];
    s.c1 = -(s.a1 * t.x[2] + s.b1 * t.y[2]);
    s.a2 = int64_t(t.y[0]) - t.y[1];
    s.b2 = int64_t(t.x[1]) - t.x[0];
    s.c2 = -(s.a2 * t.x[0] + s.b2 * t.y[0]);
    s.area = s.a2 * (int64_t(t.x[2]) - t.x[0]) + s.b2 * (int64_t(t.y[2]) - t.y[0]);
    s.inverseArea = float(1.0 / double(s.area));
    const float* attributes[3];
    for (int k = 0; k < 3; ++k) {
        const uint32_t ref = t.vertex[k];
        if (ref & kClippedVertex) {
            attributes[k] = chunk.clippedVertices[ref & ~kClippedVertex].attributes;
            s.invW[k] = chunk.clippedScreen[ref & ~kClippedVertex].invW;
        } else {
            attributes[k] = draw.vertices[ref].attributes;
            s.invW[k] = draw.screen[ref].invW;
        }
    }
    for (int i = 0; i < width; ++i) {
        const bool used = i < count;
        s.base[i] = used ? attributes[0][i] : 0.0f;
        s.delta1[i] = used ? attributes[1][i] - attributes[0][i] : 0.0f;
        s.delta2[i] = used ? attributes[2][i] - attributes[0][i] : 0.0f;
    }
}

}  // namespace

uint64_t shadeTile(const Chunk* chunks, const DrawState* draws, const FrameGeometry& frame, size_t tile,
                   const uint32_t* ids, ShadingSetup* cache, Image& target) {
    const TileBounds bounds = tileBounds(frame, tile);
    // Once per covered pixel, in runs of pixels of the same triangle.
    // The cache's ids name this frame's triangles only.
    for (int i = 0; i < kShadingCacheSize; ++i) cache[i].id = kNoTriangle;
    uint64_t count = 0;
    for (int y = bounds.y0; y <= bounds.y1; ++y) {
        const uint32_t* row = ids + (y - bounds.y0) * kTileStride - bounds.x0;
        glm::vec3* out = &target.at(0, y);
        for (int x = bounds.x0; x <= bounds.x1;) {
            const uint32_t id = row[x];
            if (id == kNoTriangle) {  // the background, already there
                ++x;
                while (x + kBlockSize - 1 <= bounds.x1 && allBackground(row + x)) x += kBlockSize;
                continue;
            }
            const int end = runEnd(row, x + 1, bounds.x1, id);
            ShadingSetup& setup = cache[(id ^ (id >> 7)) % kShadingCacheSize];
            if (setup.id != id) prepareShading(setup, id, chunks, draws);
            setup.shade(setup, x, end, y, out);
            count += uint64_t(end - x);
            x = end;
        }
    }
    return count;
}

}  // namespace cg::raster::stages
