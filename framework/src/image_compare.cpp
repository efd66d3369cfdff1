// LDR-FLIP as defined in Andersson, Nilsson, Akenine-Möller, Oskarsson, Åström and
// Fairchild, "FLIP: A Difference Evaluator for Alternating Images", Proc. ACM Comput.
// Graph. Interact. Tech. 3(2), 2020 (HPG 2020), with the constants of the authors'
// reference implementation (github.com/NVlabs/flip). Two pipelines run on both images:
//   colour:  linear RGB -> YCxCz -> CSF filtering -> clamp to the RGB cube -> CIELAB
//            -> Hunt adjustment -> HyAB distance -> remapped colour difference dEc
//   feature: luminance -> edge and point detectors -> feature difference dEf
// and per pixel FLIP = dEc^(1 - dEf).
#include "cg/image_compare.h"

#include "cg/error.h"
#include "cg/math.h"

#include <glm/common.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace cg {

namespace {


// --- Constants, as published -----------------------------------------------------

// Colour pipeline: HyAB^qc is remapped so that pc * cmax lands at pt.
constexpr float kQc = 0.7f;
constexpr float kPc = 0.4f;
constexpr float kPt = 0.95f;
// Feature pipeline: the exponent of the feature difference.
constexpr float kQf = 0.5f;
// Peak-to-trough width of the human edge detector in degrees of visual angle; the
// detectors' Gaussian has a standard deviation of half of it.
constexpr double kEdgeWidthDegrees = 0.082;

// Contrast sensitivity functions as sums of Gaussians in the spatial domain,
// a1 sqrt(pi/b1) exp(-pi^2 r^2 / b1) + a2 sqrt(pi/b2) exp(-pi^2 r^2 / b2), r in degrees
// of visual angle: the paper's spatial filtering. The achromatic and red-green CSFs are
// single Gaussians (a2 = 0).
struct Csf {
    double a1, b1, a2, b2;
};
constexpr Csf kCsfAchromatic{1.0, 0.0047, 0.0, 1e-5};
constexpr Csf kCsfRedGreen{1.0, 0.0053, 0.0, 1e-5};
constexpr Csf kCsfBlueYellow{34.1, 0.04, 13.5, 0.025};
// All three filters share one radius, three standard deviations of the widest
// Gaussian: b = 0.04 has sigma = sqrt(b / (2 pi^2)) degrees.
constexpr double kCsfWidestB = 0.04;

// --- Colour spaces ---------------------------------------------------------------

// Linear sRGB (D65) to CIE XYZ and back, as in the reference implementation (its
// source: image-engineering.de, "How to convert between sRGB and CIE XYZ").
// glm matrices are column-major: each glm::vec3 below is a column.
const glm::mat3 kRgbToXyz(glm::vec3(10135552.0f / 24577794.0f, 2613072.0f / 12288897.0f, 1425312.0f / 73733382.0f),
                          glm::vec3(8788810.0f / 24577794.0f, 8788810.0f / 12288897.0f, 8788810.0f / 73733382.0f),
                          glm::vec3(4435075.0f / 24577794.0f, 887015.0f / 12288897.0f, 70074185.0f / 73733382.0f));
const glm::mat3 kXyzToRgb(glm::vec3(3.241003275f, -0.969224334f, 0.055639423f),
                          glm::vec3(-1.537398934f, 1.875930071f, -0.204011202f),
                          glm::vec3(-0.498615861f, 0.041554224f, 1.057148933f));
// The reference white is linear RGB (1, 1, 1), i.e. D65 with Y = 1.
const glm::vec3 kWhite = kRgbToXyz * glm::vec3(1.0f);
const glm::vec3 kInverseWhite = 1.0f / kWhite;

// YCxCz, the opponent space the paper filters in: CIELAB with the cube root left out,
// so that it is linear in XYZ and a filter may act on it.
glm::vec3 xyzToYcxcz(glm::vec3 xyz) {
    const glm::vec3 n = xyz * kInverseWhite;
    return {116.0f * n.y - 16.0f, 500.0f * (n.x - n.y), 200.0f * (n.y - n.z)};
}

glm::vec3 ycxczToXyz(glm::vec3 ycxcz) {
    const float y = (ycxcz.x + 16.0f) / 116.0f;
    return glm::vec3(y + ycxcz.y / 500.0f, y, y - ycxcz.z / 200.0f) * kWhite;
}

// Cube root of t > 0: a first guess that divides the float's exponent by three, done
// on its bits (the trick of fdlibm's cbrt, after W. Kahan), then two Halley steps
// y <- y (y^3 + 2t) / (2y^3 + t) in double, each tripling the correct digits. Correctly
// rounded on CIELAB's inputs and five times faster than std::cbrt, which took a quarter
// of the comparison's time.
float cubeRoot(float t) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &t, sizeof bits);
    bits = bits / 3u + 709921077u;
    float guess = 0.0f;
    std::memcpy(&guess, &bits, sizeof guess);
    double y = guess;
    const double x = t;
    for (int step = 0; step < 2; ++step) {
        const double y3 = y * y * y;
        y *= (y3 + 2.0 * x) / (2.0 * y3 + x);
    }
    return static_cast<float>(y);
}

// CIELAB (CIE 15:2004): f(t) = t^(1/3) above (6/29)^3, a line below.
float labF(float t) {
    constexpr float delta = 6.0f / 29.0f;
    constexpr float deltaCube = delta * delta * delta;
    return t > deltaCube ? cubeRoot(t) : t / (3.0f * delta * delta) + 4.0f / 29.0f;
}

