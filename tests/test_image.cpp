// Tests of cg/image.h: the sRGB transfer function, cg::Image, and PNG reading and
// writing, including the damaged files a grader meets (truncated, empty, renamed).
#include "cg/error.h"
#include "cg/image.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

// A fresh path under the build tree. Each test case uses its own names: CTest may run
// the cases in parallel.
std::string tempPath(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::path(CG_TEST_BINARY_DIR) / "test-tmp" / "image";
    std::filesystem::create_directories(dir);
    const std::filesystem::path path = dir / name;
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
    return path.string();
}

std::vector<unsigned char> readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}



// --- A minimal PNG encoder, for the layouts writePng does not produce (16-bit, grey,
// alpha). Deflate "stored" blocks need no compressor (RFC 1951 section 3.2.4).

std::uint32_t crc32(const unsigned char* data, size_t size) {
    std::uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < size; ++i) {
        c ^= data[i];
        for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    }
    return c ^ 0xFFFFFFFFu;
}

void putBigEndian32(std::vector<unsigned char>& out, std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<unsigned char>(v >> shift));
}

void putChunk(std::vector<unsigned char>& png, const char* type, const std::vector<unsigned char>& data) {
    putBigEndian32(png, static_cast<std::uint32_t>(data.size()));
    std::vector<unsigned char> typed(type, type + 4);
    typed.insert(typed.end(), data.begin(), data.end());
    png.insert(png.end(), typed.begin(), typed.end());
    putBigEndian32(png, crc32(typed.data(), typed.size()));
}

// colorType: 0 grey, 2 RGB, 4 grey+alpha, 6 RGBA; samples row-major, channel-interleaved.
std::vector<unsigned char> encodePng(int w, int h, int colorType, int bitDepth, const std::vector<std::uint16_t>& samples) {
    const int channels = colorType == 0 ? 1 : colorType == 2 ? 3 : colorType == 4 ? 2 : 4;
    REQUIRE(samples.size() == static_cast<size_t>(w * h * channels));
    std::vector<unsigned char> raw;
    for (int y = 0; y < h; ++y) {
        raw.push_back(0);  // filter type None
        for (int i = 0; i < w * channels; ++i) {
            const std::uint16_t s = samples[static_cast<size_t>(y * w * channels + i)];
            if (bitDepth == 16) raw.push_back(static_cast<unsigned char>(s >> 8));
            raw.push_back(static_cast<unsigned char>(s & 0xFF));
        }
    }
    std::vector<unsigned char> z = {0x78, 0x01};
    for (size_t pos = 0; pos < raw.size() || pos == 0;) {
        const size_t n = std::min<size_t>(65535, raw.size() - pos);
        const bool last = pos + n == raw.size();
        z.push_back(last ? 1 : 0);
        z.push_back(static_cast<unsigned char>(n & 0xFF));
        z.push_back(static_cast<unsigned char>(n >> 8));
        z.push_back(static_cast<unsigned char>(~n & 0xFF));
        z.push_back(static_cast<unsigned char>((~n >> 8) & 0xFF));
        z.insert(z.end(), raw.begin() + static_cast<std::ptrdiff_t>(pos), raw.begin() + static_cast<std::ptrdiff_t>(pos + n));
        pos += n;
        if (last) break;
    }
    std::uint32_t a = 1, b = 0;  // Adler-32, RFC 1950
    for (unsigned char c : raw) {
        a = (a + c) % 65521u;
        b = (b + a) % 65521u;
    }
    putBigEndian32(z, (b << 16) | a);

    std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    std::vector<unsigned char> ihdr;
    putBigEndian32(ihdr, static_cast<std::uint32_t>(w));
    putBigEndian32(ihdr, static_cast<std::uint32_t>(h));
    ihdr.insert(ihdr.end(), {static_cast<unsigned char>(bitDepth), static_cast<unsigned char>(colorType), 0, 0, 0});
    putChunk(png, "IHDR", ihdr);
    putChunk(png, "IDAT", z);
    putChunk(png, "IEND", {});
    return png;
}

}  // namespace

