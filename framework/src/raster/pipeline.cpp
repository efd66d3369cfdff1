#include "cg/raster/pipeline.h"

#include "cg/environment.h"
#include "cg/parallel.h"
#include "cg/math.h"

#include <glm/glm.hpp>
#include <glm/gtc/matrix_inverse.hpp>

namespace cg::raster {

namespace {


// What a fragment stage reads; it lives until the frame is resolved.
struct DrawData {
    const CourseApi* api = nullptr;
    ShadingUniforms uniforms;
    std::vector<glm::vec3> triangleColours;  // flat
};

glm::vec3 flatFragment(const float*, uint32_t triangle, const void* user) {
    return static_cast<const DrawData*>(user)->triangleColours[triangle];
}

glm::vec3 gouraudFragment(const float* a, uint32_t, const void*) { return glm::vec3(a[0], a[1], a[2]); }

glm::vec3 phongFragment(const float* a, uint32_t, const void* user) {
    const DrawData& d = *static_cast<const DrawData*>(user);
    Varyings v;
    v.worldPosition = glm::vec3(a[0], a[1], a[2]);
    v.worldNormal = glm::vec3(a[3], a[4], a[5]);
    return d.api->phongFragment(d.uniforms, v);
}

// Assignment 1's lit sphere, as cg/mirror.frag draws it: a Lambert base lit by the
// lights plus ks times the environment in the direction of the module's reflection().
glm::vec3 mirrorFragment(const float* a, uint32_t, const void* user) {
    const DrawData& d = *static_cast<const DrawData*>(user);
    const ShadingUniforms& u = d.uniforms;
    const glm::vec3 p(a[0], a[1], a[2]);
    glm::vec3 n(a[3], a[4], a[5]);
    const float length = glm::length(n);
    if (!(length > 0.0f)) return u.material.ka * u.ambient;
    n /= length;
    const glm::vec3 v = glm::normalize(u.eye - p);
    glm::vec3 colour = u.material.ka * u.ambient;
    for (int i = 0; i < u.pointLightCount; ++i) {
        const glm::vec3 toLight = u.pointLights[i].position - p;
        const float d2 = std::max(glm::dot(toLight, toLight), 1e-12f);
        const glm::vec3 l = toLight / std::sqrt(d2);
        colour += u.material.kd / kPiF * u.pointLights[i].intensity / d2 * std::max(glm::dot(n, l), 0.0f);
    }
    for (int i = 0; i < u.directionalLightCount; ++i) {
        colour += u.material.kd / kPiF * u.directionalLights[i].irradiance *
                  std::max(glm::dot(n, u.directionalLights[i].direction), 0.0f);
    }
    const glm::vec3 r = d.api->reflection(v, n);
    if (glm::dot(r, r) > 1e-12f) colour += u.material.ks * environment(glm::normalize(r));
    return colour;
}

}  // namespace

SceneLights sceneLights(const Scene& scene) {
    SceneLights lights;
    for (const Light& light : scene.lights) {
        if (light.type == Light::Type::Point) {
            lights.points.push_back({light.position, light.intensity});
        } else {
            lights.directionals.push_back({-light.direction, light.intensity});  // the stages get L, towards the light
        }
    }
    return lights;
}

ShadingUniforms shadingUniforms(const Scene& scene, const SceneObject& object, const SceneLights& lights,
                                float aspect) {
    const SceneMaterial& material = scene.materials.at(static_cast<size_t>(object.material));
    ShadingUniforms u;
    u.model = object.modelMatrix;
    u.normalMatrix = glm::inverseTranspose(glm::mat3(object.modelMatrix));
    u.viewProjection = scene.camera.projection(aspect) * scene.camera.view();
    u.eye = scene.camera.eye;
    u.reflectionModel = material.model;
    u.material = material.params;
    u.ambient = scene.ambient;
    u.pointLights = lights.points.data();
    u.pointLightCount = static_cast<int>(lights.points.size());
    u.directionalLights = lights.directionals.data();
    u.directionalLightCount = static_cast<int>(lights.directionals.size());
    return u;
}

SoftwareRenderer::SoftwareRenderer(const CourseModule& module, PipelineOptions options)
    : module_(module), options_(options), rasterizer_(options.threads) {}

Image SoftwareRenderer::render(const Scene& scene) { return render(scene, scene.width, scene.height); }

Image SoftwareRenderer::render(const Scene& scene, int width, int height) {
    const CourseApi& api = module_.api();
    const SceneLights lights = sceneLights(scene);
    const float aspect = static_cast<float>(width) / static_cast<float>(height);
    const glm::mat4 viewProjection = scene.camera.projection(aspect) * scene.camera.view();

    rasterizer_.begin(width, height, scene.background);
    std::vector<std::unique_ptr<DrawData>> draws;
    for (const SceneObject& object : scene.objects) {
        const SceneMaterial& material = scene.materials.at(static_cast<size_t>(object.material));
        auto data = std::make_unique<DrawData>();
        data->api = &api;
        data->uniforms = shadingUniforms(scene, object, lights, aspect);
        const ShadingUniforms& u = data->uniforms;

        const Mesh& mesh = *object.mesh;
        std::vector<Vertex> vertices(mesh.positions.size());
        DrawOptions options;
        options.interpolation = options_.interpolation;
        FragmentFunction fragment = nullptr;
        const ShadingMode mode = material.model == ReflectionModel::Mirror ? ShadingMode::Phong : object.shading;
        auto vertexInput = [&](size_t i) {
            return VertexInput{mesh.positions[i], i < mesh.normals.size() ? mesh.normals[i] : glm::vec3(0, 1, 0)};
        };
        switch (mode) {
            case ShadingMode::Flat: {
                // The clip positions are the framework's; the colour, one per triangle, the module's.
                const glm::mat4 toClip = viewProjection * object.modelMatrix;
                parallelFor(vertices.size(), [&](size_t i) {
                    vertices[i].clip = toClip * glm::vec4(mesh.positions[i], 1.0f);
                });
                data->triangleColours.resize(mesh.triangles.size());
                parallelFor(mesh.triangles.size(), [&](size_t t) {
                    const glm::uvec3 tri = mesh.triangles[t];
                    data->triangleColours[t] = api.flatColour(u, mesh.positions[tri.x], mesh.positions[tri.y],
                                                              mesh.positions[tri.z]);
                });
                options.attributeCount = 0;
                fragment = flatFragment;
                break;
            }
            case ShadingMode::Gouraud:
                parallelFor(vertices.size(), [&](size_t i) {
                    const Varyings out = api.gouraudVertex(u, vertexInput(i));
                    vertices[i].clip = out.clipPosition;
                    for (int c = 0; c < 3; ++c) vertices[i].attributes[c] = out.colour[c];
                });
                options.attributeCount = 3;
                fragment = gouraudFragment;
                break;
            case ShadingMode::Phong:
                if (material.model == ReflectionModel::Mirror) {
                    // The framework's vertex stage, as cg/surface.vert.
                    const glm::mat4 model = object.modelMatrix;
                    parallelFor(vertices.size(), [&](size_t i) {
                        const glm::vec4 world = model * glm::vec4(mesh.positions[i], 1.0f);
                        vertices[i].clip = viewProjection * world;
                        const glm::vec3 n = u.normalMatrix * vertexInput(i).normal;
                        for (int c = 0; c < 3; ++c) {
                            vertices[i].attributes[c] = world[c];
                            vertices[i].attributes[3 + c] = n[c];
                        }
                    });
                    fragment = mirrorFragment;
                } else {
                    parallelFor(vertices.size(), [&](size_t i) {
                        const Varyings out = api.phongVertex(u, vertexInput(i));
                        vertices[i].clip = out.clipPosition;
                        for (int c = 0; c < 3; ++c) {
                            vertices[i].attributes[c] = out.worldPosition[c];
                            vertices[i].attributes[3 + c] = out.worldNormal[c];
                        }
                    });
                    fragment = phongFragment;
                }
                options.attributeCount = 6;
                break;
        }
        rasterizer_.draw(std::move(vertices), mesh.triangles, options, fragment, data.get());
        draws.push_back(std::move(data));
    }
    return rasterizer_.finish();  // shades while the draws' data are still alive
}

}  // namespace cg::raster