glm::vec3 xyzToLab(glm::vec3 xyz) {
    const glm::vec3 n = xyz * kInverseWhite;
    const float fx = labF(n.x), fy = labF(n.y), fz = labF(n.z);
    return {116.0f * fy - 16.0f, 500.0f * (fx - fy), 200.0f * (fy - fz)};
}

// Hunt effect: colourfulness grows with luminance, so a* and b* are scaled by L*/100.
glm::vec3 huntAdjust(glm::vec3 lab) {
    const float s = 0.01f * lab.x;
    return {lab.x, s * lab.y, s * lab.z};
}

glm::vec3 linearRgbToHuntLab(glm::vec3 rgb) { return huntAdjust(xyzToLab(kRgbToXyz * rgb)); }

// HyAB (Abasi, Amani Tehran and Fairchild 2020): city-block in L*, Euclidean in a*b*.
float hyab(glm::vec3 p, glm::vec3 q) {
    const float da = p.y - q.y, db = p.z - q.z;
    return std::abs(p.x - q.x) + std::sqrt(da * da + db * db);
}

// The largest colour difference in the RGB cube after Hunt adjustment, the one between
// pure green and pure blue, raised to qc: the scale of the remapping.
float colourDifferenceMax() {
    static const float cmax = std::pow(
        hyab(linearRgbToHuntLab(glm::vec3(0.0f, 1.0f, 0.0f)), linearRgbToHuntLab(glm::vec3(0.0f, 0.0f, 1.0f))), kQc);
    return cmax;
}

// Piecewise-linear remapping of HyAB^qc to [0, 1]: [0, pc cmax] onto [0, pt] and
// [pc cmax, cmax] onto [pt, 1], so that small differences get most of the range.
float remapColourDifference(float powered, float cmax) {
    const float knee = kPc * cmax;
    if (powered < knee) return (kPt / knee) * powered;
    // Green against blue is the largest difference in the cube, so this stays <= 1 up
    // to float rounding, which the min() absorbs.
    return std::min(1.0f, kPt + (powered - knee) / (cmax - knee) * (1.0f - kPt));
}

// --- Kernels ---------------------------------------------------------------------

// A 1D kernel of 2 * radius + 1 taps, applied as a correlation (every kernel here is
// symmetric, or only its response's magnitude is used).
struct Kernel {
    int radius = 0;
    std::vector<float> taps;
};

// One Gaussian term of a CSF, exp(-pi^2 (x / ppd)^2 / b) at pixel offsets x, normalised
// to sum 1; `sum` returns the sum before normalisation.
Kernel csfGaussian(double b, int radius, double ppd, double* sum) {
    Kernel k{radius, std::vector<float>(static_cast<size_t>(2 * radius + 1))};
    std::vector<double> g(k.taps.size());
    double s = 0.0;
    for (int i = -radius; i <= radius; ++i) {
        const double x = i / ppd;  // degrees of visual angle
        g[static_cast<size_t>(i + radius)] = std::exp(-kPi * kPi * x * x / b);
        s += g[static_cast<size_t>(i + radius)];
    }
    for (size_t i = 0; i < g.size(); ++i) k.taps[i] = static_cast<float>(g[i] / s);
    if (sum) *sum = s;
    return k;
}

// The paper's 2D CSF kernel is sampled on a square grid of radius r and normalised to
// sum 1. A Gaussian on a square grid is the product of two 1D ones, so each term
// separates, and a two-term CSF is the weighted sum of two separable filters: term j
// weighted by its share a_j sqrt(pi / b_j) S_j^2 of the 2D kernel's sum (S_j being the
// 1D sum). That is the 2D filter's result exactly, for 4r + 2 taps instead of (2r + 1)^2.
// The achromatic and red-green CSFs have a2 = 0 (b2 there only guards a division by
// zero), so only their first term is kept.
struct CsfFilter {
    Kernel first, second;
    float firstWeight = 1.0f, secondWeight = 0.0f;
};

CsfFilter csfFilter(const Csf& csf, int radius, double ppd) {
    CsfFilter f;
    double s1 = 0.0, s2 = 0.0;
    f.first = csfGaussian(csf.b1, radius, ppd, &s1);
    f.second = csfGaussian(csf.b2, radius, ppd, &s2);
    const double w1 = csf.a1 * std::sqrt(kPi / csf.b1) * s1 * s1;
    const double w2 = csf.a2 * std::sqrt(kPi / csf.b2) * s2 * s2;
    f.firstWeight = static_cast<float>(w1 / (w1 + w2));
    f.secondWeight = static_cast<float>(w2 / (w1 + w2));
    return f;
}

// Feature detectors, from the paper: the first (edges) and second (points) derivative of
// a Gaussian with sd = 0.5 * 0.082 * ppd pixels and radius ceil(3 sd), positive weights
// normalised to sum 1 and negative ones to -1. The 2D kernel is derivative(x) *
// gaussian(y); normalising its positive and negative parts is normalising the
// derivative's parts and the Gaussian (to sum 1) separately, so it separates exactly.
struct FeatureKernels {
    Kernel gaussian, edge, point;
};

