// The explicit microsurface of the virtual gonioreflectometer (cg/measure.h): a periodic
// Gaussian height field, triangulated, and an exact ray cast against it.
#include "cg/measure.h"

#include "cg/error.h"
#include "random.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cg::measure {

namespace {

int wrap(long long i, int n) {
    const long long r = i % n;
    return static_cast<int>(r < 0 ? r + n : r);
}

// One pass of a periodic 1-D Gaussian blur along x (stride 1) or y (stride n) of an n × n grid.
void blur(std::vector<double>& grid, int n, double sigma, bool alongX) {
    const int radius = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
    std::vector<double> kernel(2 * radius + 1);
    double sum = 0.0;
    for (int r = -radius; r <= radius; ++r) sum += kernel[r + radius] = std::exp(-0.5 * r * r / (sigma * sigma));
    for (double& w : kernel) w /= sum;
    std::vector<double> line(n), out(n);
    for (int a = 0; a < n; ++a) {
        for (int b = 0; b < n; ++b) line[b] = alongX ? grid[a * n + b] : grid[b * n + a];
        for (int b = 0; b < n; ++b) {
            double s = 0.0;
            for (int r = -radius; r <= radius; ++r) s += kernel[r + radius] * line[wrap(b + r, n)];
            out[b] = s;
        }
        for (int b = 0; b < n; ++b) (alongX ? grid[a * n + b] : grid[b * n + a]) = out[b];
    }
}

}  // namespace

HeightField::HeightField(int size, double roughness, double correlationCells, std::uint64_t seed) : size_(size) {
    if (size < 8 || size > 4096) throw Error("height field: the size must be 8 to 4096 cells, not " + std::to_string(size));
    if (!(roughness > 0.0) || roughness > 4.0) {
        throw Error("height field: the RMS slope m must be in (0, 4], not " + std::to_string(roughness));
    }
    if (!(correlationCells >= 0.5) || correlationCells > size / 8.0) {
        throw Error("height field: the correlation length must be 0.5 to size/8 cells, not " +
                    std::to_string(correlationCells));
    }
    // White Gaussian noise, blurred: a smooth Gaussian random surface, periodic because the
    // blur wraps around.
    Rng rng(mixSeed(seed, 0x68656967687473ull));  // "heights"
    heights_.resize(static_cast<std::size_t>(size) * size);
    for (double& h : heights_) h = rng.gaussian();
    blur(heights_, size, correlationCells, true);
    blur(heights_, size, correlationCells, false);

    // Scale to the RMS slope of the triangles that are traced (not of the smooth field
    // they sample), so the surface the rays see has exactly m.
    std::vector<double> sx, sy;
    triangleSlopes(sx, sy);
    double meanSquare = 0.0, mean = 0.0;
    for (std::size_t t = 0; t < sx.size(); ++t) meanSquare += sx[t] * sx[t] + sy[t] * sy[t];
    meanSquare /= static_cast<double>(sx.size());
    for (double h : heights_) mean += h;
    mean /= static_cast<double>(heights_.size());
    const double scale = roughness / std::sqrt(meanSquare);
    for (double& h : heights_) h = (h - mean) * scale;

    maxHeight_ = *std::max_element(heights_.begin(), heights_.end());
    cellMax_.resize(heights_.size());
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            cellMax_[y * size + x] =
                std::max({height(x, y), height(x + 1, y), height(x, y + 1), height(x + 1, y + 1)});
        }
    }
}

double HeightField::height(int x, int y) const { return heights_[wrap(y, size_) * size_ + wrap(x, size_)]; }

// Cell (x, y) has triangle 0 = (0,0)(1,0)(1,1) (below the diagonal, u >= v) and
// triangle 1 = (0,0)(1,1)(0,1) (u <= v); each is the plane z = h00 + sx u + sy v.
void HeightField::triangleSlopes(std::vector<double>& sx, std::vector<double>& sy) const {
    sx.clear();
    sy.clear();
    sx.reserve(2 * heights_.size());
    sy.reserve(2 * heights_.size());
    for (int y = 0; y < size_; ++y) {
        for (int x = 0; x < size_; ++x) {
            const double h00 = height(x, y), h10 = height(x + 1, y), h01 = height(x, y + 1), h11 = height(x + 1, y + 1);
            sx.push_back(h10 - h00), sy.push_back(h11 - h10);
            sx.push_back(h11 - h01), sy.push_back(h01 - h00);
        }
    }
}

