#include "cg/image.h"

#include "cg/error.h"

#include <stb_image.h>
#include <stb_image_write.h>
#include <zlib.h>
// No STB_IMAGE_IMPLEMENTATION / STB_IMAGE_WRITE_IMPLEMENTATION here: Debian's libstb
// (pkg-config stb: libstb.so.0 from libstb0, or libstb.a) holds the compiled code.

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

namespace cg {

Image::Image(int w, int h, glm::vec3 fill) {
    if (w < 0 || h < 0) {
        throw Error("cg::Image: size " + std::to_string(w) + "x" + std::to_string(h) +
                    " is negative; pass the width and height of the image to create");
    }
    width = w;
    height = h;
    pixels.assign(static_cast<size_t>(w) * static_cast<size_t>(h), fill);
}

void Image::flipVertical() {
    const size_t rowLength = static_cast<size_t>(width);
    for (int top = 0, bottom = height - 1; top < bottom; ++top, --bottom) {
        std::swap_ranges(pixels.begin() + static_cast<std::ptrdiff_t>(top * rowLength),
                         pixels.begin() + static_cast<std::ptrdiff_t>((top + 1) * rowLength),
                         pixels.begin() + static_cast<std::ptrdiff_t>(bottom * rowLength));
    }
}

// ---------------------------------------------------------------------------------
// sRGB transfer function, IEC 61966-2-1:1999 (equations 5 and 6 there): a linear
// segment of slope 12.92 near black, joined at linear 0.0031308 / encoded 0.04045 to
// an offset 2.4 power. The two pieces meet to within 1e-7, the standard's rounding.

namespace {
constexpr float kLinearKnee = 0.0031308f;   // linear value where the curve turns
constexpr float kEncodedKnee = 0.04045f;    // the same point, encoded
constexpr float kLinearSlope = 12.92f;
constexpr float kGamma = 2.4f;
constexpr float kOffset = 0.055f;           // a = 0.055 in the standard
}  // namespace

float srgbEncode(float linear) {
    // `!(linear > 0)` is also true for NaN: a NaN from a broken shader becomes black
    // instead of poisoning every sum it later enters. Negative light does not exist.
    if (!(linear > 0.0f)) return 0.0f;
    if (linear <= kLinearKnee) return kLinearSlope * linear;
    return (1.0f + kOffset) * std::pow(linear, 1.0f / kGamma) - kOffset;
}

float srgbDecode(float encoded) {
    if (!(encoded > 0.0f)) return 0.0f;  // as srgbEncode: negative and NaN give black
    if (encoded <= kEncodedKnee) return encoded / kLinearSlope;
    return std::pow((encoded + kOffset) / (1.0f + kOffset), kGamma);
}

glm::vec3 srgbEncode(glm::vec3 linear) {
    return {srgbEncode(linear.r), srgbEncode(linear.g), srgbEncode(linear.b)};
}

glm::vec3 srgbDecode(glm::vec3 encoded) {
    return {srgbDecode(encoded.r), srgbDecode(encoded.g), srgbDecode(encoded.b)};
}

// ---------------------------------------------------------------------------------
// Writing.

namespace {

std::string sizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// The PNG signature, PNG specification (ISO/IEC 15948:2003) section 5.2.
constexpr std::array<unsigned char, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};

// CRC-32 as PNG uses it (specification section 5.5 and its Annex D): the reflected
// polynomial 0xEDB88320, initial value and final xor 0xFFFFFFFF.
std::uint32_t crc32(const unsigned char* data, size_t size) {
    static const std::array<std::uint32_t, 256> table = [] {
        std::array<std::uint32_t, 256> t{};
        for (std::uint32_t n = 0; n < 256; ++n) {
            std::uint32_t c = n;
            for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[n] = c;
        }
        return t;
    }();
    std::uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < size; ++i) c = table[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

// One 8-bit sRGB sample: encode, clamp to [0, 1] (a PNG holds no HDR), round to
// nearest, so that reading it back is off by at most half a step.
unsigned char toByte(float linear) {
    const float encoded = std::clamp(srgbEncode(linear), 0.0f, 1.0f);
    return static_cast<unsigned char>(std::lround(encoded * 255.0f));
}

// The linear value of an 8-bit sRGB sample: 256 possible values, each decoded once.
float fromByte(unsigned char byte) {
    static const std::array<float, 256> decoded = [] {
        std::array<float, 256> t{};
        for (int v = 0; v < 256; ++v) t[static_cast<size_t>(v)] = srgbDecode(static_cast<float>(v) / 255.0f);
        return t;
    }();
    return decoded[byte];
}

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

struct WriteTarget {
    std::FILE* file;
    int error;  // errno of the first failed write, 0 while all is well
};

void writeToFile(void* context, void* data, int size) {
    auto* target = static_cast<WriteTarget*>(context);
    if (target->error || size <= 0) return;
    if (std::fwrite(data, 1, static_cast<size_t>(size), target->file) != static_cast<size_t>(size))
        target->error = errno ? errno : EIO;
}

void checkWritable(const std::string& path, int width, int height, size_t values, size_t perPixel) {
    if (width <= 0 || height <= 0 || values == 0) {
        fail(path, 0, "cannot write an empty image (" + sizeText(width, height) +
                          "); render or load something before saving it");
    }
    const size_t count = static_cast<size_t>(width) * static_cast<size_t>(height);
    if (values != count * perPixel) {
        fail(path, 0, "cannot write: the image says it is " + sizeText(width, height) + " but holds " +
                          std::to_string(values / perPixel) + " pixels; construct it with cg::Image(width, height)");
    }
}

// We open the file ourselves (stbi_write_png would too, but would hide errno): the
// message can then say *why* it failed, e.g. a missing folder.
File openForWriting(const std::string& path) {
    errno = 0;
    File file(std::fopen(path.c_str(), "wb"));
    if (!file) {
        const int err = errno;
        std::string why = err ? std::strerror(err) : "unknown error";
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec)) why = "it is a directory";
        fail(path, 0, "cannot write: " + why +
                          "; check that the folder exists and is writable, and that the path names a file");
    }
    return file;
}

