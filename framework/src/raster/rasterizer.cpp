// The software rasterizer of cg/raster/rasterizer.h. A frame goes through it in parallel
// passes, each spread over a persistent pool of threads:
//
//   draw()    the vertices go to the screen (perspective divide, viewport, snapping to
//             fixed point), in blocks of vertices; then the triangles, in chunks of
//             kChunkSize, are clipped, culled and set up, and each chunk bins its
//             triangles to the screen tiles (64 x 64 pixels) they touch.
//   finish()  visibility: each tile, taken by whichever thread is free, walks its bins in
//             submission order (chunk after chunk, triangle after triangle) and keeps per
//             pixel the depth and the id of the nearest triangle (one thread meanwhile
//             fills the image with the background); then shading: each covered pixel
//             once, from its triangle's barycentrics at the pixel centre.
//
// The chunks are fixed by the triangle order and the tiles by the image size, never by
// the number of threads, and within a tile everything happens in submission order: the
// image is the same, bit for bit, whatever the number of threads.
#include "cg/raster/rasterizer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include "cg/error.h"

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#endif
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace cg::raster {

namespace {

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

// Vertices closer to the eye plane than this (w < kMinW, including w <= 0, which a
// vertex beyond the far plane can have) are clipped away, so that 1/w is finite.
constexpr float kMinW = 1e-30f;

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

// floor(a / 2^kSubpixelBits), also for negative a.
inline int64_t floorToPixel(int64_t a) {
    return a >= 0 ? a / kSubpixels : -((-a + kSubpixels - 1) / kSubpixels);
}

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

// ---------------------------------------------------------------------------------
// The thread pool: made once, with the calling thread as worker 0.

class ThreadPool {
   public:
    explicit ThreadPool(int threads) {
        for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { work(i); });
    }

    ~ThreadPool() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
        }
        wake_.notify_all();
        for (std::thread& t : workers_) t.join();
    }

    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int size() const { return static_cast<int>(workers_.size()) + 1; }

    // Calls job(index, worker) for every index in [0, count), each index once, taken in
    // turn by whichever thread is free (dynamic scheduling); returns when all are done
    // and rethrows the first exception a job threw.
    template <typename Job>
    void run(size_t count, Job& job) {
        if (count == 0) return;
        if (workers_.empty() || count == 1) {
            for (size_t i = 0; i < count; ++i) job(i, 0);
            return;
        }
        {
            std::lock_guard<std::mutex> lock(mutex_);
            job_ = &job;
            call_ = [](void* j, size_t i, int worker) { (*static_cast<Job*>(j))(i, worker); };
            count_ = count;
            next_.store(0, std::memory_order_relaxed);
            busy_.store(workers_.size(), std::memory_order_relaxed);
            error_ = nullptr;
            generation_.fetch_add(1, std::memory_order_release);
        }
        wake_.notify_all();
        execute(0);
        for (int spin = 0; spin < kSpins && busy_.load(std::memory_order_acquire) != 0; ++spin) pause();
        std::unique_lock<std::mutex> lock(mutex_);
        done_.wait(lock, [this] { return busy_.load(std::memory_order_acquire) == 0; });
        if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    }

   private:
    void execute(int worker) {
        try {
            for (size_t i; (i = next_.fetch_add(1, std::memory_order_relaxed)) < count_;)
                call_(job_, i, worker);
        } catch (...) {
            std::lock_guard<std::mutex> lock(mutex_);
            if (!error_) error_ = std::current_exception();
            next_.store(count_, std::memory_order_relaxed);  // the others stop taking work
        }
    }

    // A frame runs several jobs in a row (vertices, triangles, tiles): waiting threads
    // spin a little before they sleep, which would add a wake-up (tens of microseconds)
    // to each.
    static constexpr int kSpins = 2000;

    static void pause() {
#if defined(__SSE2__) || defined(_M_X64)
        _mm_pause();
#else
        std::this_thread::yield();
#endif
    }

    void work(int worker) {
        uint64_t seen = 0;
        for (;;) {
            for (int spin = 0; spin < kSpins && generation_.load(std::memory_order_acquire) == seen; ++spin) {
                pause();
            }
            {
                std::unique_lock<std::mutex> lock(mutex_);
                wake_.wait(lock,
                           [&] { return stop_ || generation_.load(std::memory_order_relaxed) != seen; });
                if (stop_) return;
                seen = generation_.load(std::memory_order_relaxed);
            }
            execute(worker);
            if (busy_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
                std::lock_guard<std::mutex> lock(mutex_);
                done_.notify_one();
            }
        }
    }

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    bool stop_ = false;
    std::atomic<uint64_t> generation_{0};
    std::atomic<size_t> busy_{0};
    void* job_ = nullptr;
    void (*call_)(void*, size_t, int) = nullptr;
    size_t count_ = 0;
    std::atomic<size_t> next_{0};
    std::exception_ptr error_;
};

