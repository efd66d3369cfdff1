#pragma once
// What one draw of a scene needs, worked out once from the Scene at an image size, and
// read by both paths: the GL renderer uploads it as uniforms (cg/gl/renderer.h), the
// software pipeline hands it to the module's stages as ShadingUniforms
// (cg/raster/pipeline.h). One mapping, so that the two paths cannot drift apart.
#include "cg/mesh.h"
#include "cg/scene.h"
#include "cg/shading.h"

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <memory>
#include <string>
#include <vector>

namespace cg {

// One object of a frame.
struct FrameObject {
    glm::mat4 model{1.0f};         // object to world
    glm::mat3 normalMatrix{1.0f};  // inverse transpose of model's upper 3x3
    ReflectionModel reflectionModel = ReflectionModel::Lambert;
    Material material;
    // A Tabulated material's table (material.table points into it), held so that the frame
    // and the GL renderer's texture of it outlive the scene; null for every other model.
    std::shared_ptr<const SceneTable> table;
    // The mode its stages run in. Assignment 1's mirror is drawn by the framework's own
    // per-pixel stages whatever the scene file says, so it is Phong here.
    ShadingMode shading = ShadingMode::Phong;
    bool mirror = false;  // drawn by the framework's stages (cg/mirror.frag), not the module's
    std::shared_ptr<const Mesh> mesh;
};

struct Frame {
    std::string scenePath;  // for messages
    int width = 0;
    int height = 0;
    glm::mat4 view{1.0f};
    glm::mat4 projection{1.0f};
    glm::mat4 viewProjection{1.0f};  // projection * view
    glm::vec3 eye{0.0f};
    glm::vec3 ambient{0.0f};
    glm::vec3 background{0.0f};
    // The lights as the stages and shaders take them: a directional light's direction is
    // L, towards the light (the scene file gives the direction the light travels).
    std::vector<PointLight> pointLights;
    std::vector<DirectionalLight> directionalLights;
    // The scene's environment light, or null: both paths add its term (cg/environment_light.h).
    std::shared_ptr<const EnvironmentLight> environment;
    std::vector<FrameObject> objects;
};

// The frame of `scene` at width x height (the camera's aspect follows the size).
Frame makeFrame(const Scene& scene, int width, int height);
// At the scene's own image size.
Frame makeFrame(const Scene& scene);

// One object of `scene` as a frame holds it (an object made by hand, too: bench/ shades
// an exact sphere with a scene's material).
FrameObject frameObject(const Scene& scene, const SceneObject& object);

}  // namespace cg
