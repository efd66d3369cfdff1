// The software rasterizer of cg/raster/rasterizer.h: the Rasterizer class, which runs
// the stages of stages.h (clip.cpp, setup.cpp, tiles.cpp, shade.cpp) over a frame in
// parallel passes, each spread over a thread pool (cg/parallel.h):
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
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cg/error.h"
#include "cg/parallel.h"
#include "stages.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace cg::raster {

using namespace stages;

namespace {

// What each thread reuses from tile to tile and frame to frame.
struct Scratch {
    float depth[kTileBufferSize];  // of the tile being rasterized
    ShadingSetup shading[kShadingCacheSize];
    BinningScratch binning;
};

}  // namespace

struct Rasterizer::Impl {
    // threads = 0: the process's shared pool (one thread per hardware thread), which
    // parallelFor also uses, so that the pipeline's vertex stage and the rasterizer take
    // turns on the same threads; else a pool of the rasterizer's own.
    explicit Impl(int threads)
        : ownPool(threads == 0 ? nullptr : std::make_unique<ThreadPool>(threads)),
          pool(ownPool ? *ownPool : ThreadPool::shared()),
          scratch(size_t(pool.size())) {}

    std::unique_ptr<ThreadPool> ownPool;
    ThreadPool& pool;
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
    pool.run((n + kBlock - 1) / kBlock, [&](size_t block, int) {
        projectVertices(draw, frame.viewport, block * kBlock, std::min(n, (block + 1) * kBlock));
    });
}

// ---------------------------------------------------------------------------------

Rasterizer::Rasterizer(int threads) {
    if (threads < 0) {
        throw Error("cg::raster::Rasterizer: " + std::to_string(threads) +
                    " threads; pass a positive number, or 0 for one per hardware thread");
    }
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
    r.pool.run(chunkCount, [&](size_t i, int worker) {
        Chunk& chunk = r.chunks[firstChunk + i];
        chunk.draw = static_cast<uint32_t>(r.drawCount);
        const size_t first = i * kChunkSize;
        setupChunk(chunk, r.frame, d, triangles.data(), first,
                   std::min<size_t>(kChunkSize, triangles.size() - first));
        if (chunk.badTriangle < 0) binChunk(chunk, r.frame, r.scratch[size_t(worker)].binning);
    });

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
    r.pool.run(tileCount + 1, [&](size_t i, int worker) {
        if (i == 0) {
            r.makeImage();
            return;
        }
        const size_t tile = i - 1;
        r.tileTouched[tile] =
            rasterizeTile(r.chunks.data(), r.chunkCount, r.frame, tile, r.scratch[size_t(worker)].depth,
                          r.visible.data() + tile * kTileBufferSize);
    });
    Image image = std::move(r.image);
    std::vector<uint64_t> shaded(r.scratch.size() * 8, 0);  // a cache line apart per thread
    r.pool.run(tileCount, [&](size_t tile, int worker) {
        if (!r.tileTouched[tile]) return;
        shaded[size_t(worker) * 8] +=
            shadeTile(r.chunks.data(), r.draws.data(), r.frame, tile,
                      r.visible.data() + tile * kTileBufferSize, r.scratch[size_t(worker)].shading, image);
    });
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
