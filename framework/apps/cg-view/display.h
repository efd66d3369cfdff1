#pragma once
// Getting linear radiance onto the screen. Both paths produce linear RGB (the GL path
// in a float framebuffer, the software path as a cg::Image); one pass encodes sRGB
// into the window, so that the window shows what cg-render writes to a PNG.
#include "cg/image.h"

namespace cg::view {

// A pixel rectangle of the window, origin at the bottom left (GL's convention).
struct Rect {
    int x = 0, y = 0, width = 0, height = 0;
    float aspect() const { return height > 0 ? static_cast<float>(width) / static_cast<float>(height) : 1.0f; }
};

// A float colour texture with depth, resized on demand, to draw a view into.
class RenderTarget {
public:
    RenderTarget() = default;
    ~RenderTarget();
    RenderTarget(const RenderTarget&) = delete;
    RenderTarget& operator=(const RenderTarget&) = delete;

    // Binds it for drawing at width x height (reallocating when the size changed).
    void bind(int width, int height);
    // Replaces the colour with an image (the software path); leaves it bound for reading.
    void upload(const Image& image);
    unsigned texture() const { return colour_; }

private:
    void allocate(int width, int height);
    int width_ = 0, height_ = 0;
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

}  // namespace cg::view
