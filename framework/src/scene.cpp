#include "cg/scene.h"

#include "cg/brdf_table.h"
#include "cg/error.h"
#include "cg/json_util.h"
#include "cg/material_presets.h"
#include "cg/reflection_models.h"

#include <cstdio>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <map>

namespace cg {

namespace {

struct ModeName {
    ShadingMode mode;
    const char* name;
};
constexpr ModeName kModes[] = {
    {ShadingMode::Flat, "flat"},
    {ShadingMode::Gouraud, "gouraud"},
    {ShadingMode::Phong, "phong"},
};

template <typename Table>
std::string allNames(const Table& table) {
    std::string list;
    for (const auto& entry : table) list += std::string(list.empty() ? "" : ", ") + entry.name;
    return list;
}

// The parameter ranges of the contract (cg::Material in assignments/include/cg/material.h,
// the extreme cases in assignments/include/cg/brdf.h).
constexpr double kMaxShininess = 1e6;
constexpr double kMinRoughness = 1e-4;
constexpr double kMinEta = 1e-3;
constexpr double kMaxEta = 1e3;
constexpr double kMaxK = 1e3;

// Measured tables (.cgbrdf, cg/brdf_table.h) relative to the scene file's folder, as
// meshes are; each file is read once however many materials name it.
class TableCache {
public:
    explicit TableCache(std::filesystem::path base) : base_(std::move(base)) {}

    std::shared_ptr<const SceneTable> read(const json::Node& node) {
        const std::filesystem::path path = (base_ / node.string()).lexically_normal();
        if (auto it = cache_.find(path.string()); it != cache_.end()) return it->second;
        if (!std::filesystem::is_regular_file(path)) {
            node.error("table file " + path.string() +
                       " does not exist or is not a file (paths are relative to the scene file, e.g. "
                       "\"../../data/rough_gold.cgbrdf\" from meshes/scenes/)");
        }
        auto table = std::make_shared<SceneTable>();
        table->path = path.string();
        try {
            table->brdf = std::make_shared<const MeasuredBrdf>(MeasuredBrdf::load(path.string()));
        } catch (const Error& e) {
            node.error(std::string("cannot use the table: ") + e.what());
        }
        table->view = table->brdf->view();
        cache_[path.string()] = table;
        return table;
    }

private:
    std::filesystem::path base_;
    std::map<std::string, std::shared_ptr<const SceneTable>> cache_;
};

SceneMaterial readMaterial(const json::Node& node, const std::string& name, TableCache& tables) {
    node.allowKeys({"model", "preset", "ka", "kd", "ks", "shininess", "roughness", "eta", "k", "alpha", "table",
                    "comment"});
    SceneMaterial material;
    material.name = name;
    if (node.has("preset")) {
        // A published index of refraction; conductors reflect with ks = 1 and no diffuse
        // term unless the file says otherwise.
        const json::Node preset = node.get("preset");
        const MaterialPreset* p = findMaterialPreset(preset.string());
        if (!p) {
            std::string names;
            for (const MaterialPreset& known : materialPresets()) names += std::string(names.empty() ? "" : ", ") + known.name;
            preset.error("no preset \"" + preset.string() + "\"; the presets are: " + names);
        }
        material.params.eta = p->eta;
        material.params.k = p->k;
        if (std::string(p->kind) == "conductor") {
            material.params.kd = glm::vec3(0.0f);
            material.params.ks = glm::vec3(1.0f);
        }
    }
    const json::Node model = node.get("model");
    if (!parseReflectionModel(model.string(), material.model)) {
        model.error("unknown reflection model \"" + model.string() + "\"; expected one of: " +
                    allNames(kReflectionModels));
    }
    Material& p = material.params;
    p.ka = node.colour("ka", p.ka, 0.0, 1.0);
    p.kd = node.colour("kd", p.kd, 0.0, 1.0);
    p.ks = node.colour("ks", p.ks, 0.0, 1.0);
    p.shininess = static_cast<float>(node.number("shininess", p.shininess, 0.0, kMaxShininess));
    p.roughness = static_cast<float>(node.number("roughness", p.roughness, kMinRoughness, 1.0));
    p.eta = node.colour("eta", p.eta, kMinEta, kMaxEta);
    p.k = node.colour("k", p.k, 0.0, kMaxK);
    if (node.has("alpha")) {
        const json::Node alpha = node.get("alpha");
        if (alpha.isNumber()) {
            p.alpha = glm::vec2(static_cast<float>(alpha.number(kMinRoughness, 1.0)));
        } else {
            p.alpha = alpha.vec2();
            if (!(p.alpha.x >= kMinRoughness && p.alpha.y >= kMinRoughness && p.alpha.x <= 1.0f &&
                  p.alpha.y <= 1.0f)) {
                alpha.error("expected two numbers in [0.0001, 1]");
            }
        }
    }
    // A measured table is the whole BRDF of a Tabulated material and means nothing to the
    // others, so each needs the other.
    if (material.model == ReflectionModel::Tabulated) {
        if (!node.has("table")) {
            node.error("a \"tabulated\" material needs \"table\": a .cgbrdf file, relative to the scene file");
        }
        material.table = tables.read(node.get("table"));
        p.table = &material.table->view;
    } else if (node.has("table")) {
        node.get("table").error("only a \"tabulated\" material takes a table (this one is \"" +
                                std::string(toString(material.model)) + "\")");
    }
    return material;
}

// Exact, so that two different sizes never share a cache entry (std::to_string keeps
// only six decimals).
std::string keyOf(float x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%a", static_cast<double>(x));
    return buffer;
}

// Procedural meshes by name, or an OBJ file relative to the scene file's folder.
// Identical specifications share one mesh.
class MeshCache {
public:
    explicit MeshCache(std::filesystem::path base) : base_(std::move(base)) {}

