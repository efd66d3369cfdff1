#include "display.h"

#include "cg/error.h"

#include <algorithm>
#include <glad/gl.h>
#include <glm/common.hpp>
#include <imgui.h>
#include <string>
#include <vector>

namespace cg::view {

// ---------------------------------------------------------------------------
RenderTarget::~RenderTarget() {
    glDeleteFramebuffers(1, &framebuffer_);
    glDeleteTextures(1, &colour_);
    glDeleteRenderbuffers(1, &depth_);
}

void RenderTarget::allocate(int width, int height) {
    if (!framebuffer_) {
        glGenFramebuffers(1, &framebuffer_);
        glGenTextures(1, &colour_);
        glGenRenderbuffers(1, &depth_);
    }
    width_ = width;
    height_ = height;
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glBindTexture(GL_TEXTURE_2D, colour_);
    // Half floats: linear radiance above 1 survives until the sRGB pass, at a fraction of
    // RGBA32F's bandwidth on llvmpipe; 11 bits of mantissa still round to the same 8-bit
    // sRGB values as cg-render's RGBA32F within the tests' tolerance.
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour_, 0);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        throw Error("cannot create a " + std::to_string(width) + "x" + std::to_string(height) + " float framebuffer");
    }
}

void RenderTarget::drawIntoWindow(const Rect& rect) {
    inWindow_ = true;
    window_ = rect;
}

void RenderTarget::release() {
    if (!inWindow_) return;
    inWindow_ = false;
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_FRAMEBUFFER_SRGB);
}

void RenderTarget::bind(int width, int height) {
    width = std::max(width, 1);
    height = std::max(height, 1);
    if (inWindow_) {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glViewport(window_.x, window_.y, width, height);
        glScissor(window_.x, window_.y, width, height);
        glEnable(GL_SCISSOR_TEST);
        glEnable(GL_FRAMEBUFFER_SRGB);
        return;
    }
    if (width != width_ || height != height_ || !framebuffer_) allocate(width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glViewport(0, 0, width, height);
}

void RenderTarget::upload(const Image& image) {
    if (image.width != width_ || image.height != height_ || !framebuffer_) allocate(image.width, image.height);
    glBindTexture(GL_TEXTURE_2D, colour_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, image.width, image.height, GL_RGB, GL_FLOAT, image.pixels.data());
}

// ---------------------------------------------------------------------------
namespace {

// A triangle that covers the viewport; the sRGB encoding is cg::srgbEncode's
// (IEC 61966-2-1), so the window and cg-render's PNGs agree to the last bit or so.
const char* kPresentVertex = R"(#version 330 core
uniform bool uFlipY;
out vec2 vTexcoord;
void main() {
    vec2 corner = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    vTexcoord = uFlipY ? vec2(corner.x, 1.0 - corner.y) : corner;
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
)";
const char* kPresentFragment = R"(#version 330 core
uniform sampler2D uImage;
in vec2 vTexcoord;
out vec4 fragColour;
vec3 srgbEncode(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
void main() { fragColour = vec4(srgbEncode(texture(uImage, vTexcoord).rgb), 1.0); }
)";

GLuint compile(GLenum type, const char* source) {
    const GLuint shader = glCreateShader(type);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        glGetShaderInfoLog(shader, sizeof log, nullptr, log);
        throw Error(std::string("cg-view's own present shader does not compile: ") + log);
    }
    return shader;
}

}  // namespace

Presenter::Presenter() {
    const GLuint vs = compile(GL_VERTEX_SHADER, kPresentVertex);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, kPresentFragment);
    program_ = glCreateProgram();
    glAttachShader(program_, vs);
    glAttachShader(program_, fs);
    glLinkProgram(program_);
    glDeleteShader(vs);
    glDeleteShader(fs);
    flipLocation_ = glGetUniformLocation(program_, "uFlipY");
    glGenVertexArrays(1, &vao_);  // core profile: a draw needs a VAO, even without attributes
}

Presenter::~Presenter() {
    glDeleteProgram(program_);
    glDeleteVertexArrays(1, &vao_);
}

void Presenter::present(unsigned texture, const Rect& rect, bool flipY) const {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(rect.x, rect.y, rect.width, rect.height);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glUseProgram(program_);
    glUniform1i(flipLocation_, flipY ? 1 : 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, texture);
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    glUseProgram(0);
}

// ---------------------------------------------------------------------------
ImageTexture::~ImageTexture() { glDeleteTextures(1, &texture_); }