// Flushes and closes; on any failure removes the file (a half-written PNG would later
// read as "truncated") and throws.
void finishWriting(const std::string& path, File file, WriteTarget& target, bool encoded) {
    if (!target.error && std::fflush(file.get()) != 0) target.error = errno ? errno : EIO;
    if (std::fclose(file.release()) != 0 && !target.error) target.error = errno ? errno : EIO;
    if (!encoded || target.error) {
        std::error_code ec;
        std::filesystem::remove(path, ec);
        fail(path, 0, std::string("cannot write: ") + (encoded ? std::strerror(target.error) : "PNG encoding failed") +
                          "; check the free disk space and the folder's permissions");
    }
}

}  // namespace

SrgbBytes toSrgbBytes(const Image& image) {
    SrgbBytes out{image.width, image.height, std::vector<unsigned char>(image.pixels.size() * 3)};
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        out.rgb[3 * i + 0] = toByte(image.pixels[i].r);
        out.rgb[3 * i + 1] = toByte(image.pixels[i].g);
        out.rgb[3 * i + 2] = toByte(image.pixels[i].b);
    }
    return out;
}

Image fromSrgbBytes(const SrgbBytes& bytes) {
    if (bytes.width < 0 || bytes.height < 0 ||
        bytes.rgb.size() != 3 * static_cast<size_t>(bytes.width) * static_cast<size_t>(bytes.height)) {
        throw Error("cg::fromSrgbBytes: " + std::to_string(bytes.rgb.size()) + " bytes are not 3 a pixel of " +
                    sizeText(bytes.width, bytes.height));
    }
    Image image(bytes.width, bytes.height);
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        image.pixels[i] = glm::vec3(fromByte(bytes.rgb[3 * i]), fromByte(bytes.rgb[3 * i + 1]), fromByte(bytes.rgb[3 * i + 2]));
    }
    return image;
}

void writePng(const Image& image, const std::string& path) {
    checkWritable(path, image.width, image.height, image.pixels.size(), 1);
    const SrgbBytes bytes = toSrgbBytes(image);
    File file = openForWriting(path);
    WriteTarget target{file.get(), 0};
    const int ok = stbi_write_png_to_func(writeToFile, &target, image.width, image.height, 3, bytes.rgb.data(),
                                          image.width * 3);
    finishWriting(path, std::move(file), target, ok != 0);
}

namespace {

void appendBigEndian32(std::vector<unsigned char>& out, std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<unsigned char>(v >> shift));
}

void appendChunk(std::vector<unsigned char>& out, const char* type, const unsigned char* data, size_t size) {
    appendBigEndian32(out, static_cast<std::uint32_t>(size));
    const size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data, data + size);
    appendBigEndian32(out, crc32(out.data() + start, 4 + size));
}

