// Tests of cg/image_compare.h: LDR-FLIP's published properties (Andersson et al. 2020)
// and the plain metrics beside it.
#include "cg/error.h"
#include "cg/image.h"
#include "cg/image_compare.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <utility>

namespace {


// A smooth image with some structure: colour ramps and a sharp-edged square.
cg::Image sceneImage(int w, int h) {
    cg::Image image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const bool square = x > w / 4 && x < w / 2 && y > h / 4 && y < h / 2;
            image.at(x, y) = square ? glm::vec3(0.9f, 0.8f, 0.1f)
                                    : glm::vec3(static_cast<float>(x) / static_cast<float>(w - 1),
                                                static_cast<float>(y) / static_cast<float>(h - 1), 0.3f);
        }
    return image;
}

bool allWithinUnitInterval(const cg::ImageComparison& c) {
    return std::all_of(c.flip.begin(), c.flip.end(), [](float v) { return v >= 0.0f && v <= 1.0f; });
}

}  // namespace

TEST_CASE("image compare: FLIP of identical images is exactly 0 and PSNR infinite", "[image][compare]") {
    const cg::Image image = cg::test::noiseImage(45, 31, 1);
    const cg::ImageComparison c = cg::compareImages(image, image);
    CHECK(c.flipMean == 0.0);
    CHECK(c.flipMax == 0.0);
    REQUIRE(c.flip.size() == image.pixels.size());
    CHECK(std::all_of(c.flip.begin(), c.flip.end(), [](float v) { return v == 0.0f; }));
    CHECK(c.rmse == 0.0);
    CHECK(c.maxAbs == 0.0);
    CHECK(std::isinf(c.psnr));
    CHECK(c.psnr > 0.0);
}

TEST_CASE("image compare: FLIP of black against white is close to 1", "[image][compare]") {
    // Uniform images have no features, so FLIP is the colour term alone: HyAB = 100
    // (L* 0 against 100), and (100^0.7 - 0.4 cmax) / (0.6 cmax) * 0.05 + 0.95 with
    // cmax = HyAB(green, blue)^0.7 = 203.30^0.7 is 0.96739.
    const cg::ImageComparison c = cg::compareImages(cg::Image(24, 16), cg::Image(24, 16, glm::vec3(1.0f)));
    CHECK(c.flipMean == Approx(0.96739).margin(1e-4));
    CHECK(c.flipMax == Approx(c.flipMean).margin(1e-6));
    CHECK(c.rmse == Approx(1.0));
    CHECK(c.maxAbs == Approx(1.0));
    CHECK(c.psnr == Approx(0.0).margin(1e-5));

    // Green against blue is the largest colour difference there is: exactly 1.
    const cg::ImageComparison gb =
        cg::compareImages(cg::Image(16, 16, glm::vec3(0.0f, 1.0f, 0.0f)), cg::Image(16, 16, glm::vec3(0.0f, 0.0f, 1.0f)));
    CHECK(gb.flipMean == Approx(1.0).margin(1e-6));
}

TEST_CASE("image compare: FLIP lies between 0 and 1, even for inputs outside that range", "[image][compare]") {
    for (unsigned seed = 1; seed <= 3; ++seed) {
        cg::Image test = cg::test::noiseImage(40, 40, seed);
        const cg::Image reference = cg::test::noiseImage(40, 40, seed + 100);
        test.at(3, 3) = glm::vec3(50.0f, -2.0f, std::numeric_limits<float>::quiet_NaN());  // clamped to [0, 1]
        const cg::ImageComparison c = cg::compareImages(test, reference);
        CHECK(allWithinUnitInterval(c));
        CHECK(c.flipMean > 0.0);
        CHECK(c.flipMean <= c.flipMax);
        CHECK(c.flipMax <= 1.0);
        CHECK(std::isfinite(c.rmse));
    }
}

