#pragma once
// Mach bands (slide 59) made measurable: the brightness along one row of the view, as
// the window shows it, beside what a centre-surround model of lateral inhibition makes
// of it. The drawn profile of a Gouraud-shaded sphere is continuous with kinks at the
// edges; the model's response over- and undershoots at every kink, which is where the
// eye sees the bands. The plot shows that the bands are in the viewer, not in the pixels.
#include <string>
#include <vector>

namespace cg::view {

// One row's displayed brightness, 0..1: the mean of the 8-bit sRGB channels over 255, as
// the screen shows them (the bands are a matter of what the eye is shown, not of linear
// radiance). rgb: width * 3 bytes.
std::vector<float> displayedProfile(const unsigned char* rgb, int width);

// A difference-of-Gaussians model of lateral inhibition in the retina: each position's
// response is its own brightness minus `weight` times its surround's (a Gaussian of
// `surroundSigma` pixels), rescaled so that an even field answers with its own value:
//     r = (p - weight * (G_surround * p)) / (1 - weight).
// Edges are extended (clamped), so a row's ends add no bands of their own. A model
// scaled to pixels for a demo, not a measurement of vision: the surround's width
// depends on how far the audience sits from the screen. weight in [0, 1).
std::vector<float> lateralInhibition(const std::vector<float>& profile, float surroundSigma = 3.0f,
                                     float weight = 0.5f);

// The window that shows it, with the row it reads marked across the view.
class ProfilePanel {
public:
    bool open = false;
    float row = 0.5f;  // the row read, as a fraction of the view's height from its top

    // After the views are drawn and before anything is drawn over them: reads the row
    // from the window's back buffer (a view's rectangle, GL's origin at the bottom left).
    void capture(int viewX, int viewY, int viewWidth, int viewHeight);
    // The window at (x, y) in ImGui's units, and the marker over the view (its top left
    // and size in ImGui's units).
    void draw(float x, float y, float width, float viewLeft, float viewTop, float viewWidth, float viewHeight);

private:
    std::vector<float> drawn_, perceived_;
    int capturedRow_ = -1;
};

}  // namespace cg::view