// One row through PNG's filter `type` (specification section 9.2): 0 none, 1 sub,
// 2 up, 3 average, 4 Paeth; `above` is the previous row unfiltered (zeros for the
// first). Returns the sum of the output's absolute values read as signed bytes, the
// specification's suggested heuristic for choosing a row's filter (stb's too). One loop
// per filter, the first pixel apart: no branch per byte.
long filterRow(int type, const unsigned char* row, const unsigned char* above, size_t length, unsigned char* out) {
    constexpr size_t kBpp = 3;
    auto paeth = [](int a, int b, int c) {
        const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
        return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
    };
    const size_t head = std::min(kBpp, length);
    switch (type) {
        case 0: std::memcpy(out, row, length); break;
        case 1:
            std::memcpy(out, row, head);
            for (size_t i = kBpp; i < length; ++i) out[i] = static_cast<unsigned char>(row[i] - row[i - kBpp]);
            break;
        case 2:
            for (size_t i = 0; i < length; ++i) out[i] = static_cast<unsigned char>(row[i] - above[i]);
            break;
        case 3:
            for (size_t i = 0; i < head; ++i) out[i] = static_cast<unsigned char>(row[i] - (above[i] >> 1));
            for (size_t i = kBpp; i < length; ++i) out[i] = static_cast<unsigned char>(row[i] - ((row[i - kBpp] + above[i]) >> 1));
            break;
        default:
            for (size_t i = 0; i < head; ++i) out[i] = static_cast<unsigned char>(row[i] - above[i]);  // Paeth(0, b, 0) = b
            for (size_t i = kBpp; i < length; ++i) {
                out[i] = static_cast<unsigned char>(row[i] - paeth(row[i - kBpp], above[i], above[i - kBpp]));
            }
            break;
    }
    long cost = 0;
    for (size_t i = 0; i < length; ++i) cost += std::abs(static_cast<int>(static_cast<signed char>(out[i])));
    return cost;
}

}  // namespace

void writePngFast(const SrgbBytes& image, const std::string& path) {
    checkWritable(path, image.width, image.height, image.rgb.size(), 3);
    // Each row with the filter whose output has the least sum of absolute values, read
    // as signed bytes: the specification's suggested heuristic, and stb's.
    const size_t length = 3 * static_cast<size_t>(image.width), height = static_cast<size_t>(image.height);
    std::vector<unsigned char> filtered((length + 1) * height), candidate(5 * length);
    const std::vector<unsigned char> zeros(length, 0);
    for (size_t y = 0; y < height; ++y) {
        const unsigned char* row = image.rgb.data() + y * length;
        const unsigned char* above = y ? row - length : zeros.data();
        int best = 0;
        long bestCost = -1;
        for (int type = 0; type < 5; ++type) {
            const long cost = filterRow(type, row, above, length, candidate.data() + static_cast<size_t>(type) * length);
            if (bestCost < 0 || cost < bestCost) {
                bestCost = cost;
                best = type;
            }
        }
        unsigned char* line = filtered.data() + y * (length + 1);
        line[0] = static_cast<unsigned char>(best);
        std::memcpy(line + 1, candidate.data() + static_cast<size_t>(best) * length, length);
    }
    // Run-length deflate: matches at distance 1 only, which is what filtered renders
    // mostly offer (flat backgrounds, smooth gradients), at a fraction of a full
    // match search's time.
    z_stream z{};
    bool encoded = deflateInit2(&z, 6, Z_DEFLATED, 15, 9, Z_RLE) == Z_OK;
    std::vector<unsigned char> idat(encoded ? deflateBound(&z, static_cast<uLong>(filtered.size())) : 0);
    if (encoded) {
        z.next_in = filtered.data();
        z.avail_in = static_cast<uInt>(filtered.size());
        z.next_out = idat.data();
        z.avail_out = static_cast<uInt>(idat.size());
        encoded = deflate(&z, Z_FINISH) == Z_STREAM_END;
        idat.resize(z.total_out);
        deflateEnd(&z);
    }
    std::vector<unsigned char> png(kPngSignature.begin(), kPngSignature.end());
    if (encoded) {
        std::vector<unsigned char> header;
        appendBigEndian32(header, static_cast<std::uint32_t>(image.width));
        appendBigEndian32(header, static_cast<std::uint32_t>(image.height));
        header.insert(header.end(), {8, 2, 0, 0, 0});  // 8-bit RGB, deflate, adaptive filters, not interlaced
        appendChunk(png, "IHDR", header.data(), header.size());
        appendChunk(png, "IDAT", idat.data(), idat.size());
        appendChunk(png, "IEND", nullptr, 0);
    }
    File file = openForWriting(path);
    WriteTarget target{file.get(), 0};
    if (encoded) writeToFile(&target, png.data(), static_cast<int>(png.size()));
    finishWriting(path, std::move(file), target, encoded);
}

