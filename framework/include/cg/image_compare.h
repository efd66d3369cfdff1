#pragma once
// Comparing a render with its reference: a perceptual metric of published definition,
// LDR-FLIP (Andersson et al., "FLIP: A Difference Evaluator for Alternating Images",
// Proc. ACM Comput. Graph. Interact. Tech. 3(2), 2020), with RMSE and PSNR alongside.
#include "cg/image.h"

#include <vector>

namespace cg {

struct CompareOptions {
    // Observer: FLIP's default, a 0.7 m wide 4K monitor seen from 0.7 m (67 pixels
    // per degree of visual angle).
    float pixelsPerDegree = 67.0206f;
};

struct ImageComparison {
    double flipMean = 0.0;  // mean LDR-FLIP over the pixels, in [0, 1]
    double flipMax = 0.0;   // largest per-pixel FLIP value
    double rmse = 0.0;      // root mean square error of the sRGB-encoded values in [0, 1]
    double psnr = 0.0;      // 20 log10(1 / rmse) in dB; +inf for identical images
    double maxAbs = 0.0;    // largest per-channel difference of the sRGB-encoded values
    std::vector<float> flip;  // per-pixel FLIP value, row-major like the images
    Image errorMap;           // the FLIP values through the magma colour map, for writePng
};

// Both images are linear RGB (as readPng returns them) and must have the same size;
// throws cg::Error otherwise.
ImageComparison compareImages(const Image& test, const Image& reference,
                              const CompareOptions& options = {});

// toSrgbBytes(comparison.errorMap), from the 256 colours' bytes instead of three 2.4
// powers a pixel.
SrgbBytes errorMapBytes(const ImageComparison& comparison);

}  // namespace cg
