// The .cgbrdf format (data/README.md):
//   line 1: "CGBRDF 1"
//   line 2: one JSON object: theta_count, phi_count, units ("1/sr"), and "header" (what was
//           measured and how)
//   then:   thetaCount² · phiCount RGB values, then as many RGB standard errors, each a
//           little-endian IEEE float32, node (i, j, k) at (i · thetaCount + j) · phiCount + k;
//           the i > j nodes are NaN (reciprocity: they are never measured).
#include "cg/brdf_table.h"

#include "cg/error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

namespace cg {

namespace {

constexpr const char* kMagic = "CGBRDF 1";
constexpr float kHalfPi = 1.57079632679489661923f;
constexpr float kPi = 3.14159265358979323846f;

void checkResolution(const std::string& where, int thetaCount, int phiCount) {
    if (thetaCount < 2 || thetaCount > MeasuredBrdf::kMaxThetaCount || phiCount < 2 ||
        phiCount > MeasuredBrdf::kMaxPhiCount) {
        throw Error(where + ": a table needs 2 to " + std::to_string(MeasuredBrdf::kMaxThetaCount) +
                    " θ nodes and 2 to " + std::to_string(MeasuredBrdf::kMaxPhiCount) + " Δφ nodes, not " +
                    std::to_string(thetaCount) + " × " + std::to_string(phiCount) + " (data/README.md: the format)");
    }
}

void putFloat(std::ostream& out, float f) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    const unsigned char bytes[4] = {static_cast<unsigned char>(bits), static_cast<unsigned char>(bits >> 8),
                                    static_cast<unsigned char>(bits >> 16), static_cast<unsigned char>(bits >> 24)};
    out.write(reinterpret_cast<const char*>(bytes), 4);
}

float getFloat(const unsigned char* p) {
    const std::uint32_t bits = static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
                               static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}

}  // namespace

MeasuredBrdf::MeasuredBrdf(int thetaCount, int phiCount) : thetaCount_(thetaCount), phiCount_(phiCount) {
    checkResolution("MeasuredBrdf", thetaCount, phiCount);
    const std::size_t n = static_cast<std::size_t>(thetaCount) * thetaCount * phiCount;
    values_.assign(n, glm::vec3(0.0f));
    errors_.assign(n, glm::vec3(0.0f));
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int i = 0; i < thetaCount; ++i) {
        for (int j = 0; j < i; ++j) {
            for (int k = 0; k < phiCount; ++k) {
                values_[index(i, j, k)] = glm::vec3(nan);
                errors_[index(i, j, k)] = glm::vec3(nan);
            }
        }
    }
    header["units"] = "1/sr";
}

MeasuredBrdf MeasuredBrdf::fromFunction(int thetaCount, int phiCount,
                                        const std::function<glm::vec3(float, float, float)>& f) {
    MeasuredBrdf t(thetaCount, phiCount);
    for (int i = 0; i < thetaCount; ++i) {
        for (int j = i; j < thetaCount; ++j) {
            for (int k = 0; k < phiCount; ++k) t.set(i, j, k, f(t.thetaAt(i), t.thetaAt(j), t.phiAt(k)));
        }
    }
    return t;
}

float MeasuredBrdf::thetaAt(int i) const { return static_cast<float>(i) * kHalfPi / static_cast<float>(thetaCount_ - 1); }
float MeasuredBrdf::phiAt(int k) const { return static_cast<float>(k) * kPi / static_cast<float>(phiCount_ - 1); }

void MeasuredBrdf::set(int i, int j, int k, glm::vec3 value, glm::vec3 standardError) {
    if (i > j) return;
    values_[index(i, j, k)] = value;
    errors_[index(i, j, k)] = standardError;
}

void MeasuredBrdf::save(const std::string& path) const {
    std::ofstream out(path, std::ios::binary);
    if (!out) throw Error(displayPath(path) + ": cannot write the table (does its folder exist?)");
    nlohmann::json meta = {{"theta_count", thetaCount_}, {"phi_count", phiCount_}, {"units", "1/sr"}, {"header", header}};
    out << kMagic << '\n' << meta.dump() << '\n';
    for (const glm::vec3& v : values_) putFloat(out, v.x), putFloat(out, v.y), putFloat(out, v.z);
    for (const glm::vec3& e : errors_) putFloat(out, e.x), putFloat(out, e.y), putFloat(out, e.z);
    if (!out) throw Error(displayPath(path) + ": writing the table failed (disk full?)");
}