// --- sRGB ----------------------------------------------------------------------------

TEST_CASE("image: sRGB encodes the known values of the IEC 61966-2-1 curve", "[image][srgb]") {
    CHECK(cg::srgbEncode(0.0f) == 0.0f);
    CHECK(cg::srgbEncode(1.0f) == Approx(1.0f).margin(1e-6));
    CHECK(cg::srgbEncode(0.0031308f) == Approx(0.04045f).margin(1e-6));
    CHECK(cg::srgbEncode(0.5f) == Approx(0.735357f).margin(1e-5));
    CHECK(cg::srgbEncode(0.18f) == Approx(0.461356f).margin(1e-5));  // middle grey
    CHECK(cg::srgbEncode(0.001f) == Approx(0.01292f).margin(1e-7));  // the linear segment

    CHECK(cg::srgbDecode(0.0f) == 0.0f);
    CHECK(cg::srgbDecode(1.0f) == Approx(1.0f).margin(1e-6));
    CHECK(cg::srgbDecode(0.04045f) == Approx(0.0031308f).margin(1e-7));
    CHECK(cg::srgbDecode(0.5f) == Approx(0.214041f).margin(1e-5));

    const glm::vec3 e = cg::srgbEncode(glm::vec3(0.0f, 0.5f, 1.0f));
    CHECK(e.x == 0.0f);
    CHECK(e.y == Approx(0.735357f).margin(1e-5));
    CHECK(e.z == Approx(1.0f).margin(1e-6));
    const glm::vec3 d = cg::srgbDecode(glm::vec3(0.5f));
    CHECK(d.x == Approx(0.214041f).margin(1e-5));
    CHECK(d.y == d.x);
    CHECK(d.z == d.x);
}

TEST_CASE("image: sRGB round-trips, is monotone and is continuous at the knee", "[image][srgb]") {
    float previousEncoded = -1.0f, previousDecoded = -1.0f;
    for (int i = 0; i <= 4096; ++i) {
        const float v = static_cast<float>(i) / 4096.0f;
        const float e = cg::srgbEncode(v);
        CHECK(cg::srgbDecode(e) == Approx(v).margin(1e-6).epsilon(1e-5));
        CHECK(e > previousEncoded);
        const float dv = cg::srgbDecode(v);
        CHECK(dv > previousDecoded);
        previousEncoded = e;
        previousDecoded = dv;
    }
    // The two pieces meet: no jump at the knee beyond the standard's rounding.
    const float below = cg::srgbEncode(std::nextafter(0.0031308f, 0.0f));
    const float above = cg::srgbEncode(std::nextafter(0.0031308f, 1.0f));
    CHECK(std::abs(above - below) < 1e-6f);
    const float dBelow = cg::srgbDecode(std::nextafter(0.04045f, 0.0f));
    const float dAbove = cg::srgbDecode(std::nextafter(0.04045f, 1.0f));
    CHECK(std::abs(dAbove - dBelow) < 1e-7f);
}

TEST_CASE("image: sRGB turns negative and NaN into black and does not clamp above 1", "[image][srgb]") {
    CHECK(cg::srgbEncode(-0.5f) == 0.0f);
    CHECK(cg::srgbEncode(-std::numeric_limits<float>::infinity()) == 0.0f);
    CHECK(cg::srgbEncode(std::numeric_limits<float>::quiet_NaN()) == 0.0f);
    CHECK(cg::srgbDecode(std::numeric_limits<float>::quiet_NaN()) == 0.0f);
    CHECK(cg::srgbDecode(-0.25f) == 0.0f);
    // HDR values keep their order; only writePng clamps.
    CHECK(cg::srgbEncode(2.0f) > 1.0f);
    CHECK(cg::srgbDecode(cg::srgbEncode(2.0f)) == Approx(2.0f).epsilon(1e-5));
}