TEST_CASE("image compare: FLIP of a small uniform offset is small", "[image][compare]") {
    const cg::Image reference = sceneImage(64, 48);
    cg::Image test = reference;
    for (auto& p : test.pixels) p *= 1.01f;  // 1% brighter
    const cg::ImageComparison c = cg::compareImages(test, reference);
    CHECK(c.flipMean > 0.0);
    CHECK(c.flipMean < 0.05);
    CHECK(c.flipMax < 0.1);
    // FLIP spends most of its range on small differences (pt = 0.95 at pc * cmax), so
    // twice the offset is not twice the FLIP, but it is more.
    for (auto& p : test.pixels) p *= 1.01f;
    const double twice = cg::compareImages(test, reference).flipMean;
    CHECK(twice > c.flipMean);
    CHECK(twice < 2.0 * c.flipMean);
}

TEST_CASE("image compare: FLIP of a single bright pixel on black peaks at that pixel", "[image][compare]") {
    cg::Image test(64, 64);
    test.at(20, 30) = glm::vec3(1.0f);
    const cg::ImageComparison c = cg::compareImages(test, cg::Image(64, 64));
    const auto largest = std::max_element(c.flip.begin(), c.flip.end());
    CHECK(largest - c.flip.begin() == 30 * 64 + 20);  // the worst pixel is the one that differs
    CHECK(c.flipMax > 0.5);    // the point detector sees it though the CSF blurs it away
    CHECK(c.flipMean < 0.01);  // and it is one pixel of 4096
    // Beyond the filters' reach (10 pixels at 67 pixels per degree) nothing differs.
    CHECK(c.flip[2 * 64 + 60] == 0.0f);
    CHECK(c.flip[30 * 64 + 31] == 0.0f);
    CHECK(c.flip[30 * 64 + 25] > 0.0f);
}

TEST_CASE("image compare: FLIP grows with the amount of noise", "[image][compare]") {
    const cg::Image reference = sceneImage(96, 64);
    double previousFlip = 0.0, previousRmse = 0.0;
    for (float amplitude : {0.01f, 0.03f, 0.1f, 0.3f}) {
        std::mt19937 rng(7);  // the same noise pattern, scaled
        std::normal_distribution<float> noise(0.0f, 1.0f);
        cg::Image test = reference;
        for (auto& p : test.pixels) p += amplitude * glm::vec3(noise(rng), noise(rng), noise(rng));
        const cg::ImageComparison c = cg::compareImages(test, reference);
        INFO("noise amplitude " << amplitude << ": FLIP " << c.flipMean << ", RMSE " << c.rmse);
        CHECK(c.flipMean > previousFlip);
        CHECK(c.rmse > previousRmse);
        previousFlip = c.flipMean;
        previousRmse = c.rmse;
    }
    CHECK(previousFlip > 0.2);
}

TEST_CASE("image compare: FLIP falls as pixels get smaller, more of them per degree", "[image][compare]") {
    // More pixels per degree of visual angle: each pixel is smaller, the CSFs blur
    // more pixels together, so a fine zero-mean pattern is seen less and less
    // (the CSFs); at 67 pixels per degree a pixel-sized checkerboard is nearly gone.
    const cg::Image reference(64, 64, glm::vec3(0.4f));
    cg::Image test = reference;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) test.at(x, y) += glm::vec3((x + y) % 2 ? 0.1f : -0.1f);
    double previous = 1.0;
    for (float ppd : {10.0f, 20.0f, 40.0f, 67.0206f}) {
        cg::CompareOptions options;
        options.pixelsPerDegree = ppd;
        const double flip = cg::compareImages(test, reference, options).flipMean;
        INFO(ppd << " pixels per degree: FLIP " << flip);
        CHECK(flip < previous);
        previous = flip;
    }
    CHECK(previous < 0.01);
}

TEST_CASE("image compare: RMSE, PSNR and maxAbs are taken on sRGB-encoded values", "[image][compare]") {
    cg::Image reference(4, 4);
    cg::Image test(4, 4, glm::vec3(cg::srgbDecode(0.5f), 0.0f, 0.0f));  // encodes to 0.5 in red
    const cg::ImageComparison c = cg::compareImages(test, reference);
    CHECK(c.rmse == Approx(std::sqrt(0.25 / 3.0)).epsilon(1e-5));
    CHECK(c.psnr == Approx(20.0 * std::log10(1.0 / std::sqrt(0.25 / 3.0))).epsilon(1e-5));
    CHECK(c.maxAbs == Approx(0.5).epsilon(1e-5));

    // Above 1 is clamped first: 5 and 1 look the same on a screen.
    const cg::ImageComparison bright = cg::compareImages(cg::Image(4, 4, glm::vec3(5.0f)), cg::Image(4, 4, glm::vec3(1.0f)));
    CHECK(bright.rmse == 0.0);
    CHECK(bright.flipMax == 0.0);
}