FeatureKernels featureKernels(double ppd) {
    const double sd = 0.5 * kEdgeWidthDegrees * ppd;
    const int radius = static_cast<int>(std::ceil(3.0 * sd));
    const size_t n = static_cast<size_t>(2 * radius + 1);
    std::vector<double> g(n), edge(n), point(n);
    for (int i = -radius; i <= radius; ++i) {
        const double x = i;
        const size_t j = static_cast<size_t>(i + radius);
        g[j] = std::exp(-x * x / (2.0 * sd * sd));
        edge[j] = -x * g[j];
        point[j] = (x * x / (sd * sd) - 1.0) * g[j];
    }
    auto normalised = [&](const std::vector<double>& d) {
        double positive = 0.0, negative = 0.0;
        for (double v : d) (v > 0.0 ? positive : negative) += v;
        Kernel k{radius, std::vector<float>(n)};
        for (size_t j = 0; j < n; ++j) k.taps[j] = static_cast<float>(d[j] > 0.0 ? d[j] / positive : d[j] / -negative);
        return k;
    };
    return {normalised(g), normalised(edge), normalised(point)};
}

struct Filters {
    CsfFilter achromatic, redGreen, blueYellow;
    FeatureKernels features;
};

// --- Separable filtering, streamed ------------------------------------------------

// out[x] = sum_i taps[i] * rows[i][x]. Eight outputs at a time stay in registers and
// compile to SIMD at -O2; the horizontal and the vertical passes both come down to this.
void sumTaps(const float* const* rows, const float* taps, int count, int n, float* out) {
    constexpr int kBlock = 8;
    int x = 0;
    for (; x + kBlock <= n; x += kBlock) {
        float acc[kBlock] = {};
        for (int i = 0; i < count; ++i) {
            const float t = taps[i];
            const float* r = rows[i] + x;
            for (int j = 0; j < kBlock; ++j) acc[j] += t * r[j];
        }
        for (int j = 0; j < kBlock; ++j) out[x + j] = acc[j];
    }
    for (; x < n; ++x) {
        float acc = 0.0f;
        for (int i = 0; i < count; ++i) acc += taps[i] * rows[i][x];
        out[x] = acc;
    }
}

// The channels each image row is converted to: YCxCz for the colour pipeline, and the
// feature pipeline's normalised achromatic channel (Y + 16) / 116, i.e. luminance.
enum Channel { kY, kCx, kCz, kLuminance, kChannelCount };

// The separable filters: each is a horizontal pass over a channel and a vertical pass
// over the result. Filters with the same horizontal pass share it.
enum Filtered { kFilteredY, kFilteredCx, kFilteredCz1, kFilteredCz2, kEdgeX, kEdgeY, kPointX, kPointY, kFilteredCount };

// Runs all filters over one image, handing out one output row after the other:
// nextRow() returns kFilteredCount rows of `width` values for rows 0, 1, 2, ... in turn.
// Streamed: each source row is converted and filtered horizontally once, into a ring of
// 2R + 1 rows per horizontal pass from which the vertical passes read. Two streams (test
// and reference) thus hold a few hundred kilobytes, where whole-image intermediate
// planes would take dozens of megabytes and run at memory speed. Borders clamp to the
// edge, horizontally and vertically.
class FilterStream {
public:
    FilterStream(const Image& image, const Filters& f)
        : image_(image),
          horizontal_{{{kY, &f.achromatic.first},
                       {kCx, &f.redGreen.first},
                       {kCz, &f.blueYellow.first},
                       {kCz, &f.blueYellow.second},
                       {kLuminance, &f.features.edge},
                       {kLuminance, &f.features.point},
                       {kLuminance, &f.features.gaussian}}},
          // In the order of enum Filtered: which horizontal pass, then which kernel.
          vertical_{{{0, &f.achromatic.first},
                     {1, &f.redGreen.first},
                     {2, &f.blueYellow.first},
                     {3, &f.blueYellow.second},
                     {4, &f.features.gaussian},  // edge x: derivative across, Gaussian down
                     {6, &f.features.edge},      // edge y: Gaussian across, derivative down
                     {5, &f.features.gaussian},  // point x
                     {6, &f.features.point}}} {  // point y
        for (const Horizontal& p : horizontal_) pad_ = std::max(pad_, p.kernel->radius);
        for (const Vertical& v : vertical_) reach_ = std::max(reach_, v.kernel->radius);
        slots_ = 2 * reach_ + 1;
        stride_ = static_cast<size_t>(image.width);
        paddedWidth_ = static_cast<size_t>(image.width + 2 * pad_);
        source_.resize(kChannelCount * paddedWidth_);
        ring_.resize(kHorizontalCount * static_cast<size_t>(slots_) * stride_);
        out_.resize(kFilteredCount * stride_);
        taps_.resize(static_cast<size_t>(std::max(2 * pad_ + 1, slots_)));
        for (size_t k = 0; k < kFilteredCount; ++k) outRows_[k] = out_.data() + k * stride_;
    }

    const float* const* nextRow() {
        const int w = image_.width, h = image_.height, y = y_++;
        for (; next_ <= std::min(y + reach_, h - 1); ++next_) filterSourceRow(next_);
        for (size_t v = 0; v < kFilteredCount; ++v) {
            const Kernel& k = *vertical_[v].kernel;
            for (int i = 0; i <= 2 * k.radius; ++i)
                taps_[static_cast<size_t>(i)] = slot(vertical_[v].horizontal, std::clamp(y - k.radius + i, 0, h - 1));
            sumTaps(taps_.data(), k.taps.data(), 2 * k.radius + 1, w, outRows_[v]);
        }
        return outRows_.data();
    }

private:
    struct Horizontal {
        Channel channel;
        const Kernel* kernel;
    };
    struct Vertical {
        int horizontal;  // index into horizontal_
        const Kernel* kernel;
    };
    static constexpr size_t kHorizontalCount = 7;