// --- cg::Image -----------------------------------------------------------------------

TEST_CASE("image: construction, at() and flipVertical", "[image]") {
    cg::Image image(3, 5, glm::vec3(0.25f));
    CHECK(image.width == 3);
    CHECK(image.height == 5);
    REQUIRE(image.pixels.size() == 15);
    CHECK_FALSE(image.empty());
    CHECK(image.at(2, 4) == glm::vec3(0.25f));
    CHECK(cg::Image().empty());
    CHECK(cg::Image(0, 7).empty());

    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 3; ++x) image.at(x, y) = glm::vec3(static_cast<float>(x), static_cast<float>(y), 0.0f);
    image.flipVertical();
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 3; ++x) CHECK(image.at(x, y) == glm::vec3(static_cast<float>(x), static_cast<float>(4 - y), 0.0f));
    image.flipVertical();
    CHECK(image.at(1, 0) == glm::vec3(1.0f, 0.0f, 0.0f));

    cg::Image even(2, 4);
    for (int y = 0; y < 4; ++y) even.at(0, y) = glm::vec3(static_cast<float>(y));
    even.flipVertical();
    for (int y = 0; y < 4; ++y) CHECK(even.at(0, y).x == static_cast<float>(3 - y));

    cg::Image single(4, 1, glm::vec3(1.0f));
    single.flipVertical();  // one row: nothing to do, nothing to break
    CHECK(single.at(3, 0) == glm::vec3(1.0f));

    CHECK_THROWS_AS(cg::Image(-1, 4), cg::Error);
}

// --- PNG -----------------------------------------------------------------------------

TEST_CASE("image: PNG write then read round-trips within 1/255 in encoded space", "[image][png]") {
    cg::Image image = cg::test::noiseImage(37, 23, 1);  // odd sizes: no row padding assumptions
    image.at(0, 0) = glm::vec3(0.0f, 1.0f, 0.5f);
    image.at(1, 0) = glm::vec3(-1.0f, 7.0f, std::numeric_limits<float>::quiet_NaN());  // clamped on writing
    const std::string path = tempPath("roundtrip.png");
    cg::writePng(image, path);
    const cg::Image back = cg::readPng(path);
    REQUIRE(back.width == 37);
    REQUIRE(back.height == 23);

    CHECK(back.at(0, 0) == glm::vec3(0.0f, 1.0f, cg::srgbDecode(188.0f / 255.0f)));  // round(0.7354 * 255)
    CHECK(back.at(1, 0) == glm::vec3(0.0f, 1.0f, 0.0f));
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            const float want = std::clamp(cg::srgbEncode(image.pixels[i][c]), 0.0f, 1.0f);
            const float got = cg::srgbEncode(back.pixels[i][c]);
            // Round to nearest: half a step, plus float noise.
            CHECK(std::abs(got - want) <= 0.5f / 255.0f + 1e-5f);
        }
    }
    // Reading the file again gives the same image, and rewriting it the same bytes.
    const std::string again = tempPath("roundtrip-again.png");
    cg::writePng(back, again);
    CHECK(readBytes(again) == readBytes(path));
    // quantizeLikePng gives what the file gives back, without the file.
    const cg::Image quantized = cg::quantizeLikePng(image);
    for (size_t i = 0; i < image.pixels.size(); ++i) CHECK(quantized.pixels[i] == back.pixels[i]);
}