TEST_CASE("image compare: the error map is linear magma of the image's size", "[image][compare]") {
    const cg::Image reference = sceneImage(40, 30);
    const cg::ImageComparison same = cg::compareImages(reference, reference);
    REQUIRE(same.errorMap.width == 40);
    REQUIRE(same.errorMap.height == 30);
    // FLIP 0 is magma's first entry, sRGB (0.001462, 0.000466, 0.013866): near black.
    const glm::vec3 first = cg::srgbDecode(glm::vec3(0.001462f, 0.000466f, 0.013866f));
    for (const glm::vec3& p : same.errorMap.pixels) {
        CHECK(p.r == Approx(first.r).margin(1e-6));
        CHECK(p.g == Approx(first.g).margin(1e-6));
        CHECK(p.b == Approx(first.b).margin(1e-6));
    }

    // Black against white, FLIP 0.967: entry round(0.967 * 255) = 247 of magma, a light
    // yellow, sRGB (0.987387, 0.984288, 0.742002) at the top is 255.
    const cg::ImageComparison bw = cg::compareImages(cg::Image(8, 8), cg::Image(8, 8, glm::vec3(1.0f)));
    const glm::vec3 encoded = cg::srgbEncode(bw.errorMap.at(4, 4));
    CHECK(encoded.r > 0.95f);
    CHECK(encoded.g > 0.8f);
    CHECK(encoded.g < 0.984288f);
    CHECK(encoded.b < encoded.g);

    // It is meant for writePng.
    const std::filesystem::path dir = std::filesystem::path(CG_TEST_BINARY_DIR) / "test-tmp" / "image_compare";
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "errormap.png").string();
    cg::writePng(bw.errorMap, path);
    CHECK(cg::readPng(path, 8, 8).at(0, 0).r == Approx(bw.errorMap.at(0, 0).r).margin(0.01));
}

namespace {

// Seeded image pairs for FLIP's regression values: a small LCG, not <random>'s
// distributions, so that the images are the same everywhere.
struct Lcg {
    std::uint64_t state;
    float next() {  // [0, 1)
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<float>(state >> 40) / 16777216.0f;
    }
};

std::uint64_t fnv1a(const void* data, size_t size, std::uint64_t hash = 1469598103934665603ull) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) hash = (hash ^ p[i]) * 1099511628211ull;
    return hash;
}

// Pair k: 0 noise against noise, 1 a smooth image against itself changed in a third of
// its pixels, 2 the same against itself, 3 unquantized values (above 1, negative, NaN).
std::pair<cg::Image, cg::Image> flipPair(int k) {
    Lcg rng{static_cast<std::uint64_t>(k) + 1};
    const int w = 61, h = 37;
    cg::Image a(w, h), b(w, h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            glm::vec3 smooth(x / float(w), y / float(h), 0.5f + 0.5f * std::sin(0.2f * float(x + y)));
            glm::vec3 noise(rng.next(), rng.next(), rng.next());
            a.at(x, y) = k == 0 ? noise : smooth;
            glm::vec3 other = k == 0 ? glm::vec3(rng.next(), rng.next(), rng.next()) : smooth;
            if (k == 1 && rng.next() < 0.33f) other *= 0.8f + 0.4f * rng.next();
            if (k == 3) other = 3.0f * noise - glm::vec3(1.0f);
            b.at(x, y) = other;
        }
    }
    if (k == 3) b.at(3, 4) = glm::vec3(std::numeric_limits<float>::quiet_NaN(), 2.0f, -1.0f);
    if (k == 3) return {a, b};
    return {cg::quantizeLikePng(a), cg::quantizeLikePng(b)};
}

}  // namespace

