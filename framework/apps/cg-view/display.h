#pragma once
// Getting linear radiance onto the screen. Both paths produce linear RGB (the GL path
// in a float framebuffer, the software path as a cg::Image); one pass encodes sRGB
// into the window, so that the window shows what cg-render writes to a PNG.
#include "cg/course.h"
#include "cg/image.h"

#include <string>
#include <vector>

namespace cg::view {

// A pixel rectangle of the window, origin at the bottom left (GL's convention).
struct Rect {
    int x = 0, y = 0, width = 0, height = 0;
    float aspect() const { return height > 0 ? static_cast<float>(width) / static_cast<float>(height) : 1.0f; }
};

// A float colour texture with depth, resized on demand, to draw a view into; or, for
// the GL path where the window's back buffer is sRGB-capable (Window::srgbBackBuffer),
// a rectangle of the back buffer itself, written with GL_FRAMEBUFFER_SRGB: the same
// encoding as the present pass (to a rounding step) without that pass over every pixel.
// The bunny at 1280x720 on llvmpipe: the pass took 7 ms of CPU a frame, encoding on
// write costs 2 to 3 of them back (bench/view_frame_time.sh prints both).
// CG_VIEW_FLOAT_TARGET=1 in the environment keeps the float target (to compare).
class RenderTarget {
public:
    RenderTarget() = default;
    ~RenderTarget();
    RenderTarget(const RenderTarget&) = delete;
    RenderTarget& operator=(const RenderTarget&) = delete;

    // Until release(), bind() binds this rectangle of the window's back buffer: scissored
    // (the scene's clear stays inside it), sRGB-encoding its writes.
    void drawIntoWindow(const Rect& rect);
    // Back to the texture; scissor and sRGB writes off (ImGui's colours are sRGB already).
    void release();

    // Binds it for drawing at width x height (reallocating when the size changed).
    void bind(int width, int height);
    // Replaces the colour with an image (the software path); leaves it bound for reading.
    void upload(const Image& image);
    unsigned texture() const { return colour_; }

private:
    void allocate(int width, int height);
    int width_ = 0, height_ = 0;
    bool inWindow_ = false;
    Rect window_;
    unsigned framebuffer_ = 0, colour_ = 0, depth_ = 0;
};

// Draws a linear texture into a rectangle of the window, sRGB-encoded.
class Presenter {
public:
    Presenter();
    ~Presenter();
    Presenter(const Presenter&) = delete;
    Presenter& operator=(const Presenter&) = delete;

    // flipY: the texture's row 0 is the image's top (an uploaded cg::Image).
    void present(unsigned texture, const Rect& rect, bool flipY) const;

private:
    unsigned program_ = 0, vao_ = 0;
    int flipLocation_ = -1;
};

// An 8-bit sRGB texture of an image, for ImGui::Image (the lit sphere).
class ImageTexture {
public:
    ImageTexture() = default;
    ~ImageTexture();
    ImageTexture(const ImageTexture&) = delete;
    ImageTexture& operator=(const ImageTexture&) = delete;
    void upload(const Image& image);
    unsigned id() const { return texture_; }

private:
    unsigned texture_ = 0;
};

// The bars over a view, in ImGui's units (x, y: the view's top left; width, height: its
// size). They are strips at the view's edge, not windows over its middle: what the
// student is to fix is named while the picture it concerns stays in sight.

// The CG_TODOs the view's implementation has met: what to implement and where (tag,
// file:line, function), one line each, in a strip under the view's label. Nothing when
// there are none. Returns the strip's height.
float drawTodoBar(const std::vector<TodoHit>& todos, float x, float y, float width, int side);

// A shader compile error in a strip at the view's bottom: its first line, and the whole
// text while `expanded` (the strip's button toggles it). Nothing when error is empty.
void drawErrorBar(const std::string& error, float x, float y, float width, float height, bool& expanded, int side);

// The colours the bars are drawn in, which the tests look for in screenshots.
inline constexpr unsigned char kTodoBarRgb[3] = {92, 52, 8};
inline constexpr unsigned char kErrorBarRgb[3] = {96, 18, 18};

}  // namespace cg::view