// ---------------------------------------------------------------------------------
// Triangle setup

// Sets up one triangle on the screen (r0..r2: where its attributes are) and appends it
// to the chunk, unless it is culled or covers no pixel centre.
inline void setupTriangle(Chunk& chunk, const FrameGeometry& frame, bool cullBackFaces,
                          const ScreenVertex& s0, const ScreenVertex& v1, const ScreenVertex& v2, uint32_t r0,
                          uint32_t r1, uint32_t r2, uint32_t triangle) {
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

// The slow path, for a triangle with a vertex behind the near plane (or beyond the guard
// band, or not a number): clipped in clip space, then set up as a fan.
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

// Sets up the triangles [first, first + count) of a draw into the chunk and bins them.
void setupChunk(Chunk& chunk, const FrameGeometry& frame, const DrawState& draw, const glm::uvec3* triangles,
                size_t first, size_t count, BinningScratch& scratch) {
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

// ---------------------------------------------------------------------------------
// Rasterization within a tile

struct TileBounds {
    int x0, y0, x1, y1;  // inclusive, in pixels
};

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

// ---------------------------------------------------------------------------------
// Deferred shading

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

// Recently shaded triangles, by id: a triangle's pixels come in several runs (one per
// row), and each would otherwise set it up again.
constexpr int kShadingCacheSize = 64;

// What each thread reuses from tile to tile and frame to frame.
struct Scratch {
    float depth[kTileBufferSize];  // of the tile being rasterized
    ShadingSetup shading[kShadingCacheSize];
    BinningScratch binning;
};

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

}  // namespace

struct Rasterizer::Impl {
    explicit Impl(int threads) : pool(threads), scratch(size_t(threads)) {}

    ThreadPool pool;
    std::vector<Scratch> scratch;  // one per thread
    Statistics stats;

    bool inFrame = false;
    FrameGeometry frame;
    glm::vec3 background{0.0f};
    std::vector<DrawState> draws;  // the first drawCount are this frame's; the rest keep their buffers
    size_t drawCount = 0;
    std::vector<Chunk> chunks;
    size_t chunkCount = 0;
    // The visible triangle of each pixel (its id: chunk and index), tile by tile, with
    // kTileBufferSize entries a tile; and whether any triangle touched the tile.
    std::vector<uint32_t> visible;
    std::vector<uint8_t> tileTouched;
    Image image;  // the frame's, until finish() hands it out

    void makeImage();
    void transformVertices(DrawState& draw);
    void prepareShading(ShadingSetup& s, uint32_t id) const;
    TileBounds tileBounds(size_t tile) const;
    void rasterizeTile(size_t tile, Scratch& scratch);
    void shadeTile(size_t tile, Scratch& scratch, Image& target, uint64_t& shaded) const;
};

// The image, filled with the background. Its memory is asked for huge pages (where the
// system gives them on request, as Linux does) before it is first touched: a fresh
// 1024 x 1024 image is 3072 page faults of 4 KiB otherwise, which can cost more than
// drawing the frame, and the shading then misses the TLB less.
void Rasterizer::Impl::makeImage() {
    image = Image();
    image.width = frame.width;
    image.height = frame.height;
    const size_t n = size_t(frame.width) * size_t(frame.height);
    image.pixels.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    constexpr uintptr_t kHugePage = uintptr_t(1) << 21;
    const uintptr_t first =
        (reinterpret_cast<uintptr_t>(image.pixels.data()) + kHugePage - 1) & ~(kHugePage - 1);
    const uintptr_t last = reinterpret_cast<uintptr_t>(image.pixels.data() + n) & ~(kHugePage - 1);
    if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);  // a hint only
#endif
    image.pixels.assign(n, background);
}

void Rasterizer::Impl::transformVertices(DrawState& draw) {
    const size_t n = draw.vertices.size();
    draw.screen.resize(n);
    draw.outcodes.resize(n);
    constexpr size_t kBlock = 4096;
    auto job = [&](size_t block, int) {
        const size_t end = std::min(n, (block + 1) * kBlock);
        for (size_t i = block * kBlock; i < end; ++i) {
            const glm::vec4 c = draw.vertices[i].clip;
            draw.outcodes[i] = outcode(c, frame.viewport);
            draw.screen[i] = toScreen(c, frame.viewport);  // used only when no clipping is needed
        }
    };
    pool.run((n + kBlock - 1) / kBlock, job);
}

