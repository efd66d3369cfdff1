#pragma once
// The software path: a Frame (cg/frame.h, the scene as a draw needs it) drawn by the
// rasterizer with a course module's shading stages (assignments/include/cg/shading.h),
// the way the GL path draws the same Frame with the module's shaders. Per object, the stages of its shading mode run where a GPU runs
// them:
//
//   flat     flatColour(u, p0, p1, p2) once per triangle; fragments take that colour
//   Gouraud  gouraudVertex(u, vertex) once per vertex; fragments take the colour,
//            interpolated
//   Phong    phongVertex(u, vertex) once per vertex; phongFragment(u, interpolated)
//            once per pixel
//   mirror   (assignment 1) the framework's stages, with the module's reflection()
//
// The routine is chosen per object, outside the pixel loop, and the rasterizer
// interpolates only the attributes the mode uses (a scene pays only for what it uses).
#include "cg/course.h"
#include "cg/frame.h"
#include "cg/image.h"
#include "cg/raster/rasterizer.h"
#include "cg/scene.h"

#include <vector>

namespace cg::raster {

// The uniforms of one object's draw; the light arrays point into `frame`, which must
// outlive them.
ShadingUniforms shadingUniforms(const Frame& frame, const FrameObject& object);

struct PipelineOptions {
    Interpolation interpolation = Interpolation::Perspective;  // Affine: for teaching
    int threads = 0;                                           // 0: every hardware thread
};

class SoftwareRenderer {
public:
    explicit SoftwareRenderer(const CourseModule& module, PipelineOptions options = {});

    // Renders a frame at its size.
    Image render(const Frame& frame);
    // The frame of the scene at its own image size.
    Image render(const Scene& scene) { return render(makeFrame(scene)); }

    const Statistics& statistics() const { return rasterizer_.statistics(); }

private:
    const CourseModule& module_;
    PipelineOptions options_;
    Rasterizer rasterizer_;
};

}  // namespace cg::raster