    std::shared_ptr<const Mesh> read(const json::Node& node) {
        if (node.isString()) {
            const std::string text = node.string();
            if (text.size() > 4 && text.substr(text.size() - 4) == ".obj") return file(node, text);
            return procedural(node, text, nullptr);
        }
        node.allowKeys({"type", "file", "segments", "rings", "radius", "subdivisions", "size",
                        "divisions", "major_radius", "minor_radius", "sides"});
        const std::string type = node.get("type").string();
        if (type == "obj") return file(node, node.get("file").string());
        return procedural(node, type, &node);
    }

private:
    std::shared_ptr<const Mesh> file(const json::Node& node, const std::string& relative) {
        const std::filesystem::path path = (base_ / relative).lexically_normal();
        const std::string key = "obj:" + path.string();
        if (auto it = cache_.find(key); it != cache_.end()) return it->second;
        if (!std::filesystem::exists(path)) {
            node.error("mesh file " + path.string() + " does not exist (paths are relative to the scene file)");
        }
        if (std::filesystem::is_directory(path)) {
            node.error("mesh file " + path.string() + " is a folder, not an OBJ file (paths are relative to the scene file)");
        }
        auto mesh = std::make_shared<const Mesh>(loadObj(path.string()));
        cache_[key] = mesh;
        return mesh;
    }

    std::shared_ptr<const Mesh> procedural(const json::Node& node, const std::string& type,
                                           const json::Node* params) {
        auto integer = [&](const char* key, int fallback, int lo, int hi) {
            return params ? params->integer(key, fallback, lo, hi) : fallback;
        };
        auto number = [&](const char* key, double fallback, double lo, double hi) {
            return static_cast<float>(params ? params->number(key, fallback, lo, hi) : fallback);
        };
        Mesh mesh;
        std::string key = type;
        if (type == "uv-sphere" || type == "sphere") {
            const int segments = integer("segments", 64, 3, 4096);
            const int rings = integer("rings", std::max(2, segments / 2), 2, 4096);
            const float radius = number("radius", 1.0, 1e-6, 1e6);
            key += ":" + std::to_string(segments) + ":" + std::to_string(rings) + ":" + keyOf(radius);
            if (auto it = cache_.find(key); it != cache_.end()) return it->second;
            mesh = makeUvSphere(segments, rings, radius);
        } else if (type == "icosphere") {
            const int subdivisions = integer("subdivisions", 3, 0, 8);
            const float radius = number("radius", 1.0, 1e-6, 1e6);
            key += ":" + std::to_string(subdivisions) + ":" + keyOf(radius);
            if (auto it = cache_.find(key); it != cache_.end()) return it->second;
            mesh = makeIcosphere(subdivisions, radius);
        } else if (type == "plane") {
            const float size = number("size", 2.0, 1e-6, 1e6);
            const int divisions = integer("divisions", 1, 1, 4096);
            key += ":" + keyOf(size) + ":" + std::to_string(divisions);
            if (auto it = cache_.find(key); it != cache_.end()) return it->second;
            mesh = makePlane(size, divisions);
        } else if (type == "cube") {
            const float size = number("size", 2.0, 1e-6, 1e6);
            key += ":" + keyOf(size);
            if (auto it = cache_.find(key); it != cache_.end()) return it->second;
            mesh = makeCube(size);
        } else if (type == "torus") {
            const float major = number("major_radius", 1.0, 1e-6, 1e6);
            const float minor = number("minor_radius", 0.35, 1e-6, 1e6);
            const int segments = integer("segments", 64, 3, 4096);
            const int sides = integer("sides", 32, 3, 4096);
            if (!(minor < major)) node.error("minor_radius must be smaller than major_radius");
            key += ":" + keyOf(major) + ":" + keyOf(minor) + ":" +
                   std::to_string(segments) + ":" + std::to_string(sides);
            if (auto it = cache_.find(key); it != cache_.end()) return it->second;
            mesh = makeTorus(major, minor, segments, sides);
        } else {
            node.error("unknown mesh \"" + type +
                       "\"; expected uv-sphere, icosphere, plane, cube, torus, or a file ending in .obj");
        }
        auto shared = std::make_shared<const Mesh>(std::move(mesh));
        cache_[key] = shared;
        return shared;
    }