HeightField::Hit HeightField::intersect(glm::dvec3 o, glm::dvec3 d, long long skip) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    constexpr double eps = 1e-9;
    const double n = size_;
    o.x -= std::floor(o.x / n) * n;
    o.y -= std::floor(o.y / n) * n;
    long long cx = std::min(static_cast<long long>(o.x), static_cast<long long>(size_ - 1));
    long long cy = std::min(static_cast<long long>(o.y), static_cast<long long>(size_ - 1));
    // 2-D DDA (Amanatides and Woo) over the cells the ray's shadow crosses, nearest first,
    // so the first hit found is the first along the ray.
    const int stepX = d.x > 0.0 ? 1 : (d.x < 0.0 ? -1 : 0), stepY = d.y > 0.0 ? 1 : (d.y < 0.0 ? -1 : 0);
    double tMaxX = stepX > 0 ? (cx + 1 - o.x) / d.x : stepX < 0 ? (cx - o.x) / d.x : inf;
    double tMaxY = stepY > 0 ? (cy + 1 - o.y) / d.y : stepY < 0 ? (cy - o.y) / d.y : inf;
    const double tDeltaX = stepX != 0 ? 1.0 / std::abs(d.x) : inf, tDeltaY = stepY != 0 ? 1.0 / std::abs(d.y) : inf;
    double t0 = 0.0;
    // A ray that has not left after crossing this many cells is nearly horizontal and
    // lost (MeasureResult::stuckLoss says how much energy that was).
    const long long limit = 1024LL * size_;
    for (long long steps = 0; steps < limit; ++steps) {
        const double t1 = std::min(tMaxX, tMaxY);
        const double z0 = o.z + t0 * d.z;
        if (d.z >= 0.0 && z0 > maxHeight_) return {};
        const double z1 = t1 == inf ? (d.z > 0.0 ? inf : (d.z < 0.0 ? -inf : z0)) : o.z + t1 * d.z;
        const int wx = wrap(cx, size_), wy = wrap(cy, size_);
        if (std::min(z0, z1) <= cellMax_[wy * size_ + wx]) {
            const double h00 = heights_[wy * size_ + wx], h10 = height(wx + 1, wy), h01 = height(wx, wy + 1),
                         h11 = height(wx + 1, wy + 1);
            const double lx = o.x - static_cast<double>(cx), ly = o.y - static_cast<double>(cy);
            Hit best;
            best.t = inf;
            for (int tri = 0; tri < 2; ++tri) {
                const long long id = 2LL * (wy * size_ + wx) + tri;
                if (id == skip) continue;
                const double b = tri == 0 ? h10 - h00 : h11 - h01, c = tri == 0 ? h11 - h10 : h01 - h00;
                const double denom = d.z - b * d.x - c * d.y;  // d · (−b, −c, 1): < 0 from above
                if (!(denom < 0.0)) continue;
                const double t = (h00 + b * lx + c * ly - o.z) / denom;
                if (!(t > 1e-10) || t < t0 - eps || t > t1 + eps || t >= best.t) continue;
                const double u = lx + t * d.x, v = ly + t * d.y;
                if (u < -eps || u > 1.0 + eps || v < -eps || v > 1.0 + eps) continue;
                if (tri == 0 ? v > u + eps : u > v + eps) continue;
                best.found = true;
                best.t = t;
                best.facet = id;
                best.normal = glm::dvec3(-b, -c, 1.0) / std::sqrt(b * b + c * c + 1.0);
            }
            if (best.found) {
                best.point = o + best.t * d;
                best.point.x -= std::floor(best.point.x / n) * n;
                best.point.y -= std::floor(best.point.y / n) * n;
                return best;
            }
        }
        if (d.z > 0.0 && z1 > maxHeight_) return {};
        if (t1 == inf) break;  // a vertical ray that missed its cell's facets: nothing below it
        if (tMaxX < tMaxY) {
            cx += stepX;
            t0 = tMaxX;
            tMaxX += tDeltaX;
        } else {
            cy += stepY;
            t0 = tMaxY;
            tMaxY += tDeltaY;
        }
    }
    Hit stuck;
    stuck.stuck = true;
    return stuck;
}

}  // namespace cg::measure