    float* slot(int pass, int row) {
        return ring_.data() +
               (static_cast<size_t>(pass) * static_cast<size_t>(slots_) + static_cast<size_t>(row % slots_)) * stride_;
    }

    void filterSourceRow(int row) {
        const int w = image_.width;
        const glm::vec3* pixels = image_.pixels.data() + static_cast<size_t>(row) * stride_;
        for (int x = -pad_; x < w + pad_; ++x) {
            // The paper's input is an sRGB image in [0, 1]; ours is linear, so it is
            // clamped to [0, 1] (NaN to 0), as writing it to an 8-bit PNG would.
            glm::vec3 rgb = pixels[std::clamp(x, 0, w - 1)];
            for (int c = 0; c < 3; ++c) rgb[c] = rgb[c] > 0.0f ? std::min(rgb[c], 1.0f) : 0.0f;
            const glm::vec3 ycxcz = xyzToYcxcz(kRgbToXyz * rgb);
            const size_t i = static_cast<size_t>(x + pad_);
            source_[kY * paddedWidth_ + i] = ycxcz.x;
            source_[kCx * paddedWidth_ + i] = ycxcz.y;
            source_[kCz * paddedWidth_ + i] = ycxcz.z;
            source_[kLuminance * paddedWidth_ + i] = (ycxcz.x + 16.0f) / 116.0f;
        }
        for (size_t p = 0; p < kHorizontalCount; ++p) {
            const Kernel& k = *horizontal_[p].kernel;
            const float* channel = source_.data() + static_cast<size_t>(horizontal_[p].channel) * paddedWidth_;
            for (int i = 0; i <= 2 * k.radius; ++i) taps_[static_cast<size_t>(i)] = channel + (pad_ - k.radius + i);
            sumTaps(taps_.data(), k.taps.data(), 2 * k.radius + 1, w, slot(static_cast<int>(p), row));
        }
    }

    const Image& image_;
    std::array<Horizontal, kHorizontalCount> horizontal_;
    std::array<Vertical, kFilteredCount> vertical_;
    int pad_ = 0;    // the widest horizontal radius
    int reach_ = 0;  // the widest vertical radius
    int slots_ = 1;  // rows held per horizontal pass
    size_t stride_ = 0, paddedWidth_ = 0;
    std::vector<float> source_;  // the row being filtered, per channel, padded by its edge values
    std::vector<float> ring_;
    std::vector<float> out_;
    std::vector<const float*> taps_;
    std::array<float*, kFilteredCount> outRows_{};
    int y_ = 0;     // the next row nextRow() returns
    int next_ = 0;  // the next source row to filter horizontally
};

// --- Per pixel ----------------------------------------------------------------------

// What FLIP compares of one image, a row (or all rows) of it: the CSF-filtered colour
// in Hunt-adjusted L*a*b*, and the edge and point strengths, the lengths of the
// detectors' (x, y) responses.
struct Perceived {
    std::vector<float> l, a, b, edges, points;
    explicit Perceived(size_t n) : l(n), a(n), b(n), edges(n), points(n) {}
};

void perceiveRow(const float* const* filtered, const Filters& f, int w, Perceived& p) {
    const float w1 = f.blueYellow.firstWeight, w2 = f.blueYellow.secondWeight;
    for (int x = 0; x < w; ++x) {
        const glm::vec3 ycxcz(filtered[kFilteredY][x], filtered[kFilteredCx][x],
                              w1 * filtered[kFilteredCz1][x] + w2 * filtered[kFilteredCz2][x]);
        // The filtered colour may leave the RGB cube; it is clamped back.
        const glm::vec3 rgb = glm::clamp(kXyzToRgb * ycxczToXyz(ycxcz), glm::vec3(0.0f), glm::vec3(1.0f));
        const glm::vec3 lab = linearRgbToHuntLab(rgb);
        const size_t i = static_cast<size_t>(x);
        p.l[i] = lab.x;
        p.a[i] = lab.y;
        p.b[i] = lab.z;
        const float ex = filtered[kEdgeX][x], ey = filtered[kEdgeY][x];
        const float px = filtered[kPointX][x], py = filtered[kPointY][x];
        p.edges[i] = std::sqrt(ex * ex + ey * ey);
        p.points[i] = std::sqrt(px * px + py * py);
    }
}

float flipValue(const Perceived& t, const Perceived& r, size_t i, float cmax) {
    const float distance = hyab(glm::vec3(t.l[i], t.a[i], t.b[i]), glm::vec3(r.l[i], r.a[i], r.b[i]));
    // distance >= 0, and pow(+0, 0.7) is +0.
    const float colour = remapColourDifference(distance == 0.0f ? 0.0f : std::pow(distance, kQc), cmax);
    const float featureDifference = std::max(std::abs(t.edges[i] - r.edges[i]), std::abs(t.points[i] - r.points[i]));
    // A detector's response is at most sqrt(2) long, hence the scale;
    // the exponent qf = 1/2 is a square root.
    static_assert(kQf == 0.5f, "the feature exponent is taken as a square root");
    const float feature = std::sqrt(featureDifference / std::sqrt(2.0f));
    // Features raise the colour difference: an exponent below 1 brings it towards 1.
    // pow(+0, y) is +0 for every y > 0 (C11 F.10.4.4): where the colours agree, as in
    // most of a close render, the power is not taken.
    const float exponent = 1.0f - feature;
    if (colour == 0.0f && exponent > 0.0f) return 0.0f;
    return std::pow(colour, exponent);
}

// --- The error map's colours -----------------------------------------------------