TEST_CASE("image compare: the shortcuts give the values FLIP gave before them, bit for bit", "[image][compare][flip]") {
    // Made by compareImages before its exact shortcuts (the RMSE's table of the 256
    // stored values, equal pixels skipped, no pow of a zero base), at commit 339bff6:
    // the hash of the five numbers, every FLIP value and the error map's floats.
    const std::pair<int, std::uint64_t> before[] = {
        {0, 0x422aad1b3c225490ull},  // FLIP mean 0.40017509164340631, RMSE 0.32841418387457527
        {1, 0x472c61a548ef8559ull},  // FLIP mean 0.056578805020444614, RMSE 0.020364800075073373
        {2, 0x4439edaf378ae126ull},  // FLIP mean 0, RMSE 0
        {3, 0x7a023186ed133372ull},  // FLIP mean 0.80087974198793066, RMSE 0.5205146192204666
    };
    for (const auto& [k, hash] : before) {
        INFO("pair " << k);
        const auto [a, b] = flipPair(k);
        const cg::ImageComparison c = cg::compareImages(a, b);
        double v[5] = {c.flipMean, c.flipMax, c.rmse, c.maxAbs, c.psnr};
        std::uint64_t h = fnv1a(v, sizeof v);
        h = fnv1a(c.flip.data(), c.flip.size() * sizeof(float), h);
        h = fnv1a(c.errorMap.pixels.data(), c.errorMap.pixels.size() * sizeof(glm::vec3), h);
        CHECK(h == hash);
        // The RMSE as its definition computes it, every value encoded.
        double squares = 0.0;
        for (size_t i = 0; i < a.pixels.size(); ++i) {
            for (int ch = 0; ch < 3; ++ch) {
                const double d = static_cast<double>(cg::srgbEncode(std::min(a.pixels[i][ch], 1.0f))) -
                                 static_cast<double>(cg::srgbEncode(std::min(b.pixels[i][ch], 1.0f)));
                squares += d * d;
            }
        }
        CHECK(c.rmse == std::sqrt(squares / (3.0 * static_cast<double>(a.pixels.size()))));
    }
}

TEST_CASE("image compare: errorMapBytes are the error map's sRGB bytes", "[image][compare]") {
    const cg::Image reference = sceneImage(40, 30);
    for (unsigned seed : {1u, 2u, 3u}) {
        cg::Image test = cg::test::noiseImage(40, 30, seed);
        for (size_t i = 0; i < test.pixels.size(); i += seed + 1) test.pixels[i] = reference.pixels[i];  // some FLIP 0
        const cg::ImageComparison cmp = cg::compareImages(test, reference);
        const cg::SrgbBytes bytes = cg::errorMapBytes(cmp);
        CHECK(bytes.width == 40);
        CHECK(bytes.height == 30);
        CHECK(bytes.rgb == cg::toSrgbBytes(cmp.errorMap).rgb);
    }
    cg::ImageComparison broken = cg::compareImages(reference, reference);
    broken.flip.pop_back();
    CHECK_THROWS_AS(cg::errorMapBytes(broken), cg::Error);
}

TEST_CASE("image compare: a size mismatch and bad input throw", "[image][compare]") {
    try {
        cg::compareImages(cg::Image(64, 64), cg::Image(128, 128));
        FAIL("expected a cg::Error");
    } catch (const cg::Error& e) {
        CHECK(std::string(e.what()) == "images differ in size: 64x64 against a 128x128 reference");
    }
    CHECK_THROWS_AS(cg::compareImages(cg::Image(64, 32), cg::Image(32, 64)), cg::Error);
    CHECK_THROWS_AS(cg::compareImages(cg::Image(), cg::Image()), cg::Error);
    cg::CompareOptions bad;
    bad.pixelsPerDegree = 0.0f;
    CHECK_THROWS_AS(cg::compareImages(cg::Image(4, 4), cg::Image(4, 4), bad), cg::Error);
    cg::Image broken(4, 4);
    broken.pixels.resize(3);
    CHECK_THROWS_AS(cg::compareImages(broken, cg::Image(4, 4)), cg::Error);
}
