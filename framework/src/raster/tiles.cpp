// The tiles (see stages.h): each chunk's triangles binned to the 64 x 64 tiles they touch,
// then per tile, in submission order, the fill (which pixel centres a triangle covers,
// by its edge functions, a block of 8 x 8 pixels or a row of a narrow triangle at a time)
// and the depth test, which leave the visible triangle of each pixel for shading.
#include <algorithm>

#include "stages.h"

namespace cg::raster::stages {

namespace {

// Whether the triangle can touch the tile: no edge has the whole tile outside it. Tested
// at the tile's corner pixel centres where each edge function is largest.
bool touchesTile(const SetupTriangle& t, int x0, int y0, int x1, int y1) {
    const Edges e = makeEdges(t, x0, y0);
    for (int k = 0; k < 3; ++k) {
        const int64_t largest = e.atOrigin[k] + (std::max<int64_t>(e.a[k], 0) * (x1 - x0) +
                                                 std::max<int64_t>(e.b[k], 0) * (y1 - y0)) *
                                                    kSubpixels;
        if (largest < 0) return false;
    }
    return true;
}

// The depth test (less) of one fragment, kept when nearer; without a branch, which the
// edges of a triangle would make hard to predict.
inline void depthTest(bool covered, float z, float& depth, uint32_t& id, uint32_t triangleId) {
    const bool nearer = covered & (z < depth);
    depth = nearer ? z : depth;
    id = nearer ? triangleId : id;
}

// The depth test on a row of kCount pixels, `covered` all ones where the triangle covers
// the pixel centre. Written as loops of fixed length without branches,
// which the compiler turns into vector code.
template <int kCount = kBlockSize>
inline void depthTestRow(const uint32_t* covered, float rowDepth, float depthDx, int offset, float* depth,
                         uint32_t* ids, uint32_t triangleId) {
    float z[kCount];
    uint32_t pass[kCount];
    for (int i = 0; i < kCount; ++i) z[i] = rowDepth + depthDx * float(offset + i);
    for (int i = 0; i < kCount; ++i) pass[i] = covered[i] & (z[i] < depth[i] ? ~0u : 0u);
    for (int i = 0; i < kCount; ++i) depth[i] = pass[i] ? z[i] : depth[i];
    for (int i = 0; i < kCount; ++i) ids[i] = (triangleId & pass[i]) | (ids[i] & ~pass[i]);
}

constexpr uint32_t kAllCovered[kBlockSize] = {~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u, ~0u};

// Whether the triangle is under 2^14 / 256 = 64 pixels across in x and y. Then, over its
// bounds and kBlockSize pixels beyond, |E| < (2^14 * 74 + 2^14 * 66) * 256 < 2^30: the
// edge functions fit 32 bits exactly, and the compiler vectorizes them.
inline bool narrow(const SetupTriangle& t) {
    constexpr int32_t kLimit = 1 << 14;
    const int32_t dx = std::max({t.x[0], t.x[1], t.x[2]}) - std::min({t.x[0], t.x[1], t.x[2]});
    const int32_t dy = std::max({t.y[0], t.y[1], t.y[2]}) - std::min({t.y[0], t.y[1], t.y[2]});
    return dx < kLimit && dy < kLimit;
}

// A narrow triangle, row by row of its bounds (cut to the tile), four pixels at a time
// over the part of the row the triangle can cover; the edge functions in 32 bits.
// Exact: the same pixels as the 64-bit path.
void rasterizeNarrow(const SetupTriangle& t, const Edges& e, uint32_t triangleId, const TileBounds& tile,
                     int x0, int y0, int x1, int y1, float* depth, uint32_t* ids) {
    constexpr int kNarrowChunk = 4;  // one vector: rows of small triangles are short
    int32_t rowStart[3], stepX[3], stepY[3], alongRow[3][kNarrowChunk];
    float inverseStep[3];
    for (int k = 0; k < 3; ++k) {
        rowStart[k] = int32_t(e.atOrigin[k]);
        stepX[k] = int32_t(e.a[k] * kSubpixels);
        stepY[k] = int32_t(e.b[k] * kSubpixels);
        inverseStep[k] = stepX[k] != 0 ? 1.0f / float(stepX[k]) : 0.0f;
        for (int i = 0; i < kNarrowChunk; ++i) alongRow[k][i] = stepX[k] * i;
    }
    for (int y = y0; y <= y1;
         ++y, rowStart[0] += stepY[0], rowStart[1] += stepY[1], rowStart[2] += stepY[2]) {
        // Where along the row each edge function crosses 0, estimated in float only to
        // skip what is surely outside, with half a pixel to spare each way: for a
        // crossing within the row the estimate is off by less than 1e-5 pixels. The
        // exact test below decides every pixel.
        float from = 0.0f, to = float(x1 - x0);
        for (int k = 0; k < 3; ++k) {
            const float crossing = -float(rowStart[k]) * inverseStep[k];
            if (stepX[k] > 0) from = std::max(from, crossing - 0.5f);
            if (stepX[k] < 0) to = std::min(to, crossing + 0.5f);
            if (stepX[k] == 0 && rowStart[k] < 0) to = -1.0f;  // the row is outside this edge
        }
        if (!(from <= to)) continue;
        const int first = int(from), last = int(to);
        const float rowDepth = t.depthOrigin + t.depthDy * float(y - t.minY);
        float* d = depth + (y - tile.y0) * kTileStride + (x0 - tile.x0);
        uint32_t* id = ids + (y - tile.y0) * kTileStride + (x0 - tile.x0);
        for (int i = first; i <= last; i += kNarrowChunk) {
            const int32_t e0 = rowStart[0] + stepX[0] * i, e1 = rowStart[1] + stepX[1] * i,
                          e2 = rowStart[2] + stepX[2] * i;
            uint32_t covered[kNarrowChunk];
            for (int j = 0; j < kNarrowChunk; ++j) {
                covered[j] =
                    ((e0 + alongRow[0][j]) | (e1 + alongRow[1][j]) | (e2 + alongRow[2][j])) >= 0 ? ~0u : 0u;
            }
            depthTestRow<kNarrowChunk>(covered, rowDepth, t.depthDx, x0 + i - t.minX, d + i, id + i,
                                       triangleId);
        }
    }
}

void rasterize(const SetupTriangle& t, uint32_t triangleId, const TileBounds& tile, float* depth,
               uint32_t* ids) {
    if (t.coverage) {
        // The bounds may straddle tiles: only this tile's part.
        const int x0 = std::max<int>(t.minX, tile.x0), x1 = std::min<int>(t.maxX, tile.x1);
        const int y0 = std::max<int>(t.minY, tile.y0), y1 = std::min<int>(t.maxY, tile.y1);
        for (int y = y0; y <= y1; ++y) {
            const float rowDepth = t.depthOrigin + t.depthDy * float(y - t.minY);
            const uint32_t rowBits = t.coverage >> ((y - t.minY) * kSmallSize);
            for (int x = x0; x <= x1; ++x) {
                const int p = (y - tile.y0) * kTileStride + (x - tile.x0);
                depthTest((rowBits >> (x - t.minX)) & 1u, rowDepth + t.depthDx * float(x - t.minX), depth[p],
                          ids[p], triangleId);
            }
        }
        return;
    }
    const int x0 = std::max<int>(t.minX, tile.x0), x1 = std::min<int>(t.maxX, tile.x1);
    const int y0 = std::max<int>(t.minY, tile.y0), y1 = std::min<int>(t.maxY, tile.y1);
    if (x0 > x1 || y0 > y1) return;
    const Edges e = makeEdges(t, x0, y0);
    if (narrow(t)) {
        rasterizeNarrow(t, e, triangleId, tile, x0, y0, x1, y1, depth, ids);
        return;
    }
    int64_t stepX[3], stepY[3];
    for (int k = 0; k < 3; ++k) {
        stepX[k] = e.a[k] * kSubpixels;
        stepY[k] = e.b[k] * kSubpixels;
    }

    // Blocks of the tile's grid: their rows cut to the triangle's bounds, their columns
    // always whole, so that each row is one vector of kBlockSize. (The columns beyond the
    // bounds are outside the triangle, or beyond the image, whose pixels in the tile's
    // buffers are never shaded.)
    const int firstBlockY = y0 - (y0 - tile.y0) % kBlockSize, firstBlockX = x0 - (x0 - tile.x0) % kBlockSize;
    for (int by = firstBlockY; by <= y1; by += kBlockSize) {
        const int r0 = std::max(by, y0), r1 = std::min(by + kBlockSize - 1, y1);
        for (int bx = firstBlockX; bx <= x1; bx += kBlockSize) {
            // Each edge function at the block's first pixel centre, and its smallest and
            // largest value over the block's corners. An edge the block is wholly inside
            // of is left out of the per-pixel test (its value and steps set to 0).
            int64_t corner[3], sx[3], sy[3];
            bool outside = false, whole = true;
            for (int k = 0; k < 3; ++k) {
                corner[k] = e.atOrigin[k] + stepX[k] * (bx - x0) + stepY[k] * (r0 - y0);
                const int64_t spanX = stepX[k] * (kBlockSize - 1), spanY = stepY[k] * (r1 - r0);
                const int64_t smallest =
                    corner[k] + std::min<int64_t>(spanX, 0) + std::min<int64_t>(spanY, 0);
                const int64_t largest = corner[k] + std::max<int64_t>(spanX, 0) + std::max<int64_t>(spanY, 0);
                outside |= largest < 0;
                const bool inside = smallest >= 0;
                whole &= inside;
                sx[k] = inside ? 0 : stepX[k];
                sy[k] = inside ? 0 : stepY[k];
                corner[k] = inside ? 0 : corner[k];
            }
            if (outside) continue;
            const int offset = bx - t.minX;
            for (int y = r0; y <= r1; ++y) {
                const float rowDepth = t.depthOrigin + t.depthDy * float(y - t.minY);
                float* d = depth + (y - tile.y0) * kTileStride + (bx - tile.x0);
                uint32_t* id = ids + (y - tile.y0) * kTileStride + (bx - tile.x0);
                if (whole) {
                    depthTestRow(kAllCovered, rowDepth, t.depthDx, offset, d, id, triangleId);
                    continue;
                }
                const int64_t dy = y - r0;
                int64_t e0 = corner[0] + sy[0] * dy, e1 = corner[1] + sy[1] * dy, e2 = corner[2] + sy[2] * dy;
                uint32_t covered[kBlockSize];
                for (int i = 0; i < kBlockSize; ++i) {
                    covered[i] = (e0 | e1 | e2) >= 0 ? ~0u : 0u;
                    e0 += sx[0];
                    e1 += sx[1];
                    e2 += sx[2];
                }
                depthTestRow(covered, rowDepth, t.depthDx, offset, d, id, triangleId);
            }
        }
    }
}

}  // namespace

void binChunk(Chunk& chunk, const FrameGeometry& frame, BinningScratch& scratch) {
    // Binning, a counting sort by tile, which keeps the submission order within each bin.
    const size_t tileCount = size_t(frame.tilesX) * size_t(frame.tilesY);
    auto& binned = scratch.binned;
    binned.clear();
    for (size_t i = 0; i < chunk.triangles.size(); ++i) {
        const SetupTriangle& t = chunk.triangles[i];
        const int tx0 = t.minX >> kTileBits, tx1 = t.maxX >> kTileBits;
        const int ty0 = t.minY >> kTileBits, ty1 = t.maxY >> kTileBits;
        if (tx0 == tx1 && ty0 == ty1) {
            binned.emplace_back(uint32_t(ty0 * frame.tilesX + tx0), uint16_t(i));
            continue;
        }
        for (int ty = ty0; ty <= ty1; ++ty) {
            for (int tx = tx0; tx <= tx1; ++tx) {
                const int x0 = std::max<int>(tx * kTileSize, t.minX),
                          x1 = std::min<int>(tx * kTileSize + kTileSize - 1, t.maxX);
                const int y0 = std::max<int>(ty * kTileSize, t.minY),
                          y1 = std::min<int>(ty * kTileSize + kTileSize - 1, t.maxY);
                if (touchesTile(t, x0, y0, x1, y1))
                    binned.emplace_back(uint32_t(ty * frame.tilesX + tx), uint16_t(i));
            }
        }
    }
    chunk.binStart.assign(tileCount + 1, 0);
    for (const auto& entry : binned) ++chunk.binStart[entry.first + 1];
    for (size_t tile = 1; tile <= tileCount; ++tile) chunk.binStart[tile] += chunk.binStart[tile - 1];
    chunk.binItems.resize(binned.size());
    auto& cursor = scratch.cursor;
    cursor.assign(chunk.binStart.begin(), chunk.binStart.end() - 1);
    for (const auto& entry : binned) chunk.binItems[cursor[entry.first]++] = entry.second;
}

bool rasterizeTile(const Chunk* chunks, size_t chunkCount, const FrameGeometry& frame, size_t tile,
                   float* depth, uint32_t* ids) {
    // A tile that no triangle touches keeps the background.
    bool touched = false;
    for (size_t c = 0; c < chunkCount && !touched; ++c) {
        touched = chunks[c].binStart[tile] != chunks[c].binStart[tile + 1];
    }
    if (!touched) return false;
    const TileBounds bounds = tileBounds(frame, tile);
    std::fill(depth, depth + kTileBufferSize, 1.0f);  // the far plane
    std::fill(ids, ids + kTileBufferSize, kNoTriangle);
    // In submission order: chunk after chunk, each bin in the chunk's order.
    for (size_t c = 0; c < chunkCount; ++c) {
        const Chunk& chunk = chunks[c];
        const uint32_t begin = chunk.binStart[tile], end = chunk.binStart[tile + 1];
        for (uint32_t i = begin; i < end; ++i) {
            const uint32_t local = chunk.binItems[i];
            rasterize(chunk.triangles[local], uint32_t(c << kLocalBits) | local, bounds, depth, ids);
        }
    }
    return true;
}

}  // namespace cg::raster::stages
