#pragma once
// Images in linear float RGB, the space shading happens in. PNG files hold 8-bit sRGB
// (IEC 61966-2-1), the space screens and people look at; the conversion happens only
// at the file boundary.
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace cg {

struct Image {
    int width = 0;
    int height = 0;
    std::vector<glm::vec3> pixels;  // row-major, row 0 at the top

    Image() = default;
    Image(int w, int h, glm::vec3 fill = glm::vec3(0.0f));

    glm::vec3& at(int x, int y) { return pixels[static_cast<size_t>(y) * width + x]; }
    const glm::vec3& at(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
    bool empty() const { return pixels.empty(); }

    // GL reads back with row 0 at the bottom; this turns such an image upright.
    void flipVertical();
};

// The sRGB transfer function (piecewise: linear below 0.0031308, else a 2.4 power).
float srgbEncode(float linear);
float srgbDecode(float encoded);
glm::vec3 srgbEncode(glm::vec3 linear);
glm::vec3 srgbDecode(glm::vec3 encoded);

// Writes 8-bit sRGB RGB; values are clamped to [0, 1] after encoding. Throws
// cg::Error naming the path when the file cannot be written.
void writePng(const Image& image, const std::string& path);

// The image as writePng and then readPng would give it back (8-bit sRGB, clamped):
// what a render is compared as, against a reference stored as PNG.
Image quantizeLikePng(const Image& image);

// An image as an 8-bit RGB PNG holds it: sRGB bytes, 3 a pixel, row-major. Encoding
// once and keeping the bytes spares the 2.4 powers of each later use (the grader writes,
// compares and explains the same render).
struct SrgbBytes {
    int width = 0;
    int height = 0;
    std::vector<unsigned char> rgb;
};
// writePng's bytes of the image, and readPng's image of such bytes:
// fromSrgbBytes(toSrgbBytes(image)) is quantizeLikePng(image), exactly.
SrgbBytes toSrgbBytes(const Image& image);
Image fromSrgbBytes(const SrgbBytes& bytes);

// A PNG of the bytes that decodes to exactly what writePng's would, encoded about five
// times faster and mostly smaller (zlib's run-length deflate instead of stb's): for
// files that are only looked at, such as the grader's report images. References stay
// with writePng: their exact bytes are hashed (grader/references/*.suspects.json).
// Throws cg::Error naming the path, as writePng does.
void writePngFast(const SrgbBytes& image, const std::string& path);

// Reads as readPng does, and also hands back the file's bytes.
Image readPng(const std::string& path, std::vector<unsigned char>& fileBytes);
// Writes a PNG file's bytes as they are; throws cg::Error naming the path, as writePng.
void writePngFile(const std::vector<unsigned char>& fileBytes, const std::string& path);

// Whether writePng of readPng's image of this file would hold the file's very pixels:
// an 8-bit RGB PNG with no chunk that changes how it displays (only IHDR, IDAT, IEND).
// Then a copy of the file stands in for re-encoding it.
bool isPlainRgb8Png(const std::vector<unsigned char>& fileBytes);

// Reads an 8- or 16-bit PNG (grey, grey+alpha, RGB or RGBA; alpha is dropped) and
// decodes sRGB to linear. Throws cg::Error naming the path and the reason for a
// missing, unreadable, truncated or non-PNG file.
Image readPng(const std::string& path);

// As above, and also throws when the size differs from width x height
// ("grader/references/x.png: is 128x128, expected 256x256; run `cg-grade bless`").
Image readPng(const std::string& path, int width, int height);

}  // namespace cg