MeasuredBrdf MeasuredBrdf::load(const std::string& path) {
    const std::string where = displayPath(path);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(where + ": cannot open the BRDF table (check the path; tables live in data/)");
    std::string magic, metaLine;
    std::getline(in, magic);
    if (magic != kMagic) {
        throw Error(location(where, 1) + ": not a .cgbrdf table (its first line must be \"" + kMagic +
                    "\"; data/README.md describes the format)");
    }
    if (!std::getline(in, metaLine)) throw Error(location(where, 2) + ": the file ends before its JSON header line");
    nlohmann::json meta;
    try {
        meta = nlohmann::json::parse(metaLine);
    } catch (const nlohmann::json::exception& e) {
        throw Error(location(where, 2) + ": the header is not valid JSON (" + e.what() + "; data/README.md describes it)");
    }
    if (!meta.is_object() || !meta.contains("theta_count") || !meta.contains("phi_count") ||
        !meta["theta_count"].is_number_integer() || !meta["phi_count"].is_number_integer()) {
        throw Error(location(where, 2) + ": the header needs integer \"theta_count\" and \"phi_count\" (data/README.md)");
    }
    // As 64-bit numbers first: 4294967298 must not pass as 2.
    const long long thetaWide = meta["theta_count"].get<long long>(), phiWide = meta["phi_count"].get<long long>();
    const auto narrow = [](long long x) { return static_cast<int>(std::clamp<long long>(x, -1, 1 << 20)); };
    const int thetaCount = narrow(thetaWide), phiCount = narrow(phiWide);
    checkResolution(location(where, 2), thetaCount, phiCount);

    // The size is checked before anything is allocated, so a 60-byte file announcing the
    // largest table costs nothing.
    const std::size_t nodes = static_cast<std::size_t>(thetaCount) * thetaCount * phiCount;
    const std::size_t bytes = nodes * 3 * 4 * 2;
    const std::streamoff start = in.tellg();
    in.seekg(0, std::ios::end);
    const std::streamoff end = in.tellg();
    in.seekg(start);
    const std::size_t available = end > start ? static_cast<std::size_t>(end - start) : 0;
    if (available < bytes) {
        throw Error(where + ": truncated: the header announces " + std::to_string(thetaCount) + " × " +
                    std::to_string(thetaCount) + " × " + std::to_string(phiCount) + " nodes (" +
                    std::to_string(bytes) + " bytes after the header), the file has " +
                    std::to_string(available) + " (make the table again with cg-measure)");
    }
    if (available > bytes) {
        throw Error(where + ": has " + std::to_string(available - bytes) + " bytes after its last node (expected exactly " +
                    std::to_string(bytes) + " after the header; make the table again with cg-measure)");
    }
    MeasuredBrdf t(thetaCount, phiCount);
    if (meta.contains("header") && meta["header"].is_object()) t.header = meta["header"];

    std::vector<unsigned char> data(bytes);
    in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(bytes));
    if (static_cast<std::size_t>(in.gcount()) != bytes) {
        throw Error(where + ": truncated: the header announces " + std::to_string(thetaCount) + " × " +
                    std::to_string(thetaCount) + " × " + std::to_string(phiCount) + " nodes (" +
                    std::to_string(bytes) + " bytes after the header), the file has " +
                    std::to_string(in.gcount()) + " (it changed while being read?)");
    }
    for (std::size_t n = 0; n < nodes; ++n) {
        const unsigned char* v = data.data() + n * 12;
        const unsigned char* e = data.data() + (nodes + n) * 12;
        const int i = static_cast<int>(n / (static_cast<std::size_t>(thetaCount) * phiCount));
        const int j = static_cast<int>(n / phiCount % thetaCount);
        const int k = static_cast<int>(n % phiCount);
        if (i > j) continue;  // never stored: stays NaN
        const glm::vec3 value(getFloat(v), getFloat(v + 4), getFloat(v + 8));
        const glm::vec3 error(getFloat(e), getFloat(e + 4), getFloat(e + 8));
        if (!std::isfinite(value.x) || !std::isfinite(value.y) || !std::isfinite(value.z) || value.x < 0.0f ||
            value.y < 0.0f || value.z < 0.0f) {
            std::ostringstream what;
            what << where << ": byte " << start + static_cast<std::streamoff>(n * 12) << ": node (θi " << i
                 << ", θo " << j << ", Δφ " << k << ") is not a finite, non-negative value (make the table again with cg-measure)";
            throw Error(what.str());
        }
        t.set(i, j, k, value, error);
    }
    return t;
}

}  // namespace cg