TEST_CASE("image: writePngFast's file reads back as writePng's, and the bytes are writePng's", "[image][png]") {
    // Noise (filters and deflate find little), flat (long runs), smooth (the filters'
    // case), out of range and NaN (clamped), one pixel, and a wide odd size.
    cg::Image flat(64, 48, glm::vec3(0.2f, 0.5f, 0.9f)), smooth(853, 256), odd = cg::test::noiseImage(1, 1, 3);
    for (int y = 0; y < smooth.height; ++y) {
        for (int x = 0; x < smooth.width; ++x) smooth.at(x, y) = glm::vec3(x / 853.0f, y / 256.0f, 0.5f * (x + y) / 1109.0f);
    }
    cg::Image wild = cg::test::noiseImage(19, 7, 2);
    wild.at(0, 0) = glm::vec3(-1.0f, 7.0f, std::numeric_limits<float>::quiet_NaN());
    int n = 0;
    for (const cg::Image& image : {cg::test::noiseImage(37, 23, 1), flat, smooth, wild, odd}) {
        INFO("image " << n << ", " << image.width << "x" << image.height);
        const std::string slow = tempPath("fast-vs-slow-" + std::to_string(n) + ".png");
        const std::string fast = tempPath("fast-" + std::to_string(n++) + ".png");
        cg::writePng(image, slow);
        const cg::SrgbBytes bytes = cg::toSrgbBytes(image);
        cg::writePngFast(bytes, fast);
        const cg::Image a = cg::readPng(slow), b = cg::readPng(fast);
        REQUIRE(a.width == b.width);
        REQUIRE(a.height == b.height);
        CHECK(a.pixels == b.pixels);  // decoded sRGB bytes map one-to-one onto these floats
        CHECK(cg::fromSrgbBytes(bytes).pixels == cg::quantizeLikePng(image).pixels);
        CHECK(cg::fromSrgbBytes(bytes).pixels == a.pixels);
        if (image.width == 64) CHECK(readBytes(fast).size() < 1000);  // 9 KB of one colour
    }
    SECTION("its errors are writePng's") {
        const std::string folder = tempPath("fast-folder.png");
        std::filesystem::create_directories(folder);
        CHECK_THAT(cg::test::errorOf([&] { cg::writePngFast(cg::toSrgbBytes(flat), folder); }),
                   StartsWith(folder + ": cannot write: ") && Contains("directory"));
        const std::string empty = tempPath("fast-empty.png");
        CHECK_THAT(cg::test::errorOf([&] { cg::writePngFast(cg::SrgbBytes{}, empty); }),
                   StartsWith(empty + ": ") && Contains("empty image (0x0)"));
        cg::SrgbBytes broken = cg::toSrgbBytes(flat);
        broken.rgb.resize(broken.rgb.size() - 3);
        CHECK_THAT(cg::test::errorOf([&] { cg::writePngFast(broken, empty); }), Contains("holds 3071 pixels"));
        CHECK_FALSE(std::filesystem::exists(empty));
        CHECK_THROWS_AS(cg::fromSrgbBytes(broken), cg::Error);
    }
}

TEST_CASE("image: readPng hands back the file, and a plain 8-bit RGB file may stand in for writePng's", "[image][png]") {
    const std::string path = tempPath("plain.png");
    const cg::Image image = cg::test::noiseImage(9, 5, 4);
    cg::writePng(image, path);
    std::vector<unsigned char> bytes;
    const cg::Image read = cg::readPng(path, bytes);
    CHECK(bytes == readBytes(path));
    CHECK(read.pixels == cg::readPng(path).pixels);
    CHECK(cg::isPlainRgb8Png(bytes));
    // Rewriting what was read gives the file's pixels again: the copy stands in for it.
    const std::string again = tempPath("plain-again.png"), copy = tempPath("plain-copy.png");
    cg::writePng(read, again);
    cg::writePngFile(bytes, copy);
    CHECK(readBytes(copy) == bytes);
    CHECK(cg::readPng(again).pixels == cg::readPng(copy).pixels);

    // Other layouts are decoded and re-encoded instead.
    CHECK_FALSE(cg::isPlainRgb8Png(encodePng(2, 1, 2, 16, {0, 1000, 65535, 32768, 12345, 54321})));
    CHECK_FALSE(cg::isPlainRgb8Png(encodePng(3, 1, 0, 8, {0, 128, 255})));
    CHECK_FALSE(cg::isPlainRgb8Png(encodePng(1, 1, 6, 8, {255, 0, 51, 7})));
    CHECK(cg::isPlainRgb8Png(encodePng(1, 1, 2, 8, {255, 0, 51})));
    // A chunk that may change how it displays (here a gamma), and damaged or cut files.
    std::vector<unsigned char> gamma(bytes.begin(), bytes.begin() + 33);
    putChunk(gamma, "gAMA", {0, 0, 0xB1, 0x8F});
    gamma.insert(gamma.end(), bytes.begin() + 33, bytes.end());
    CHECK_FALSE(cg::isPlainRgb8Png(gamma));
    CHECK_FALSE(cg::isPlainRgb8Png(std::vector<unsigned char>(bytes.begin(), bytes.end() - 12)));
    CHECK_FALSE(cg::isPlainRgb8Png(std::vector<unsigned char>(bytes.begin(), bytes.begin() + 30)));
    CHECK_FALSE(cg::isPlainRgb8Png({}));
}

