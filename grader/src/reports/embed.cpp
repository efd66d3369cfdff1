#include "reports/embed.h"
#include "common/text.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace cg::grader {

std::string Embedder::image(const std::string& relative, const std::string& alt) {
    std::string why;
    const std::string uri = dataUri(relative, why);
    if (uri.empty()) {
        return "<div class=\"missing\">" + htmlEscape(relative.empty() ? why : relative + ": " + why) + "</div>";
    }
    std::string tag = "<img src=\"" + uri + "\" alt=\"" + htmlEscape(alt) + "\"";
    if (width_ > 0 && height_ > 0) {
        tag += " width=\"" + std::to_string(width_) + "\" height=\"" + std::to_string(height_) + "\"";
    }
    return tag + ">";
}

std::string Embedder::dataUri(const std::string& relative, std::string& why) {
    width_ = height_ = 0;
    const fs::path path(relative);
    if (relative.empty()) {
        why = "no image";
        return {};
    }
    // Paths come from the grader, relative to the report folder; nothing else is read.
    if (path.is_absolute() || std::any_of(path.begin(), path.end(), [](const fs::path& p) { return p == ".."; })) {
        why = "not a path inside the report folder";
        return {};
    }
    const std::string extension = path.extension().string();
    const char* mime = extension == ".png" ? "image/png" : extension == ".svg" ? "image/svg+xml" : nullptr;
    if (!mime) {
        why = "not a PNG or SVG file";
        return {};
    }
    const fs::path full = fs::path(dir_) / path;
    std::error_code error;
    const uintmax_t size = fs::file_size(full, error);
    if (error) {
        why = "missing";
        return {};
    }
    if (size > limits_.maxImageBytes) {
        why = "too large to embed (" + std::to_string(size / 1024) + " KB); it is in the report folder";
        return {};
    }
    if (used_ + size > limits_.maxEmbeddedBytes) {
        why = "not embedded: the report is at its size limit; it is in the report folder";
        return {};
    }
    std::ifstream in(full, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const std::string data = bytes.str();
    if (!in || data.size() != size) {
        why = "unreadable";
        return {};
    }
    if (extension == ".png") {
        if (data.size() < 24 || data.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) {
            why = "not a PNG file";
            return {};
        }
        auto be32 = [&](size_t at) {
            return (static_cast<uint32_t>(static_cast<unsigned char>(data[at])) << 24) |
                   (static_cast<uint32_t>(static_cast<unsigned char>(data[at + 1])) << 16) |
                   (static_cast<uint32_t>(static_cast<unsigned char>(data[at + 2])) << 8) |
                   static_cast<uint32_t>(static_cast<unsigned char>(data[at + 3]));
        };
        const uint32_t w = be32(16), h = be32(20);  // IHDR comes first
        if (w > 0 && h > 0 && w <= 16384 && h <= 16384) {
            width_ = static_cast<int>(w);
            height_ = static_cast<int>(h);
        }
    }
    if (extension == ".svg") {
        // The root element's own width and height (the grader's plots state them in pixels).
        const size_t svg = data.find("<svg");
        const size_t end = svg == std::string::npos ? svg : data.find('>', svg);
        auto length = [&](const char* name) {
            const std::string key = std::string(" ") + name + "=\"";
            const size_t at = data.find(key, svg);
            if (end == std::string::npos || at == std::string::npos || at > end) return 0;
            const size_t digits = at + key.size();
            size_t stop = digits;
            while (stop < end && stop < digits + 6 && data[stop] >= '0' && data[stop] <= '9') ++stop;
            // Only a plain count of pixels ("720" or "720px"); "50%" or "10em" are left to the browser.
            const bool pixels = stop > digits && (data[stop] == '"' || data.compare(stop, 3, "px\"") == 0);
            return pixels ? std::stoi(data.substr(digits, stop - digits)) : 0;
        };
        const int w = length("width"), h = length("height");
        if (w > 0 && h > 0 && w <= 16384 && h <= 16384) {
            width_ = w;
            height_ = h;
        }
    }
    used_ += size;
    return std::string("data:") + mime + ";base64," + base64Encode(data);
}

}  // namespace cg::grader
