#pragma once
// The report folder's images inside index.html, as data: URIs, so that the page needs no
// other file: only PNG and SVG files, only paths inside the folder, each within the
// limits (HtmlReportLimits), and a box that says why when a file is not embedded.
#include "reports/html_report.h"

#include <cstddef>
#include <string>
#include <utility>

namespace cg::grader {

class Embedder {
public:
    Embedder(std::string dir, const HtmlReportLimits& limits) : dir_(std::move(dir)), limits_(limits) {}

    // An <img> with the file inside it, or a box that says why it is not there.
    std::string image(const std::string& relative, const std::string& alt);

private:
    // The file as a data: URI, its size noted for the <img> (a PNG's IHDR, an SVG's root
    // width and height); "" and `why` when it is not embedded.
    std::string dataUri(const std::string& relative, std::string& why);

    std::string dir_;
    const HtmlReportLimits& limits_;
    size_t used_ = 0;
    int width_ = 0, height_ = 0;
};

}  // namespace cg::grader