TEST_CASE("image: PNG reads 16-bit, grey, grey+alpha and RGBA files", "[image][png]") {
    SECTION("16-bit RGB keeps its precision") {
        const std::vector<std::uint16_t> samples = {0, 1000, 65535, 32768, 12345, 54321};
        const std::string path = tempPath("rgb16.png");
        writeBytes(path, encodePng(2, 1, 2, 16, samples));
        const cg::Image image = cg::readPng(path);
        REQUIRE(image.width == 2);
        REQUIRE(image.height == 1);
        for (int i = 0; i < 6; ++i) {
            const float want = cg::srgbDecode(static_cast<float>(samples[static_cast<size_t>(i)]) / 65535.0f);
            CHECK(image.at(i / 3, 0)[i % 3] == Approx(want).margin(1e-7));
        }
        // 1000/65535 lies between two 8-bit codes: only a 16-bit read gets it.
        CHECK(std::abs(cg::srgbEncode(image.at(0, 0).g) * 255.0f - 3.891f) < 0.01f);
    }
    SECTION("8-bit grey becomes grey RGB") {
        const std::string path = tempPath("grey8.png");
        writeBytes(path, encodePng(3, 1, 0, 8, {0, 128, 255}));
        const cg::Image image = cg::readPng(path);
        REQUIRE(image.width == 3);
        CHECK(image.at(0, 0) == glm::vec3(0.0f));
        CHECK(image.at(1, 0) == glm::vec3(cg::srgbDecode(128.0f / 255.0f)));
        CHECK(image.at(2, 0) == glm::vec3(1.0f));
    }
    SECTION("16-bit grey+alpha drops the alpha") {
        const std::string path = tempPath("greyalpha16.png");
        writeBytes(path, encodePng(1, 2, 4, 16, {65535, 0, 21845, 65535}));
        const cg::Image image = cg::readPng(path);
        REQUIRE(image.height == 2);
        CHECK(image.at(0, 0) == glm::vec3(1.0f));  // not premultiplied by its alpha of 0
        CHECK(image.at(0, 1).r == Approx(cg::srgbDecode(21845.0f / 65535.0f)).margin(1e-7));
    }
    SECTION("8-bit RGBA drops the alpha") {
        const std::string path = tempPath("rgba8.png");
        writeBytes(path, encodePng(1, 1, 6, 8, {255, 0, 51, 7}));
        const cg::Image image = cg::readPng(path);
        CHECK(image.at(0, 0) == glm::vec3(1.0f, 0.0f, cg::srgbDecode(51.0f / 255.0f)));
    }
}

