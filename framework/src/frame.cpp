#include "cg/frame.h"

#include <glm/gtc/matrix_inverse.hpp>

namespace cg {

FrameObject frameObject(const Scene& scene, const SceneObject& object) {
    const SceneMaterial& material = scene.materials.at(static_cast<size_t>(object.material));
    FrameObject out;
    out.model = object.modelMatrix;
    out.normalMatrix = glm::inverseTranspose(glm::mat3(object.modelMatrix));
    out.reflectionModel = material.model;
    out.material = material.params;
    out.table = material.table;
    out.mirror = material.model == ReflectionModel::Mirror;
    out.shading = out.mirror ? ShadingMode::Phong : object.shading;
    out.mesh = object.mesh;
    return out;
}

Frame makeFrame(const Scene& scene, int width, int height) {
    Frame frame;
    frame.scenePath = scene.path;
    frame.width = width;
    frame.height = height;
    const float aspect = static_cast<float>(width) / static_cast<float>(height);
    frame.view = scene.camera.view();
    frame.projection = scene.camera.projection(aspect);
    frame.viewProjection = frame.projection * frame.view;
    frame.eye = scene.camera.eye;
    frame.ambient = scene.ambient;
    frame.background = scene.background;
    frame.environment = scene.environment;
    for (const Light& light : scene.lights) {
        if (light.type == Light::Type::Point) {
            frame.pointLights.push_back({light.position, light.intensity});
        } else {
            frame.directionalLights.push_back({-light.direction, light.intensity});
        }
    }
    frame.objects.reserve(scene.objects.size());
    for (const SceneObject& object : scene.objects) frame.objects.push_back(frameObject(scene, object));
    return frame;
}

Frame makeFrame(const Scene& scene) { return makeFrame(scene, scene.width, scene.height); }

}  // namespace cg