// Matplotlib's magma colour map (Smith and van der Walt, CC0), 256 sRGB entries; the
// one the FLIP paper and tool show their error maps in.
constexpr float kMagma[256][3] = {
    {0.001462f, 0.000466f, 0.013866f}, {0.002258f, 0.001295f, 0.018331f}, {0.003279f, 0.002305f, 0.023708f},
    {0.004512f, 0.003490f, 0.029965f}, {0.005950f, 0.004843f, 0.037130f}, {0.007588f, 0.006356f, 0.044973f},
    {0.009426f, 0.008022f, 0.052844f}, {0.011465f, 0.009828f, 0.060750f}, {0.013708f, 0.011771f, 0.068667f},
    {0.016156f, 0.013840f, 0.076603f}, {0.018815f, 0.016026f, 0.084584f}, {0.021692f, 0.018320f, 0.092610f},
    {0.024792f, 0.020715f, 0.100676f}, {0.028123f, 0.023201f, 0.108787f}, {0.031696f, 0.025765f, 0.116965f},
    {0.035520f, 0.028397f, 0.125209f}, {0.039608f, 0.031090f, 0.133515f}, {0.043830f, 0.033830f, 0.141886f},
    {0.048062f, 0.036607f, 0.150327f}, {0.052320f, 0.039407f, 0.158841f}, {0.056615f, 0.042160f, 0.167446f},
    {0.060949f, 0.044794f, 0.176129f}, {0.065330f, 0.047318f, 0.184892f}, {0.069764f, 0.049726f, 0.193735f},
    {0.074257f, 0.052017f, 0.202660f}, {0.078815f, 0.054184f, 0.211667f}, {0.083446f, 0.056225f, 0.220755f},
    {0.088155f, 0.058133f, 0.229922f}, {0.092949f, 0.059904f, 0.239164f}, {0.097833f, 0.061531f, 0.248477f},
    {0.102815f, 0.063010f, 0.257854f}, {0.107899f, 0.064335f, 0.267289f}, {0.113094f, 0.065492f, 0.276784f},
    {0.118405f, 0.066479f, 0.286321f}, {0.123833f, 0.067295f, 0.295879f}, {0.129380f, 0.067935f, 0.305443f},
    {0.135053f, 0.068391f, 0.315000f}, {0.140858f, 0.068654f, 0.324538f}, {0.146785f, 0.068738f, 0.334011f},
    {0.152839f, 0.068637f, 0.343404f}, {0.159018f, 0.068354f, 0.352688f}, {0.165308f, 0.067911f, 0.361816f},
    {0.171713f, 0.067305f, 0.370771f}, {0.178212f, 0.066576f, 0.379497f}, {0.184801f, 0.065732f, 0.387973f},
    {0.191460f, 0.064818f, 0.396152f}, {0.198177f, 0.063862f, 0.404009f}, {0.204935f, 0.062907f, 0.411514f},
    {0.211718f, 0.061992f, 0.418647f}, {0.218512f, 0.061158f, 0.425392f}, {0.225302f, 0.060445f, 0.431742f},
    {0.232077f, 0.059889f, 0.437695f}, {0.238826f, 0.059517f, 0.443256f}, {0.245543f, 0.059352f, 0.448436f},
    {0.252220f, 0.059415f, 0.453248f}, {0.258857f, 0.059706f, 0.457710f}, {0.265447f, 0.060237f, 0.461840f},
    {0.271994f, 0.060994f, 0.465660f}, {0.278493f, 0.061978f, 0.469190f}, {0.284951f, 0.063168f, 0.472451f},
    {0.291366f, 0.064553f, 0.475462f}, {0.297740f, 0.066117f, 0.478243f}, {0.304081f, 0.067835f, 0.480812f},
    {0.310382f, 0.069702f, 0.483186f}, {0.316654f, 0.071690f, 0.485380f}, {0.322899f, 0.073782f, 0.487408f},
    {0.329114f, 0.075972f, 0.489287f}, {0.335308f, 0.078236f, 0.491024f}, {0.341482f, 0.080564f, 0.492631f},
    {0.347636f, 0.082946f, 0.494121f}, {0.353773f, 0.085373f, 0.495501f}, {0.359898f, 0.087831f, 0.496778f},
    {0.366012f, 0.090314f, 0.497960f}, {0.372116f, 0.092816f, 0.499053f}, {0.378211f, 0.095332f, 0.500067f},
    {0.384299f, 0.097855f, 0.501002f}, {0.390384f, 0.100379f, 0.501864f}, {0.396467f, 0.102902f, 0.502658f},
    {0.402548f, 0.105420f, 0.503386f}, {0.408629f, 0.107930f, 0.504052f}, {0.414709f, 0.110431f, 0.504662f},
    {0.420791f, 0.112920f, 0.505215f}, {0.426877f, 0.115395f, 0.505714f}, {0.432967f, 0.117855f, 0.506160f},
    {0.439062f, 0.120298f, 0.506555f}, {0.445163f, 0.122724f, 0.506901f}, {0.451271f, 0.125132f, 0.507198f},
    {0.457386f, 0.127522f, 0.507448f}, {0.463508f, 0.129893f, 0.507652f}, {0.469640f, 0.132245f, 0.507809f},
    {0.475780f, 0.134577f, 0.507921f}, {0.481929f, 0.136891f, 0.507989f}, {0.488088f, 0.139186f, 0.508011f},
    {0.494258f, 0.141462f, 0.507988f}, {0.500438f, 0.143719f, 0.507920f}, {0.506629f, 0.145958f, 0.507806f},
    {0.512831f, 0.148179f, 0.507648f}, {0.519045f, 0.150383f, 0.507443f}, {0.525270f, 0.152569f, 0.507192f},
    {0.531507f, 0.154739f, 0.506895f}, {0.537755f, 0.156894f, 0.506551f}, {0.544015f, 0.159033f, 0.506159f},
    {0.550287f, 0.161158f, 0.505719f}, {0.556571f, 0.163269f, 0.505230f}, {0.562866f, 0.165368f, 0.504692f},
    {0.569172f, 0.167454f, 0.504105f}, {0.575490f, 0.169530f, 0.503466f}, {0.581819f, 0.171596f, 0.502777f},
    {0.588158f, 0.173652f, 0.502035f}, {0.594508f, 0.175701f, 0.501241f}, {0.600868f, 0.177743f, 0.500394f},
    {0.607238f, 0.179779f, 0.499492f}, {0.613617f, 0.181811f, 0.498536f}, {0.620005f, 0.183840f, 0.497524f},
    {0.626401f, 0.185867f, 0.496456f}, {0.632805f, 0.187893f, 0.495332f}, {0.639216f, 0.189921f, 0.494150f},
    {0.645633f, 0.191952f, 0.492910f}, {0.652056f, 0.193986f, 0.491611f}, {0.658483f, 0.196027f, 0.490253f},
    {0.664915f, 0.198075f, 0.488836f}, {0.671349f, 0.200133f, 0.487358f}, {0.677786f, 0.202203f, 0.485819f},
    {0.684224f, 0.204286f, 0.484219f}, {0.690661f, 0.206384f, 0.482558f}, {0.697098f, 0.208501f, 0.480835f},
    {0.703532f, 0.210638f, 0.479049f}, {0.709962f, 0.212797f, 0.477201f}, {0.716387f, 0.214982f, 0.475290f},
    {0.722805f, 0.217194f, 0.473316f}, {0.729216f, 0.219437f, 0.471279f}, {0.735616f, 0.221713f, 0.469180f},
    {0.742004f, 0.224025f, 0.467018f}, {0.748378f, 0.226377f, 0.464794f}, {0.754737f, 0.228772f, 0.462509f},
    {0.761077f, 0.231214f, 0.460162f}, {0.767398f, 0.233705f, 0.457755f}, {0.773695f, 0.236249f, 0.455289f},
    {0.779968f, 0.238851f, 0.452765f}, {0.786212f, 0.241514f, 0.450184f}, {0.792427f, 0.244242f, 0.447543f},
    {0.798608f, 0.247040f, 0.444848f}, {0.804752f, 0.249911f, 0.442102f}, {0.810855f, 0.252861f, 0.439305f},
    {0.816914f, 0.255895f, 0.436461f}, {0.822926f, 0.259016f, 0.433573f}, {0.828886f, 0.262229f, 0.430644f},
    {0.834791f, 0.265540f, 0.427671f}, {0.840636f, 0.268953f, 0.424666f}, {0.846416f, 0.272473f, 0.421631f},
    {0.852126f, 0.276106f, 0.418573f}, {0.857763f, 0.279857f, 0.415496f}, {0.863320f, 0.283729f, 0.412403f},
    {0.868793f, 0.287728f, 0.409303f}, {0.874176f, 0.291859f, 0.406205f}, {0.879464f, 0.296125f, 0.403118f},
    {0.884651f, 0.300530f, 0.400047f}, {0.889731f, 0.305079f, 0.397002f}, {0.894700f, 0.309773f, 0.393995f},
    {0.899552f, 0.314616f, 0.391037f}, {0.904281f, 0.319610f, 0.388137f}, {0.908884f, 0.324755f, 0.385308f},
    {0.913354f, 0.330052f, 0.382563f}, {0.917689f, 0.335500f, 0.379915f}, {0.921884f, 0.341098f, 0.377376f},
    {0.925937f, 0.346844f, 0.374959f}, {0.929845f, 0.352734f, 0.372677f}, {0.933606f, 0.358764f, 0.370541f},
    {0.937221f, 0.364929f, 0.368567f}, {0.940687f, 0.371224f, 0.366762f}, {0.944006f, 0.377643f, 0.365136f},
    {0.947180f, 0.384178f, 0.363701f}, {0.950210f, 0.390820f, 0.362468f}, {0.953099f, 0.397563f, 0.361438f},
    {0.955849f, 0.404400f, 0.360619f}, {0.958464f, 0.411324f, 0.360014f}, {0.960949f, 0.418323f, 0.359630f},
    {0.963310f, 0.425390f, 0.359469f}, {0.965549f, 0.432519f, 0.359529f}, {0.967671f, 0.439703f, 0.359810f},
    {0.969680f, 0.446936f, 0.360311f}, {0.971582f, 0.454210f, 0.361030f}, {0.973381f, 0.461520f, 0.361965f},
    {0.975082f, 0.468861f, 0.363111f}, {0.976690f, 0.476226f, 0.364466f}, {0.978210f, 0.483612f, 0.366025f},
    {0.979645f, 0.491014f, 0.367783f}, {0.981000f, 0.498428f, 0.369734f}, {0.982279f, 0.505851f, 0.371874f},
    {0.983485f, 0.513280f, 0.374198f}, {0.984622f, 0.520713f, 0.376698f}, {0.985693f, 0.528148f, 0.379371f},
    {0.986700f, 0.535582f, 0.382210f}, {0.987646f, 0.543015f, 0.385210f}, {0.988533f, 0.550446f, 0.388365f},
    {0.989363f, 0.557873f, 0.391671f}, {0.990138f, 0.565296f, 0.395122f}, {0.990871f, 0.572706f, 0.398714f},
    {0.991558f, 0.580107f, 0.402441f}, {0.992196f, 0.587502f, 0.406299f}, {0.992785f, 0.594891f, 0.410283f},
    {0.993326f, 0.602275f, 0.414390f}, {0.993834f, 0.609644f, 0.418613f}, {0.994309f, 0.616999f, 0.422950f},
    {0.994738f, 0.624350f, 0.427397f}, {0.995122f, 0.631696f, 0.431951f}, {0.995480f, 0.639027f, 0.436607f},
    {0.995810f, 0.646344f, 0.441361f}, {0.996096f, 0.653659f, 0.446213f}, {0.996341f, 0.660969f, 0.451160f},
    {0.996580f, 0.668256f, 0.456192f}, {0.996775f, 0.675541f, 0.461314f}, {0.996925f, 0.682828f, 0.466526f},
    {0.997077f, 0.690088f, 0.471811f}, {0.997186f, 0.697349f, 0.477182f}, {0.997254f, 0.704611f, 0.482635f},
    {0.997325f, 0.711848f, 0.488154f}, {0.997351f, 0.719089f, 0.493755f}, {0.997351f, 0.726324f, 0.499428f},
    {0.997341f, 0.733545f, 0.505167f}, {0.997285f, 0.740772f, 0.510983f}, {0.997228f, 0.747981f, 0.516859f},
    {0.997138f, 0.755190f, 0.522806f}, {0.997019f, 0.762398f, 0.528821f}, {0.996898f, 0.769591f, 0.534892f},
    {0.996727f, 0.776795f, 0.541039f}, {0.996571f, 0.783977f, 0.547233f}, {0.996369f, 0.791167f, 0.553499f},
    {0.996162f, 0.798348f, 0.559820f}, {0.995932f, 0.805527f, 0.566202f}, {0.995680f, 0.812706f, 0.572645f},
    {0.995424f, 0.819875f, 0.579140f}, {0.995131f, 0.827052f, 0.585701f}, {0.994851f, 0.834213f, 0.592307f},
    {0.994524f, 0.841387f, 0.598983f}, {0.994222f, 0.848540f, 0.605696f}, {0.993866f, 0.855711f, 0.612482f},
    {0.993545f, 0.862859f, 0.619299f}, {0.993170f, 0.870024f, 0.626189f}, {0.992831f, 0.877168f, 0.633109f},
    {0.992440f, 0.884330f, 0.640099f}, {0.992089f, 0.891470f, 0.647116f}, {0.991688f, 0.898627f, 0.654202f},
    {0.991332f, 0.905763f, 0.661309f}, {0.990930f, 0.912915f, 0.668481f}, {0.990570f, 0.920049f, 0.675675f},
    {0.990175f, 0.927196f, 0.682926f}, {0.989815f, 0.934329f, 0.690198f}, {0.989434f, 0.941470f, 0.697519f},
    {0.989077f, 0.948604f, 0.704863f}, {0.988717f, 0.955742f, 0.712242f}, {0.988367f, 0.962878f, 0.719649f},
    {0.988033f, 0.970012f, 0.727077f}, {0.987691f, 0.977154f, 0.734536f}, {0.987387f, 0.984288f, 0.742002f},
    {0.987053f, 0.991438f, 0.749504f}};

