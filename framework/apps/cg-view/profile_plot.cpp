#include "profile_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glad/gl.h>
#include <imgui.h>

namespace cg::view {

std::vector<float> displayedProfile(const unsigned char* rgb, int width) {
    std::vector<float> profile(static_cast<size_t>(std::max(width, 0)));
    for (size_t x = 0; x < profile.size(); ++x) {
        profile[x] = (static_cast<float>(rgb[3 * x]) + rgb[3 * x + 1] + rgb[3 * x + 2]) / (3.0f * 255.0f);
    }
    return profile;
}

std::vector<float> lateralInhibition(const std::vector<float>& profile, float surroundSigma, float weight) {
    const int n = static_cast<int>(profile.size());
    const int radius = std::max(1, static_cast<int>(std::ceil(3.0f * surroundSigma)));
    std::vector<float> kernel(static_cast<size_t>(2 * radius + 1));
    float sum = 0.0f;
    for (int i = -radius; i <= radius; ++i) {
        const float k = std::exp(-0.5f * static_cast<float>(i * i) / (surroundSigma * surroundSigma));
        kernel[static_cast<size_t>(i + radius)] = k;
        sum += k;
    }
    std::vector<float> response(profile.size());
    for (int x = 0; x < n; ++x) {
        float surround = 0.0f;
        for (int i = -radius; i <= radius; ++i) {
            surround += kernel[static_cast<size_t>(i + radius)] * profile[static_cast<size_t>(std::clamp(x + i, 0, n - 1))];
        }
        response[static_cast<size_t>(x)] = (profile[static_cast<size_t>(x)] - weight * surround / sum) / (1.0f - weight);
    }
    return response;
}

void ProfilePanel::capture(int viewX, int viewY, int viewWidth, int viewHeight) {
    if (!open || viewWidth <= 0 || viewHeight <= 0) return;
    // GL's rows count from the bottom; the slider's from the top.
    const int fromTop = std::clamp(static_cast<int>(row * static_cast<float>(viewHeight)), 0, viewHeight - 1);
    std::vector<unsigned char> rgb(static_cast<size_t>(viewWidth) * 3);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(viewX, viewY + viewHeight - 1 - fromTop, viewWidth, 1, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
    drawn_ = displayedProfile(rgb.data(), viewWidth);
    perceived_ = lateralInhibition(drawn_);
    // Once per row, for scripts and tests: the range the pixels hold against the range
    // the model answers with (wider where the row crosses bands).
    if (fromTop != capturedRow_) {
        const auto [lo, hi] = std::minmax_element(drawn_.begin(), drawn_.end());
        const auto [plo, phi] = std::minmax_element(perceived_.begin(), perceived_.end());
        std::printf("cg-view: Mach-band profile of row %d: the pixels %.3f to %.3f, lateral inhibition %.3f to %.3f\n",
                    fromTop, *lo, *hi, *plo, *phi);
        std::fflush(stdout);
    }
    capturedRow_ = fromTop;
}

namespace {

// A curve over the plot's box, values 0..1 mapped bottom to top, clipped to the box (the
// model's overshoot goes past 1 and its undershoot below 0 at a strong edge).
void curve(ImDrawList* list, const std::vector<float>& values, ImVec2 origin, ImVec2 size, ImU32 colour) {
    if (values.size() < 2) return;
    std::vector<ImVec2> points(values.size());
    for (size_t i = 0; i < values.size(); ++i) {
        const float t = static_cast<float>(i) / static_cast<float>(values.size() - 1);
        const float v = std::clamp(values[i], -0.1f, 1.1f);
        points[i] = ImVec2(origin.x + t * size.x, origin.y + size.y * (1.0f - (v + 0.1f) / 1.2f));
    }
    list->AddPolyline(points.data(), static_cast<int>(points.size()), colour, 0, 1.5f);
}

}  // namespace

void ProfilePanel::draw(float x, float y, float width, float viewLeft, float viewTop, float viewWidth,
                        float viewHeight) {
    if (!open) return;
    // The row read, across the view, where the audience can see which line the plot is of.
    const float markY = viewTop + row * viewHeight;
    ImGui::GetForegroundDrawList()->AddLine(ImVec2(viewLeft, markY), ImVec2(viewLeft + viewWidth, markY),
                                            IM_COL32(255, 200, 60, 160), 1.0f);
    ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_Appearing);
    ImGui::SetNextWindowSize(ImVec2(width, 0.0f), ImGuiCond_Appearing);
    if (!ImGui::Begin("Mach-band profile", &open, ImGuiWindowFlags_NoSavedSettings)) {
        ImGui::End();
        return;
    }
    ImGui::SliderFloat("row", &row, 0.0f, 1.0f, "%.2f of the height");
    ImGui::TextWrapped("White: the brightness the pixels hold along the marked row. Orange: a centre-surround "
                       "model of lateral inhibition. The bands the eye sees at Gouraud's edges are the orange "
                       "curve's bumps: the pixels have none.");
    const float plotWidth = ImGui::GetContentRegionAvail().x;
    const ImVec2 size(plotWidth, 160.0f);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("profile", size);
    ImDrawList* list = ImGui::GetWindowDrawList();
    list->AddRectFilled(origin, ImVec2(origin.x + size.x, origin.y + size.y), IM_COL32(20, 20, 24, 255));
    // Grid lines at 0, 0.5 and 1 of the displayed range, labelled.
    for (const float v : {0.0f, 0.5f, 1.0f}) {
        const float gy = origin.y + size.y * (1.0f - (v + 0.1f) / 1.2f);
        list->AddLine(ImVec2(origin.x, gy), ImVec2(origin.x + size.x, gy), IM_COL32(70, 70, 80, 255));
        char label[8];
        std::snprintf(label, sizeof label, "%.1f", v);
        list->AddText(ImVec2(origin.x + 2.0f, gy - 14.0f), IM_COL32(150, 150, 160, 255), label);
    }
    curve(list, perceived_, origin, size, IM_COL32(255, 160, 40, 255));
    curve(list, drawn_, origin, size, IM_COL32(235, 235, 235, 255));
    ImGui::Text("x: column 0..%zu of row %d; y: brightness shown", drawn_.empty() ? 0 : drawn_.size() - 1, capturedRow_);
    ImGui::End();
}

}  // namespace cg::view