// ---------------------------------------------------------------------------------
// Reading.

namespace {

std::uint32_t readBigEndian32(const unsigned char* p) {
    return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
           std::uint32_t(p[3]);
}

std::string hexBytes(const std::vector<unsigned char>& bytes, size_t n) {
    static const char* digits = "0123456789ABCDEF";
    std::string out;
    for (size_t i = 0; i < std::min(n, bytes.size()); ++i) {
        if (i) out += ' ';
        out += digits[bytes[i] >> 4];
        out += digits[bytes[i] & 15];
    }
    return out;
}

// What the first bytes say the file is, for the "not a PNG" message.
std::string guessFormat(const std::vector<unsigned char>& b) {
    auto starts = [&](std::initializer_list<int> sig) {
        if (b.size() < sig.size()) return false;
        size_t i = 0;
        for (int s : sig)
            if (b[i++] != s) return false;
        return true;
    };
    if (starts({0xFF, 0xD8, 0xFF})) return "JPEG";
    if (starts({'G', 'I', 'F', '8'})) return "GIF";
    if (starts({'B', 'M'})) return "BMP";
    if (starts({'R', 'I', 'F', 'F'})) return "RIFF (WebP?)";
    if (starts({'v', '/', '1', 0x01})) return "OpenEXR";
    if (starts({'I', 'I', '*', 0}) || starts({'M', 'M', 0, '*'})) return "TIFF";
    if (starts({'P', '3'}) || starts({'P', '6'})) return "PPM";
    if (starts({'#', '?'})) return "Radiance HDR";
    if (starts({'v', 'e', 'r', 's'})) return "a Git LFS pointer (run `git lfs pull`)";
    return "";
}

std::vector<unsigned char> readWholeFile(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (!fs::exists(status)) {
        std::string where;
        if (fs::path(path).is_relative()) {
            std::error_code cwdError;
            const fs::path cwd = fs::current_path(cwdError);
            if (!cwdError) where = " (relative to the working directory " + cwd.string() + ")";
        }
        fail(path, 0, "cannot read: file does not exist" + where);
    }
    if (fs::is_directory(status)) fail(path, 0, "cannot read: it is a directory, not a PNG file");

    errno = 0;
    File file(std::fopen(path.c_str(), "rb"));
    if (!file) {
        const int err = errno;
        fail(path, 0, std::string("cannot read: ") + (err ? std::strerror(err) : "unknown error") +
                          "; check the file's permissions");
    }
    std::vector<unsigned char> bytes;
    unsigned char buffer[1 << 16];
    size_t got = 0;
    while ((got = std::fread(buffer, 1, sizeof buffer, file.get())) > 0)
        bytes.insert(bytes.end(), buffer, buffer + got);
    if (std::ferror(file.get()))
        fail(path, 0, std::string("cannot read: ") + std::strerror(errno) + "; check the file's permissions");
    return bytes;
}

// What to do about a damaged file where it is a grader reference, as they mostly are.
const std::string kReferenceHint = " (a grader reference: run `cg-grade bless`)";

// Deflate's largest expansion: a 258-byte match in two 1-bit codes, 1032:1 (RFC 1951).
constexpr double kMaxDeflateRatio = 1032.0;

// stb_image does not check CRCs and, for a file cut inside IDAT, may hand back the rows
// it could decode with garbage after them. So we walk the chunk list first (PNG
// specification section 5.3: 4-byte big-endian length, 4-byte type, data, 4-byte CRC
// over type and data) and insist on IHDR first and IEND last.
void checkPngStructure(const std::string& path, const std::vector<unsigned char>& b) {
    const std::string damaged = "; the file is incomplete or damaged, regenerate it" + kReferenceHint;
    auto at = [&](size_t pos, const std::string& what) {
        fail(path, 0, "truncated or corrupt at byte " + std::to_string(pos) + ": " + what + damaged);
    };

    size_t pos = kPngSignature.size();
    bool first = true;
    double compressedBytes = 0.0;  // of all IDAT chunks
    while (true) {
        if (pos == b.size()) at(pos, "the file ends before the IEND chunk (truncated)");
        if (b.size() - pos < 8) at(pos, "the file ends inside a chunk header (truncated)");
        const std::uint32_t length = readBigEndian32(&b[pos]);
        const unsigned char* type = &b[pos + 4];
        const std::string typeName(reinterpret_cast<const char*>(type), 4);
        for (int i = 0; i < 4; ++i) {
            // Chunk types are four ASCII letters (section 5.4).
            const bool letter = (type[i] >= 'A' && type[i] <= 'Z') || (type[i] >= 'a' && type[i] <= 'z');
            if (!letter) at(pos, "invalid chunk type (not four letters)");
        }
        if (length > 0x7FFFFFFFu) at(pos, "chunk '" + typeName + "' has an impossible length");
        if (first && typeName != "IHDR") at(pos, "the first chunk is '" + typeName + "', not IHDR");
        first = false;
        const size_t total = 12 + static_cast<size_t>(length);
        if (b.size() - pos < total) {
            at(pos, "chunk '" + typeName + "' of " + std::to_string(length) + " bytes runs past the end of the " +
                        std::to_string(b.size()) + "-byte file (truncated)");
        }
        const std::uint32_t stored = readBigEndian32(&b[pos + 8 + length]);
        if (crc32(type, 4 + static_cast<size_t>(length)) != stored)
            at(pos, "chunk '" + typeName + "' fails its CRC check (corrupt)");
        if (typeName == "IDAT") compressedBytes += static_cast<double>(length);
        pos += total;
        if (typeName == "IEND") break;  // bytes after IEND are ignored, as decoders do
    }

    // stb_image allocates the whole image (and a guess at the inflated data) before it
    // inflates a byte: a 100-byte file that claims 16000 x 16000 pixels asked for 2 GB
    // (found by tests/fuzz/fuzz_png). The pixels take at least width x height x bits /
    // 8 bytes, and the IDAT data can hold at most 1032 times its size.
    const size_t ihdr = kPngSignature.size() + 8;
    if (readBigEndian32(&b[kPngSignature.size()]) < 13) at(kPngSignature.size(), "the IHDR chunk is too short");
    const std::uint32_t width = readBigEndian32(&b[ihdr]);
    const std::uint32_t height = readBigEndian32(&b[ihdr + 4]);
    const int depth = b[ihdr + 8];
    const int colourType = b[ihdr + 9];
    const int channels = colourType == 0 ? 1 : colourType == 2 ? 3 : colourType == 3 ? 1 : colourType == 4 ? 2 : 4;
    const double pixelBytes = static_cast<double>(width) * static_cast<double>(height) * channels * depth / 8.0;
    if (pixelBytes > kMaxDeflateRatio * compressedBytes + 1024.0) {
        fail(path, 0, "truncated or corrupt: the header says " + std::to_string(width) + "x" + std::to_string(height) +
                          " pixels, more than its " + std::to_string(static_cast<long long>(compressedBytes)) +
                          " bytes of image data (IDAT) can hold" + damaged);
    }
}

// The image of a PNG file's bytes, read from `path` (named in the messages).
Image decodePng(const std::string& path, const std::vector<unsigned char>& bytes) {
    if (bytes.empty())
        fail(path, 0, "not a PNG file: it is empty (0 bytes), probably an interrupted write; regenerate it");

    const size_t sigLength = std::min(bytes.size(), kPngSignature.size());
    if (!std::equal(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(sigLength), kPngSignature.begin())) {
        const std::string format = guessFormat(bytes);
        fail(path, 0, "not a PNG file: it starts with " + hexBytes(bytes, 8) +
                          (format.empty() ? std::string() : " (" + format + ")") +
                          " instead of the PNG signature 89 50 4E 47 0D 0A 1A 0A; save or convert it as PNG" +
                          kReferenceHint);
    }
    if (bytes.size() < kPngSignature.size()) {
        fail(path, 0, "truncated or corrupt at byte " + std::to_string(bytes.size()) +
                          ": the file ends inside the PNG signature; regenerate it" + kReferenceHint);
    }
    checkPngStructure(path, bytes);

    if (bytes.size() > static_cast<size_t>(INT32_MAX)) fail(path, 0, "PNG file too large (over 2 GiB)");
    const auto* data = bytes.data();
    const int size = static_cast<int>(bytes.size());
    int w = 0, h = 0, channels = 0;
    if (!stbi_info_from_memory(data, size, &w, &h, &channels)) {
        fail(path, 0, std::string("not a PNG file (or truncated): ") + stbi_failure_reason() +
                          "; regenerate it or convert it to an 8- or 16-bit PNG");
    }

    const bool sixteen = stbi_is_16_bit_from_memory(data, size) != 0;
    void* raw = sixteen ? static_cast<void*>(stbi_load_16_from_memory(data, size, &w, &h, &channels, 0))
                        : static_cast<void*>(stbi_load_from_memory(data, size, &w, &h, &channels, 0));
    if (!raw) {
        fail(path, 0, std::string("not a PNG file (or truncated): ") + stbi_failure_reason() +
                          "; regenerate it or convert it to an 8- or 16-bit PNG");
    }
    std::unique_ptr<void, void (*)(void*)> owner(raw, stbi_image_free);
    if (channels < 1 || channels > 4 || w <= 0 || h <= 0)
        fail(path, 0, "unsupported PNG layout (" + std::to_string(channels) + " channels)");

    // Grey (1) and grey+alpha (2) repeat their grey value; RGB(A) (3, 4) take the
    // first three. Alpha is dropped: renders and references are opaque.
    const int stride = channels;
    const int green = channels >= 3 ? 1 : 0;
    const int blue = channels >= 3 ? 2 : 0;
    Image image(w, h);
    const size_t count = image.pixels.size();
    if (sixteen) {
        const auto* s = static_cast<const unsigned short*>(raw);
        for (size_t i = 0; i < count; ++i) {
            const unsigned short* p = s + i * static_cast<size_t>(stride);
            image.pixels[i] = srgbDecode(glm::vec3(p[0], p[green], p[blue]) / 65535.0f);
        }
    } else {
        const auto* s = static_cast<const unsigned char*>(raw);
        for (size_t i = 0; i < count; ++i) {
            const unsigned char* p = s + i * static_cast<size_t>(stride);
            image.pixels[i] = glm::vec3(fromByte(p[0]), fromByte(p[green]), fromByte(p[blue]));
        }
    }
    return image;
}

}  // namespace