TEST_CASE("image: PNG truncated files are errors naming the path", "[image][png]") {
    const std::string good = tempPath("truncated-source.png");
    cg::writePng(cg::test::noiseImage(64, 64, 2), good);  // noise: a large IDAT to cut into
    const std::vector<unsigned char> bytes = readBytes(good);
    REQUIRE(bytes.size() > 1000);

    SECTION("cut in half, inside IDAT") {
        const std::string path = tempPath("truncated-half.png");
        writeBytes(path, {bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() / 2)});
        const std::string message = cg::test::errorOf([&] { cg::readPng(path); });
        CHECK_THAT(message, StartsWith(path + ": "));
        CHECK_THAT(message, Contains("truncated"));
        CHECK_THAT(message, Contains("IDAT"));
        CHECK_THAT(message, Contains("regenerate"));
    }
    SECTION("IEND missing") {
        const std::string path = tempPath("truncated-noiend.png");
        writeBytes(path, {bytes.begin(), bytes.end() - 12});
        const std::string message = cg::test::errorOf([&] { cg::readPng(path); });
        CHECK_THAT(message, StartsWith(path + ": "));
        CHECK_THAT(message, Contains("truncated") && Contains("IEND"));
    }
    SECTION("cut inside a chunk header") {
        const std::string path = tempPath("truncated-header.png");
        writeBytes(path, {bytes.begin(), bytes.begin() + 8 + 25 + 3});  // signature, IHDR, 3 bytes
        CHECK_THAT(cg::test::errorOf([&] { cg::readPng(path); }), StartsWith(path + ": ") && Contains("truncated or corrupt at byte 33"));
    }
    SECTION("cut inside the signature") {
        const std::string path = tempPath("truncated-signature.png");
        writeBytes(path, {bytes.begin(), bytes.begin() + 5});
        CHECK_THAT(cg::test::errorOf([&] { cg::readPng(path); }), StartsWith(path + ": ") && Contains("truncated"));
    }
}

TEST_CASE("image: PNG corrupt chunks are errors naming the byte", "[image][png]") {
    const std::string good = tempPath("corrupt-source.png");
    cg::writePng(cg::test::noiseImage(16, 16, 3), good);
    std::vector<unsigned char> bytes = readBytes(good);

    SECTION("a flipped bit in the image data fails the CRC") {
        bytes[bytes.size() / 2] ^= 0x10;
        const std::string path = tempPath("corrupt-bit.png");
        writeBytes(path, bytes);
        CHECK_THAT(cg::test::errorOf([&] { cg::readPng(path); }), StartsWith(path + ": ") && Contains("corrupt") && Contains("CRC"));
    }
    SECTION("a chunk length pointing past the end") {
        bytes[8 + 25 + 0] = 0x7F;  // the first byte of the chunk after IHDR's length
        const std::string path = tempPath("corrupt-length.png");
        writeBytes(path, bytes);
        CHECK_THAT(cg::test::errorOf([&] { cg::readPng(path); }), StartsWith(path + ": ") && Contains("at byte 33"));
    }
    SECTION("a chunk type that is not four letters") {
        bytes[8 + 4] = '1';  // IHDR -> 1HDR
        const std::string path = tempPath("corrupt-type.png");
        writeBytes(path, bytes);
        CHECK_THAT(cg::test::errorOf([&] { cg::readPng(path); }), StartsWith(path + ": ") && Contains("at byte 8"));
    }
}

TEST_CASE("image: PNG every truncation and every damaged byte is an error, never a crash", "[image][png]") {
    const std::string good = tempPath("fuzz-source.png");
    cg::writePng(cg::test::noiseImage(6, 5, 4), good);
    const std::vector<unsigned char> bytes = readBytes(good);
    const std::string path = tempPath("fuzz.png");
    int errors = 0;
    for (size_t length = 0; length < bytes.size(); ++length) {
        writeBytes(path, {bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(length)});
        CHECK_THAT(cg::test::errorOf([&] { cg::readPng(path); }), StartsWith(path + ": "));
        ++errors;
    }
    // The signature, the chunk structure and the CRCs cover every byte of the file.
    for (size_t i = 0; i < bytes.size(); ++i) {
        std::vector<unsigned char> damaged = bytes;
        damaged[i] ^= 0x5A;
        writeBytes(path, damaged);
        CHECK_THAT(cg::test::errorOf([&] { cg::readPng(path); }), StartsWith(path + ": "));
        ++errors;
    }
    CHECK(errors == static_cast<int>(2 * bytes.size()));
}