void Rasterizer::Impl::prepareShading(ShadingSetup& s, uint32_t id) const {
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

TileBounds Rasterizer::Impl::tileBounds(size_t tile) const {
    const int tx = int(tile % size_t(frame.tilesX)), ty = int(tile / size_t(frame.tilesX));
    TileBounds bounds;
    bounds.x0 = tx * kTileSize;
    bounds.y0 = ty * kTileSize;
    bounds.x1 = std::min(bounds.x0 + kTileSize, frame.width) - 1;
    bounds.y1 = std::min(bounds.y0 + kTileSize, frame.height) - 1;
    return bounds;
}

void Rasterizer::Impl::rasterizeTile(size_t tile, Scratch& s) {
    // A tile that no triangle touches keeps the background.
    bool touched = false;
    for (size_t c = 0; c < chunkCount && !touched; ++c) {
        touched = chunks[c].binStart[tile] != chunks[c].binStart[tile + 1];
    }
    tileTouched[tile] = touched;
    if (!touched) return;
    const TileBounds bounds = tileBounds(tile);
    uint32_t* ids = visible.data() + tile * kTileBufferSize;
    std::fill(s.depth, s.depth + kTileBufferSize, 1.0f);  // the far plane
    std::fill(ids, ids + kTileBufferSize, kNoTriangle);
    // In submission order: chunk after chunk, each bin in the chunk's order.
    for (size_t c = 0; c < chunkCount; ++c) {
        const Chunk& chunk = chunks[c];
        const uint32_t begin = chunk.binStart[tile], end = chunk.binStart[tile + 1];
        for (uint32_t i = begin; i < end; ++i) {
            const uint32_t local = chunk.binItems[i];
            rasterize(chunk.triangles[local], uint32_t(c << kLocalBits) | local, bounds, s.depth, ids);
        }
    }
}

void Rasterizer::Impl::shadeTile(size_t tile, Scratch& s, Image& target, uint64_t& shaded) const {
    if (!tileTouched[tile]) return;
    const TileBounds bounds = tileBounds(tile);
    const uint32_t* ids = visible.data() + tile * kTileBufferSize;
    // Once per covered pixel, in runs of pixels of the same triangle.
    for (ShadingSetup& cached : s.shading) cached.id = kNoTriangle;  // ids name this frame's triangles only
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
            ShadingSetup& setup = s.shading[(id ^ (id >> 7)) % kShadingCacheSize];
            if (setup.id != id) prepareShading(setup, id);
            setup.shade(setup, x, end, y, out);
            count += uint64_t(end - x);
            x = end;
        }
    }
    shaded += count;
}

// ---------------------------------------------------------------------------------

Rasterizer::Rasterizer(int threads) {
    if (threads < 0) {
        throw Error("cg::raster::Rasterizer: " + std::to_string(threads) +
                    " threads; pass a positive number, or 0 for one per hardware thread");
    }
    if (threads == 0) threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    impl_ = std::make_unique<Impl>(threads);
}

Rasterizer::~Rasterizer() = default;

void Rasterizer::begin(int width, int height, glm::vec3 background) {
    if (width < 1 || height < 1 || width > kMaxImageSize || height > kMaxImageSize) {
        throw Error("cg::raster::Rasterizer::begin: image size " + std::to_string(width) + "x" +
                    std::to_string(height) + "; width and height must be from 1 to " +
                    std::to_string(kMaxImageSize));
    }
    Impl& r = *impl_;
    FrameGeometry& f = r.frame;
    f.width = width;
    f.height = height;
    f.tilesX = (width + kTileSize - 1) / kTileSize;
    f.tilesY = (height + kTileSize - 1) / kTileSize;
    f.viewport.halfWidth = 0.5f * float(width);
    f.viewport.halfHeight = 0.5f * float(height);
    f.viewport.guardX = kGuardBandPixels / float(width);
    f.viewport.guardY = kGuardBandPixels / float(height);
    r.background = background;
    for (size_t i = 0; i < r.drawCount; ++i) r.draws[i].vertices = {};  // a frame begun again
    r.drawCount = 0;
    r.chunkCount = 0;
    r.stats = Statistics{};
    r.inFrame = true;
}

