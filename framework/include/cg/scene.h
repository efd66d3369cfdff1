#pragma once
// A scene: camera, lights, materials and objects, read from a JSON scene file
// (format: meshes/scenes/README.md). Errors name the file and the key path:
// "meshes/scenes/x.json: objects[2].material.roughness: expected a number > 0, got -1".
#include "cg/environment_light.h"
#include "cg/material.h"
#include "cg/measured.h"
#include "cg/mesh.h"
#include "cg/shading.h"

#include <glm/mat4x4.hpp>
#include <memory>
#include <string>
#include <vector>

namespace cg {

class MeasuredBrdf;  // cg/brdf_table.h

// Scene-file spellings: "lambert", "phong", "phong-normalized", "blinn-phong",
// "blinn-phong-normalized", "cook-torrance", "ward", "tabulated", "mirror"; "flat",
// "gouraud", "phong".
const char* toString(ReflectionModel model);
const char* toString(ShadingMode mode);
bool parseReflectionModel(const std::string& text, ReflectionModel& out);
bool parseShadingMode(const std::string& text, ShadingMode& out);

struct Camera {
    glm::vec3 eye{0.0f, 0.0f, 4.0f};
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fovY = 40.0f;  // vertical field of view, degrees
    float nearPlane = 0.1f;
    float farPlane = 100.0f;

    glm::mat4 view() const;                     // world to camera (look-at)
    glm::mat4 projection(float aspect) const;   // camera to clip (OpenGL convention)
};

struct Light {
    enum class Type { Point, Directional };
    Type type = Type::Point;
    glm::vec3 position{0.0f};   // point lights
    glm::vec3 direction{0.0f, -1.0f, 0.0f};  // directional lights: where the light travels
    // Point: radiant intensity I (W/sr); the irradiance at distance d is I/d² · cos θ.
    // Directional: irradiance E (W/m²) on a surface facing the light.
    glm::vec3 intensity{1.0f};
};

// A measured table a scene names (a Tabulated material's "table"), loaded once per file.
// `view` is the contract's view of `brdf` at an address that lives as long as this
// object: Material::table of every material naming the file points at it, and whoever
// holds the shared_ptr (the scene, a frame, the GL renderer's texture cache) keeps both.
struct SceneTable {
    std::string path;  // the file, as resolved against the scene file's folder
    std::shared_ptr<const MeasuredBrdf> brdf;
    BrdfTable view;
};

struct SceneMaterial {
    std::string name;
    ReflectionModel model = ReflectionModel::Lambert;
    Material params;  // params.table is table->view for a Tabulated material, else null
    std::shared_ptr<const SceneTable> table;
};

struct SceneObject {
    std::string name;
    std::shared_ptr<const Mesh> mesh;
    glm::mat4 modelMatrix{1.0f};  // object to world
    int material = 0;             // index into Scene::materials
    ShadingMode shading = ShadingMode::Phong;
};

struct Scene {
    std::string path;  // the file it came from, for messages
    int width = 512;
    int height = 512;
    Camera camera;
    glm::vec3 background{0.0f};
    glm::vec3 ambient{0.0f};  // ambient radiance L_a; the ambient term is ka · L_a
    std::vector<Light> lights;
    // The environment light ("environment": cg/environment_light.h), baked when the scene
    // is read; null (none, the default) in every graded scene.
    std::shared_ptr<const EnvironmentLight> environment;
    std::vector<SceneMaterial> materials;
    std::vector<SceneObject> objects;
};

// Reads a scene file; mesh and table paths are relative to the scene file's folder.
// Throws cg::Error naming the file and the key path.
Scene loadScene(const std::string& path);

// The same from scene-file text in memory (for tests and fuzzing): messages name
// `nameForMessages`, and mesh and table files are looked up relative to `baseDir` (loadScene
// passes the scene file's folder). loadScene is reading the file + parseScene.
Scene parseScene(const std::string& text, const std::string& nameForMessages, const std::string& baseDir);

}  // namespace cg