TEST_CASE("image: PNG empty, non-PNG, missing and directory paths are errors", "[image][png]") {
    SECTION("zero bytes") {
        const std::string path = tempPath("empty.png");
        writeBytes(path, {});
        CHECK_THAT(cg::test::errorOf([&] { cg::readPng(path); }), StartsWith(path + ": ") && Contains("empty (0 bytes)"));
    }
    SECTION("a JPEG renamed .png") {
        const std::string path = tempPath("photo.png");
        writeBytes(path, {0xFF, 0xD8, 0xFF, 0xE0, 0x00, 0x10, 'J', 'F', 'I', 'F', 0x00, 0x01});
        const std::string message = cg::test::errorOf([&] { cg::readPng(path); });
        CHECK_THAT(message, StartsWith(path + ": not a PNG file"));
        CHECK_THAT(message, Contains("JPEG"));
    }
    SECTION("a text file") {
        const std::string path = tempPath("notes.png");
        writeBytes(path, {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd', '\n'});
        CHECK_THAT(cg::test::errorOf([&] { cg::readPng(path); }), StartsWith(path + ": not a PNG file"));
    }
    SECTION("a missing file") {
        const std::string path = tempPath("missing.png");
        CHECK_THAT(cg::test::errorOf([&] { cg::readPng(path); }),
                   StartsWith(path + ": cannot read: file does not exist"));
    }
    SECTION("a directory") {
        const std::string path = tempPath("folder.png");
        std::filesystem::create_directories(path);
        CHECK_THAT(cg::test::errorOf([&] { cg::readPng(path); }), StartsWith(path + ": ") && Contains("directory"));
    }
}

TEST_CASE("image: PNG readPng checks an expected size", "[image][png]") {
    const std::string path = tempPath("sized.png");
    cg::writePng(cg::Image(8, 4, glm::vec3(0.5f)), path);
    CHECK(cg::readPng(path, 8, 4).pixels.size() == 32);
    const std::string message = cg::test::errorOf([&] { cg::readPng(path, 16, 16); });
    CHECK(message == path + ": is 8x4, expected 16x16; regenerate the references with `cg-grade bless`");
}

TEST_CASE("image: PNG writePng errors name the path and the reason", "[image][png]") {
    SECTION("a folder that does not exist") {
        const std::string path = tempPath("no-such-folder") + "/out.png";
        const std::string message = cg::test::errorOf([&] { cg::writePng(cg::Image(2, 2), path); });
        CHECK_THAT(message, StartsWith(path + ": cannot write: "));
        CHECK_THAT(message, Contains("No such file or directory"));
    }
    SECTION("a directory") {
        const std::string path = tempPath("write-folder.png");
        std::filesystem::create_directories(path);
        CHECK_THAT(cg::test::errorOf([&] { cg::writePng(cg::Image(2, 2), path); }),
                   StartsWith(path + ": cannot write: ") && Contains("directory"));
    }
    SECTION("an empty image") {
        const std::string path = tempPath("empty-image.png");
        CHECK_THAT(cg::test::errorOf([&] { cg::writePng(cg::Image(), path); }), StartsWith(path + ": ") && Contains("empty image (0x0)"));
        CHECK_FALSE(std::filesystem::exists(path));
    }
    SECTION("an image whose pixels do not match its size") {
        cg::Image broken(4, 4);
        broken.pixels.pop_back();
        const std::string path = tempPath("broken-image.png");
        CHECK_THAT(cg::test::errorOf([&] { cg::writePng(broken, path); }), StartsWith(path + ": ") && Contains("holds 15 pixels"));
    }
}