Image readPng(const std::string& path) { return decodePng(path, readWholeFile(path)); }

Image readPng(const std::string& path, std::vector<unsigned char>& fileBytes) {
    fileBytes = readWholeFile(path);
    return decodePng(path, fileBytes);
}

void writePngFile(const std::vector<unsigned char>& fileBytes, const std::string& path) {
    File file = openForWriting(path);
    WriteTarget target{file.get(), 0};
    writeToFile(&target, const_cast<unsigned char*>(fileBytes.data()), static_cast<int>(fileBytes.size()));
    finishWriting(path, std::move(file), target, fileBytes.size() <= static_cast<size_t>(INT32_MAX));
}

bool isPlainRgb8Png(const std::vector<unsigned char>& b) {
    // Every byte survives fromByte and then toByte: else writePng would change pixels.
    static const bool bytesRoundTrip = [] {
        for (int v = 0; v < 256; ++v) {
            if (toByte(fromByte(static_cast<unsigned char>(v))) != v) return false;
        }
        return true;
    }();
    if (!bytesRoundTrip || b.size() < kPngSignature.size() + 25 ||
        !std::equal(kPngSignature.begin(), kPngSignature.end(), b.begin())) {
        return false;
    }
    size_t pos = kPngSignature.size();
    bool first = true;
    while (b.size() - pos >= 12) {
        const std::uint32_t length = readBigEndian32(&b[pos]);
        const std::string type(reinterpret_cast<const char*>(&b[pos + 4]), 4);
        if (length > b.size() - pos - 12) return false;
        if (first) {
            // 8-bit truecolour (colour type 2), deflate, adaptive filtering.
            if (type != "IHDR" || length != 13 || b[pos + 16] != 8 || b[pos + 17] != 2 || b[pos + 18] != 0 ||
                b[pos + 19] != 0) {
                return false;
            }
            first = false;
        } else if (type == "IEND") {
            return true;
        } else if (type != "IDAT") {
            return false;
        }
        pos += 12 + static_cast<size_t>(length);
    }
    return false;
}

Image quantizeLikePng(const Image& image) {
    Image out = image;
    for (glm::vec3& p : out.pixels) p = glm::vec3(fromByte(toByte(p.r)), fromByte(toByte(p.g)), fromByte(toByte(p.b)));
    return out;
}

Image readPng(const std::string& path, int width, int height) {
    Image image = readPng(path);
    if (image.width != width || image.height != height) {
        fail(path, 0, "is " + sizeText(image.width, image.height) + ", expected " + sizeText(width, height) +
                          "; regenerate the references with `cg-grade bless`");
    }
    return image;
}

}  // namespace cg