// The error map is an Image, linear like every Image (writePng encodes it), so the
// colour map's sRGB entries are decoded once.
const std::array<glm::vec3, 256>& magmaLinear() {
    static const std::array<glm::vec3, 256> table = [] {
        std::array<glm::vec3, 256> t{};
        for (size_t i = 0; i < t.size(); ++i) t[i] = srgbDecode(glm::vec3(kMagma[i][0], kMagma[i][1], kMagma[i][2]));
        return t;
    }();
    return table;
}

// srgbEncode(min(v, 1)), RMSE's encoding of a value as a PNG stores it. The values an
// 8-bit PNG decodes to (every pixel of a reference and of a quantized render) are 256
// floats, looked up here by their bits instead of each taking a 2.4 power; any other
// value is computed. The same function of the same float either way.
class StoredEncoding {
public:
    StoredEncoding() {
        keys_.fill(0);
        for (int b = 0; b < 256; ++b) {
            const float v = srgbDecode(static_cast<float>(b) / 255.0f);  // readPng's decoding of byte b
            std::uint32_t bits = 0;
            std::memcpy(&bits, &v, sizeof bits);
            size_t slot = slotOf(bits);
            while (used_[slot] && keys_[slot] != bits) slot = (slot + 1) % kSlots;
            used_[slot] = true;
            keys_[slot] = bits;
            values_[slot] = srgbEncode(std::min(v, 1.0f));
        }
    }
    float operator()(float v) const {
        std::uint32_t bits = 0;
        std::memcpy(&bits, &v, sizeof bits);
        for (size_t slot = slotOf(bits); used_[slot]; slot = (slot + 1) % kSlots) {
            if (keys_[slot] == bits) return values_[slot];
        }
        return srgbEncode(std::min(v, 1.0f));
    }

private:
    static constexpr size_t kSlots = 1024;  // a quarter full: most lookups take one probe
    static size_t slotOf(std::uint32_t bits) { return static_cast<size_t>((bits * 2654435761u) >> 22); }
    std::array<std::uint32_t, kSlots> keys_{};
    std::array<float, kSlots> values_{};
    std::array<bool, kSlots> used_{};
};