void Rasterizer::draw(std::vector<Vertex> vertices, const std::vector<glm::uvec3>& triangles,
                      const DrawOptions& options, FragmentFunction fragment, const void* user) {
    Impl& r = *impl_;
    if (!r.inFrame) throw Error("cg::raster::Rasterizer::draw: no frame begun; call begin() first");
    if (options.attributeCount < 0 || options.attributeCount > kMaxAttributes) {
        throw Error("cg::raster::Rasterizer::draw: attributeCount is " +
                    std::to_string(options.attributeCount) + "; it must be from 0 to " +
                    std::to_string(kMaxAttributes));
    }
    if (!fragment) throw Error("cg::raster::Rasterizer::draw: no fragment function; pass one");
    if (vertices.size() >= kClippedVertex) {
        throw Error("cg::raster::Rasterizer::draw: " + std::to_string(vertices.size()) +
                    " vertices; at most 2^31 - 1 fit a draw");
    }
    const size_t chunkCount = (triangles.size() + kChunkSize - 1) / kChunkSize;
    if (r.chunkCount + chunkCount > kMaxChunks) {
        throw Error("cg::raster::Rasterizer::draw: more than " +
                    std::to_string(size_t(kMaxChunks) * kChunkSize) +
                    " triangles in one frame; split the frame");
    }
    r.stats.trianglesIn += triangles.size();
    if (triangles.empty()) return;

    if (r.draws.size() == r.drawCount) r.draws.emplace_back();
    DrawState& d = r.draws[r.drawCount];
    d.vertices = std::move(vertices);
    d.options = options;
    d.fragment = fragment;
    d.user = user;
    r.transformVertices(d);

    const size_t firstChunk = r.chunkCount;
    if (r.chunks.size() < firstChunk + chunkCount) r.chunks.resize(firstChunk + chunkCount);
    auto job = [&](size_t i, int worker) {
        Chunk& chunk = r.chunks[firstChunk + i];
        chunk.draw = static_cast<uint32_t>(r.drawCount);
        const size_t first = i * kChunkSize;
        setupChunk(chunk, r.frame, d, triangles.data(), first,
                   std::min<size_t>(kChunkSize, triangles.size() - first), r.scratch[size_t(worker)].binning);
    };
    r.pool.run(chunkCount, job);

    for (size_t i = 0; i < chunkCount; ++i) {
        const Chunk& chunk = r.chunks[firstChunk + i];
        if (chunk.badTriangle >= 0) {
            const glm::uvec3 bad = triangles[size_t(chunk.badTriangle)];
            const std::string message = "cg::raster::Rasterizer::draw: triangle " +
                                        std::to_string(chunk.badTriangle) + " (" + std::to_string(bad.x) +
                                        ", " + std::to_string(bad.y) + ", " + std::to_string(bad.z) +
                                        ") refers to a vertex beyond the " +
                                        std::to_string(d.vertices.size()) + " given; the draw is left out";
            r.stats.trianglesIn -= triangles.size();
            d.vertices = {};
            throw Error(message);
        }
    }
    for (size_t i = 0; i < chunkCount; ++i) {
        const Chunk& chunk = r.chunks[firstChunk + i];
        r.stats.trianglesCulled += chunk.culled;
        r.stats.trianglesClipped += chunk.clipped;
    }
    r.chunkCount += chunkCount;
    ++r.drawCount;
}

Image Rasterizer::finish() {
    Impl& r = *impl_;
    if (!r.inFrame) throw Error("cg::raster::Rasterizer::finish: no frame begun; call begin() first");
    r.inFrame = false;
    struct ReleaseDraws {  // the draws' vertices go back, however finish() ends
        Impl& r;
        ~ReleaseDraws() {
            for (size_t i = 0; i < r.drawCount; ++i) r.draws[i].vertices = {};
            r.drawCount = 0;
            r.chunkCount = 0;
        }
    } release{r};

    // Two passes over the tiles. Visibility: job 0 fills the image with the background
    // (one thread's work: the image's pixels are made in one go), the others rasterize
    // tiles meanwhile. Then shading, once the image is there.
    const size_t tileCount = size_t(r.frame.tilesX) * size_t(r.frame.tilesY);
    if (r.visible.size() < tileCount * kTileBufferSize) r.visible.resize(tileCount * kTileBufferSize);
    r.tileTouched.resize(tileCount);
    auto visibility = [&](size_t i, int worker) {
        if (i == 0) {
            r.makeImage();
        } else {
            r.rasterizeTile(i - 1, r.scratch[size_t(worker)]);
        }
    };
    r.pool.run(tileCount + 1, visibility);
    Image image = std::move(r.image);
    std::vector<uint64_t> shaded(r.scratch.size() * 8, 0);  // a cache line apart per thread
    auto shading = [&](size_t tile, int worker) {
        r.shadeTile(tile, r.scratch[size_t(worker)], image, shaded[size_t(worker) * 8]);
    };
    r.pool.run(tileCount, shading);
    for (size_t i = 0; i < r.scratch.size(); ++i) r.stats.fragmentsShaded += shaded[i * 8];
    return image;
}

const Statistics& Rasterizer::statistics() const {
    return impl_->stats;
}

int Rasterizer::threads() const {
    return impl_->pool.size();
}

}  // namespace cg::raster
