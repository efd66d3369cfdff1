#include "probes/lobe.h"

#include "cg/error.h"
#include "cg/math.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace cg::grader {

namespace {


bool parseLabel(const std::string& label, float& incidence, float& view) {
    return std::sscanf(label.c_str(), "lobe:%f:%f", &incidence, &view) == 2;
}

// One number per sample: the mean of the channels (the lobe's shape, not its colour).
float magnitude(const std::vector<float>& values, size_t i, int width) {
    float sum = 0.0f;
    for (int c = 0; c < width; ++c) sum += values[i * static_cast<size_t>(width) + static_cast<size_t>(c)];
    return sum / static_cast<float>(width);
}

std::string number(double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.1f", x);
    return buffer;
}

}  // namespace

void writeLobePlot(const std::string& path, const Probe& probe, const std::vector<std::string>& labels,
                   const std::vector<float>& expected, const std::vector<float>& actual) {
    // Group the samples by incidence angle: one panel each.
    struct Point {
        float view, reference, student;
    };
    std::map<float, std::vector<Point>> panels;
    for (size_t i = 0; i < labels.size(); ++i) {
        float incidence, view;
        if (!parseLabel(labels[i], incidence, view)) continue;
        const float cosine = std::max(0.0f, std::cos(view * kRadiansPerDegree));
        panels[incidence].push_back({view, magnitude(expected, i, probe.outputWidth) * cosine,
                                     magnitude(actual, i, probe.outputWidth) * cosine});
    }
    const int panelWidth = 360, panelHeight = 215, radius = 160;
    std::ostringstream svg;
    svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << panelWidth * static_cast<int>(panels.size())
        << "\" height=\"" << panelHeight + 40 << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
        << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        << "<text x=\"8\" y=\"16\" font-weight=\"bold\">" << probe.function
        << ": f_r cos θ in the plane of incidence</text>\n"
        << "<text x=\"8\" y=\"32\"><tspan fill=\"#468\">■ reference</tspan>   <tspan fill=\"#d22\">— yours</tspan>"
        << "   <tspan fill=\"#e0a000\">— light, - - mirror direction</tspan></text>\n";
    int column = 0;
    for (const auto& [incidence, points] : panels) {
        const double cx = column * panelWidth + panelWidth / 2.0, cy = panelHeight + 10.0;
        float top = 0.0f, studentTop = 0.0f;
        for (const Point& p : points) {
            if (std::isfinite(p.reference)) top = std::max(top, p.reference);
            if (std::isfinite(p.student)) studentTop = std::max(studentTop, p.student);
        }
        // Scaled to the reference; a student's lobe far larger is clipped and said so.
        const float scale = top > 0.0f ? top * 1.25f : (studentTop > 0.0f ? studentTop * 1.25f : 1.0f);
        auto at = [&](float view, float value) {
            const float r = std::clamp(std::isfinite(value) ? value / scale : 1.0f, 0.0f, 1.0f) * radius;
            const float t = view * kRadiansPerDegree;
            return number(cx + r * std::sin(t)) + "," + number(cy - r * std::cos(t));
        };
        svg << "<g>\n";
        for (double f : {0.25, 0.5, 0.75, 1.0}) {
            svg << "<path d=\"M " << number(cx - f * radius) << " " << number(cy) << " A " << number(f * radius) << " "
                << number(f * radius) << " 0 0 1 " << number(cx + f * radius) << " " << number(cy)
                << "\" fill=\"none\" stroke=\"#ddd\"/>\n";
        }
        svg << "<line x1=\"" << number(cx - radius) << "\" y1=\"" << number(cy) << "\" x2=\"" << number(cx + radius)
            << "\" y2=\"" << number(cy) << "\" stroke=\"#888\"/>\n";
        svg << "<line x1=\"" << number(cx) << "\" y1=\"" << number(cy) << "\" x2=\"" << number(cx) << "\" y2=\""
            << number(cy - radius) << "\" stroke=\"#bbb\" stroke-dasharray=\"3,3\"/>\n";
        // The light (towards it) and the mirror direction.
        const double ti = incidence * kRadiansPerDegree;
        svg << "<line x1=\"" << number(cx) << "\" y1=\"" << number(cy) << "\" x2=\"" << number(cx - radius * std::sin(ti))
            << "\" y2=\"" << number(cy - radius * std::cos(ti)) << "\" stroke=\"#e0a000\" stroke-width=\"2\"/>\n";
        svg << "<line x1=\"" << number(cx) << "\" y1=\"" << number(cy) << "\" x2=\"" << number(cx + radius * std::sin(ti))
            << "\" y2=\"" << number(cy - radius * std::cos(ti)) << "\" stroke=\"#e0a000\" stroke-dasharray=\"5,4\"/>\n";
        std::string reference = "M " + number(cx) + " " + number(cy), student;
        for (const Point& p : points) {
            reference += " L " + at(p.view, p.reference);
            student += (student.empty() ? "M " : " L ") + at(p.view, p.student);
        }
        svg << "<path d=\"" << reference << " Z\" fill=\"#9ab\" fill-opacity=\"0.5\" stroke=\"#468\"/>\n";
        svg << "<path d=\"" << student << "\" fill=\"none\" stroke=\"#d22\" stroke-width=\"2\"/>\n";
        svg << "<text x=\"" << number(cx) << "\" y=\"" << number(cy + 20) << "\" text-anchor=\"middle\">light at "
            << number(incidence) << "°</text>\n";
        if (top > 0.0f && studentTop < 0.1f * top) {
            svg << "<text x=\"" << number(cx - radius) << "\" y=\"" << number(cy - radius - 4) << "\" fill=\"#d22\">yours peaks at only "
                << number(100.0f * studentTop / top) << "% of the reference's peak</text>\n";
        }
        if (studentTop > scale) {
            svg << "<text x=\"" << number(cx - radius) << "\" y=\"" << number(cy - radius - 4) << "\" fill=\"#d22\">yours reaches "
                << number(studentTop / std::max(top, 1e-30f)) << "× the reference's peak (clipped)</text>\n";
        }
        svg << "</g>\n";
        ++column;
    }
    svg << "</svg>\n";
    std::ofstream out(path);
    out << svg.str();
    if (!out) throw Error(path + ": cannot write the lobe plot");
}

}  // namespace cg::grader