const StoredEncoding& storedEncoding() {
    static const StoredEncoding table;
    return table;
}

// The magma entry of a FLIP value, as the FLIP tool indexes it: round(255 * FLIP).
size_t magmaIndex(float v) { return v > 0.0f ? static_cast<size_t>(std::min(255, static_cast<int>(std::lround(v * 255.0f)))) : 0; }

std::string sizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

void checkImage(const Image& image, const char* role) {
    const size_t count = static_cast<size_t>(std::max(image.width, 0)) * static_cast<size_t>(std::max(image.height, 0));
    if (image.pixels.size() != count) {
        throw Error(std::string("compareImages: the ") + role + " image says it is " +
                    sizeText(image.width, image.height) + " but holds " + std::to_string(image.pixels.size()) +
                    " pixels; construct images with cg::Image(width, height) or readPng");
    }
}

}  // namespace

ImageComparison compareImages(const Image& test, const Image& reference, const CompareOptions& options) {
    checkImage(test, "test");
    checkImage(reference, "reference");
    if (test.width != reference.width || test.height != reference.height) {
        throw Error("images differ in size: " + sizeText(test.width, test.height) + " against a " +
                    sizeText(reference.width, reference.height) + " reference");
    }
    if (test.empty()) throw Error("compareImages: cannot compare empty images (0x0); render or load them first");
    const double ppd = options.pixelsPerDegree;
    if (!(ppd > 0.0) || !std::isfinite(ppd)) {
        throw Error("compareImages: pixelsPerDegree is " + std::to_string(ppd) +
                    "; it must be positive (FLIP's default observer is 67.0206)");
    }

    const int w = test.width, h = test.height;
    const size_t n = test.pixels.size();
    ImageComparison result;

    // RMSE, PSNR and the largest difference, on what a PNG would store: the sRGB
    // encoding of values clamped to [0, 1].
    {
        const StoredEncoding& encode = storedEncoding();
        double squares = 0.0, maxAbs = 0.0;
        for (size_t i = 0; i < n; ++i) {
            for (int c = 0; c < 3; ++c) {
                const float tv = test.pixels[i][c], rv = reference.pixels[i][c];
                // The same bits encode the same (NaN included): a difference of 0.
                if (std::memcmp(&tv, &rv, sizeof tv) == 0) continue;
                const double d = static_cast<double>(encode(tv)) - static_cast<double>(encode(rv));
                squares += d * d;
                maxAbs = std::max(maxAbs, std::abs(d));
            }
        }
        result.rmse = std::sqrt(squares / (3.0 * static_cast<double>(n)));
        result.maxAbs = maxAbs;
        result.psnr = result.rmse > 0.0 ? 20.0 * std::log10(1.0 / result.rmse) : std::numeric_limits<double>::infinity();
    }

    const int csfRadius = static_cast<int>(std::ceil(3.0 * std::sqrt(kCsfWidestB / (2.0 * kPi * kPi)) * ppd));
    const Filters filters{csfFilter(kCsfAchromatic, csfRadius, ppd), csfFilter(kCsfRedGreen, csfRadius, ppd),
                          csfFilter(kCsfBlueYellow, csfRadius, ppd), featureKernels(ppd)};
    const float cmax = colourDifferenceMax();

    // Test and reference advance row by row together.
    FilterStream testStream(test, filters), referenceStream(reference, filters);
    Perceived testRow(static_cast<size_t>(w)), referenceRow(static_cast<size_t>(w));
    result.flip.resize(n);
    for (int y = 0; y < h; ++y) {
        perceiveRow(testStream.nextRow(), filters, w, testRow);
        perceiveRow(referenceStream.nextRow(), filters, w, referenceRow);
        float* flip = result.flip.data() + static_cast<size_t>(y) * static_cast<size_t>(w);
        for (size_t x = 0; x < static_cast<size_t>(w); ++x) flip[x] = flipValue(testRow, referenceRow, x, cmax);
    }
    double sum = 0.0;
    float maxFlip = 0.0f;
    for (float v : result.flip) {
        sum += v;
        maxFlip = std::max(maxFlip, v);
    }
    result.flipMean = sum / static_cast<double>(n);
    result.flipMax = maxFlip;

    // Error map: FLIP through magma, indexed as the FLIP tool does (round(255 * FLIP)).
    const auto& magma = magmaLinear();
    result.errorMap = Image(w, h);
    for (size_t i = 0; i < n; ++i) result.errorMap.pixels[i] = magma[magmaIndex(result.flip[i])];
    return result;
}

SrgbBytes errorMapBytes(const ImageComparison& comparison) {
    static const std::vector<unsigned char> colours = [] {
        Image strip(256, 1);
        std::copy(magmaLinear().begin(), magmaLinear().end(), strip.pixels.begin());
        return toSrgbBytes(strip).rgb;
    }();
    const Image& map = comparison.errorMap;
    if (comparison.flip.size() != map.pixels.size()) {
        throw Error("errorMapBytes: the comparison holds " + std::to_string(comparison.flip.size()) +
                    " FLIP values for an error map of " + sizeText(map.width, map.height));
    }
    SrgbBytes out{map.width, map.height, std::vector<unsigned char>(3 * comparison.flip.size())};
    for (size_t i = 0; i < comparison.flip.size(); ++i) std::memcpy(&out.rgb[3 * i], &colours[3 * magmaIndex(comparison.flip[i])], 3);
    return out;
}

}  // namespace cg