void ImageTexture::upload(const Image& image) {
    if (!texture_) glGenTextures(1, &texture_);
    std::vector<unsigned char> rgba(image.pixels.size() * 4);
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        const glm::vec3 c = srgbEncode(glm::clamp(image.pixels[i], 0.0f, 1.0f));
        for (int k = 0; k < 3; ++k) rgba[4 * i + k] = static_cast<unsigned char>(c[k] * 255.0f + 0.5f);
        rgba[4 * i + 3] = 255;
    }
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
}

// ---------------------------------------------------------------------------
namespace {

ImU32 rgb(const unsigned char (&c)[3]) { return IM_COL32(c[0], c[1], c[2], 255); }

// A strip without decoration or focus: it shows, it does not take the keys from the views.
constexpr ImGuiWindowFlags kBarFlags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoSavedSettings |
                                       ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav |
                                       ImGuiWindowFlags_NoMove;

// More lines than this would cover the view; the rest are counted, and cg-view's stdout
// lists them all (the "note:" lines).
constexpr size_t kTodoLines = 6;

}  // namespace

float drawTodoBar(const std::vector<TodoHit>& todos, float x, float y, float width, int side) {
    if (todos.empty()) return 0.0f;
    const size_t shown = std::min(todos.size(), kTodoLines);
    const float lineHeight = ImGui::GetTextLineHeightWithSpacing();
    const float height = lineHeight * static_cast<float>(shown + 1 + (todos.size() > shown ? 1 : 0)) + 10.0f;
    ImGui::SetNextWindowPos(ImVec2(x, y));
    ImGui::SetNextWindowSize(ImVec2(width, height));
    // Opaque: the tests find the strip by its colour, and the text must read over any picture.
    ImGui::PushStyleColor(ImGuiCol_WindowBg, rgb(kTodoBarRgb));
    ImGui::Begin(("##todos" + std::to_string(side)).c_str(), nullptr, kBarFlags);
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 200, 120, 255));
    // Short: a side-by-side view is 445 pixels wide at 1280.
    ImGui::Text("Not implemented yet (%zu CG_TODO%s):", todos.size(), todos.size() == 1 ? "" : "s");
    ImGui::PopStyleColor();
    for (size_t i = 0; i < shown; ++i) {
        const TodoHit& todo = todos[i];
        // A GLSL hit names no function: the file says which stage it is.
        const std::string where = displayPath(todo.file) + ":" + std::to_string(todo.line);
        const std::string what = todo.function.empty() ? "(shader)" : todo.function + "()";
        ImGui::Text("%s  %s  %s", todo.tag.c_str(), where.c_str(), what.c_str());
    }
    if (todos.size() > shown) ImGui::TextDisabled("and %zu more (listed on stdout)", todos.size() - shown);
    ImGui::End();
    ImGui::PopStyleColor();
    return height;
}

void drawErrorBar(const std::string& error, float x, float y, float width, float height, bool& expanded, int side) {
    if (error.empty()) return;
    const float lineHeight = ImGui::GetFrameHeightWithSpacing() + 8.0f;
    // Anchored at its bottom left: collapsed one line, expanded as tall as the text up to
    // half the view (the wheel scrolls the rest).
    ImGui::SetNextWindowPos(ImVec2(x, y + height), ImGuiCond_Always, ImVec2(0.0f, 1.0f));
    ImGui::SetNextWindowSizeConstraints(ImVec2(width, lineHeight),
                                        ImVec2(width, expanded ? std::max(lineHeight, height * 0.5f) : lineHeight));
    ImGui::PushStyleColor(ImGuiCol_WindowBg, rgb(kErrorBarRgb));
    ImGui::Begin(("##error" + std::to_string(side)).c_str(), nullptr, kBarFlags | ImGuiWindowFlags_AlwaysAutoResize);
    if (ImGui::SmallButton(expanded ? "less" : "more")) {
        expanded = !expanded;
    }
    ImGui::SameLine();
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 150, 140, 255));
    if (expanded) {
        ImGui::TextWrapped("%s", error.c_str());
        ImGui::PopStyleColor();
        ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(200, 200, 200, 255));
        ImGui::TextWrapped("Save the file to try again; the view shows the last shaders that compiled.");
    } else {
        // The first line names file:line, which is what an editor jumps to.
        const std::string first = error.substr(0, error.find('\n'));
        ImGui::TextUnformatted(first.c_str());
    }
    ImGui::PopStyleColor();
    ImGui::End();
    ImGui::PopStyleColor();
}

}  // namespace cg::view