    std::filesystem::path base_;
    std::map<std::string, std::shared_ptr<const Mesh>> cache_;
};

glm::mat4 readTransform(const json::Node& object) {
    glm::mat4 m(1.0f);
    if (object.has("translate")) m = glm::translate(m, object.get("translate").vec3());
    if (object.has("rotate")) {
        // One rotation {"axis": [x, y, z], "degrees": a}, or a list of them applied in order.
        const json::Node rotate = object.get("rotate");
        auto apply = [&](const json::Node& r) {
            r.allowKeys({"axis", "degrees"});
            const glm::vec3 axis = r.get("axis").vec3();
            if (glm::length(axis) < 1e-6f) r.get("axis").error("the rotation axis must not be zero");
            const float degrees = static_cast<float>(r.get("degrees").number());
            return glm::rotate(glm::mat4(1.0f), glm::radians(degrees), glm::normalize(axis));
        };
        glm::mat4 rotation(1.0f);
        if (rotate.isArray()) {
            for (size_t i = 0; i < rotate.size(); ++i) rotation = apply(rotate[i]) * rotation;
        } else {
            rotation = apply(rotate);
        }
        m = m * rotation;
    }
    if (object.has("scale")) {
        const json::Node scale = object.get("scale");
        glm::vec3 s = scale.isNumber() ? glm::vec3(static_cast<float>(scale.number())) : scale.vec3();
        // A zero or negative scale flips or flattens the mesh and breaks its normals.
        if (!(s.x > 0.0f && s.y > 0.0f && s.z > 0.0f)) scale.error("expected scale factors > 0");
        m = glm::scale(m, s);
    }
    return m;
}

}  // namespace

const char* toString(ReflectionModel model) {
    for (const ReflectionModelInfo& entry : kReflectionModels) {
        if (entry.model == model) return entry.name;
    }
    return "?";
}

const char* toString(ShadingMode mode) {
    for (const auto& entry : kModes) {
        if (entry.mode == mode) return entry.name;
    }
    return "?";
}

bool parseReflectionModel(const std::string& text, ReflectionModel& out) {
    for (const ReflectionModelInfo& entry : kReflectionModels) {
        if (text == entry.name) {
            out = entry.model;
            return true;
        }
    }
    return false;
}

bool parseShadingMode(const std::string& text, ShadingMode& out) {
    for (const auto& entry : kModes) {
        if (text == entry.name) {
            out = entry.mode;
            return true;
        }
    }
    return false;
}

glm::mat4 Camera::view() const { return glm::lookAt(eye, target, up); }

glm::mat4 Camera::projection(float aspect) const {
    return glm::perspective(glm::radians(fovY), aspect, nearPlane, farPlane);
}

namespace {

// `path` names the scene in messages; mesh files are relative to `baseDir`.
Scene readScene(const nlohmann::json& document, const std::string& path, const std::string& baseDir) {
    const json::Node root(document, path);
    root.allowKeys({"image", "camera", "background", "ambient", "lights", "environment", "materials", "objects",
                    "comment"});

    Scene scene;
    scene.path = path;
    if (root.has("image")) {
        const json::Node image = root.get("image");
        image.allowKeys({"width", "height"});
        scene.width = image.integer("width", scene.width, 1, 8192);
        scene.height = image.integer("height", scene.height, 1, 8192);
    }

    if (root.has("camera")) {
        const json::Node camera = root.get("camera");
        camera.allowKeys({"eye", "target", "up", "fov_y", "near", "far"});
        Camera& c = scene.camera;
        c.eye = camera.vec3("eye", c.eye);
        c.target = camera.vec3("target", c.target);
        c.up = camera.vec3("up", c.up);
        c.fovY = static_cast<float>(camera.number("fov_y", c.fovY, 1.0, 179.0));
        c.nearPlane = static_cast<float>(camera.number("near", c.nearPlane, 1e-6, 1e9));
        c.farPlane = static_cast<float>(camera.number("far", c.farPlane, 1e-6, 1e9));
        if (!(c.farPlane > c.nearPlane)) camera.error("far must be greater than near");
        const glm::vec3 forward = c.target - c.eye;
        if (glm::length(forward) < 1e-6f) camera.error("eye and target must differ");
        if (glm::length(glm::cross(forward, c.up)) < 1e-6f * glm::length(forward) * glm::length(c.up)) {
            camera.error("up must not be parallel to the viewing direction (target - eye)");
        }
    }

    scene.background = root.colour("background", scene.background);
    scene.ambient = root.colour("ambient", scene.ambient);

    if (root.has("lights")) {
        const json::Node lights = root.get("lights");
        for (size_t i = 0; i < lights.size(); ++i) {
            const json::Node node = lights[i];
            Light light;
            const json::Node type = node.get("type");
            if (type.string() == "point") {
                node.allowKeys({"type", "position", "intensity"});
                light.type = Light::Type::Point;
                light.position = node.get("position").vec3();
                light.intensity = node.get("intensity").colour();
            } else if (type.string() == "directional") {
                node.allowKeys({"type", "direction", "irradiance"});
                light.type = Light::Type::Directional;
                const json::Node direction = node.get("direction");
                light.direction = direction.vec3();
                if (glm::length(light.direction) < 1e-6f) direction.error("the direction must not be zero");
                light.direction = glm::normalize(light.direction);
                light.intensity = node.get("irradiance").colour();
            } else {
                type.error("unknown light type \"" + type.string() + "\"; expected point or directional");
            }
            scene.lights.push_back(light);
        }
    }

    if (root.has("environment")) {
        // Outside the assignments' model (cg/environment_light.h): only a scene that asks.
        const json::Node node = root.get("environment");
        if (!node.isObject()) node.error("expected an object, e.g. {\"type\": \"sky\", \"intensity\": 1}");
        node.allowKeys({"type", "intensity"});
        const json::Node type = node.get("type");
        if (type.string() != "sky") type.error("unknown environment type \"" + type.string() + "\"; expected sky");
        scene.environment = bakedSky(static_cast<float>(node.number("intensity", 1.0, 0.0, 1e3)));
    }

    std::map<std::string, int> materialIndex;
    TableCache tables{std::filesystem::path(baseDir)};
    if (root.has("materials")) {
        const json::Node materials = root.get("materials");
        if (!materials.isObject()) materials.error("expected an object of named materials");
        for (auto it = materials.raw().begin(); it != materials.raw().end(); ++it) {
            const json::Node node = materials.get(it.key());
            materialIndex[it.key()] = static_cast<int>(scene.materials.size());
            scene.materials.push_back(readMaterial(node, it.key(), tables));
        }
    }

    MeshCache meshes{std::filesystem::path(baseDir)};
    const json::Node objects = root.get("objects");
    if (objects.size() == 0) objects.error("a scene needs at least one object");
    for (size_t i = 0; i < objects.size(); ++i) {
        const json::Node node = objects[i];
        node.allowKeys({"name", "mesh", "translate", "rotate", "scale", "material", "shading"});
        SceneObject object;
        object.name = node.string("name", "object " + std::to_string(i));
        object.mesh = meshes.read(node.get("mesh"));
        object.modelMatrix = readTransform(node);
        const json::Node material = node.get("material");
        if (material.isString()) {
            auto it = materialIndex.find(material.string());
            if (it == materialIndex.end()) {
                material.error("no material named \"" + material.string() + "\" in materials");
            }
            object.material = it->second;
        } else {
            object.material = static_cast<int>(scene.materials.size());
            scene.materials.push_back(readMaterial(material, object.name, tables));
        }
        if (node.has("shading")) {
            const json::Node shading = node.get("shading");
            if (!parseShadingMode(shading.string(), object.shading)) {
                shading.error("unknown shading mode \"" + shading.string() + "\"; expected one of: " +
                              allNames(kModes));
            }
        }
        scene.objects.push_back(std::move(object));
    }
    return scene;
}

}  // namespace

Scene loadScene(const std::string& path) {
    return readScene(json::parseFile(path), path, std::filesystem::path(path).parent_path().string());
}

Scene parseScene(const std::string& text, const std::string& nameForMessages, const std::string& baseDir) {
    return readScene(json::parseText(text, nameForMessages), nameForMessages, baseDir);
}

}  // namespace cg
