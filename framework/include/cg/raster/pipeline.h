#pragma once
// The software path: a Scene drawn by the rasterizer with a course module's shading
// stages (assignments/include/cg/shading.h), the way the GL path draws it with the
// module's shaders. Per object, the stages of its shading mode run where a GPU runs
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
#include "cg/image.h"
#include "cg/raster/rasterizer.h"
#include "cg/scene.h"

#include <vector>

namespace cg::raster {

// A scene's lights as the shading stages take them (directional lights as L, towards
// the light).
struct SceneLights {
    std::vector<PointLight> points;
    std::vector<DirectionalLight> directionals;
};
SceneLights sceneLights(const Scene& scene);

// The uniforms of one object's draw at the given aspect ratio; the light arrays point
// into `lights`, which must outlive them.
ShadingUniforms shadingUniforms(const Scene& scene, const SceneObject& object, const SceneLights& lights,
                                float aspect);

struct PipelineOptions {
    Interpolation interpolation = Interpolation::Perspective;  // Affine: for teaching
    int threads = 0;                                           // 0: every hardware thread
};

class SoftwareRenderer {
public:
    explicit SoftwareRenderer(const CourseModule& module, PipelineOptions options = {});

    // Renders at the scene's image size.
    Image render(const Scene& scene);
    // Renders at another size (the camera's aspect follows).
    Image render(const Scene& scene, int width, int height);

    const Statistics& statistics() const { return rasterizer_.statistics(); }

private:
    const CourseModule& module_;
    PipelineOptions options_;
    Rasterizer rasterizer_;
};

}  // namespace cg::raster
