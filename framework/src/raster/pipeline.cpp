#include "cg/raster/pipeline.h"

#include "cg/environment.h"
#include "cg/environment_light.h"
#include "cg/parallel.h"
#include "cg/math.h"

#include <glm/glm.hpp>

namespace cg::raster {

namespace {


// What a fragment stage reads; it lives until the frame is resolved.
struct DrawData {
    const CourseApi* api = nullptr;
    ShadingUniforms uniforms;
    std::vector<glm::vec3> triangleColours;  // flat
    // The scene's environment light and how this object answers it; null where the scene
    // has none (cg/environment_light.h: the framework's term, added to the stages' colour).
    const EnvironmentLight* environment = nullptr;
    EnvironmentResponse environmentResponse;
    glm::vec3 environmentTerm(glm::vec3 p, glm::vec3 n) const {
        return cg::environmentTerm(*environment, environmentResponse, uniforms.material, p, n, uniforms.eye);
    }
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

// The same plus the environment's term at the interpolated position and normal that the
// module's fragment stage was given. The GL path's wrapper (gl/renderer.cpp) carries the
// framework's own transform of the vertex instead (a draw holds at most kMaxAttributes
// floats here): the same values wherever phongVertex is right.
glm::vec3 phongEnvironmentFragment(const float* a, uint32_t triangle, const void* user) {
    const DrawData& d = *static_cast<const DrawData*>(user);
    return phongFragment(a, triangle, user) +
           d.environmentTerm(glm::vec3(a[0], a[1], a[2]), glm::vec3(a[3], a[4], a[5]));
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

ShadingUniforms shadingUniforms(const Frame& frame, const FrameObject& object) {
    ShadingUniforms u;
    u.model = object.model;
    u.normalMatrix = object.normalMatrix;
    u.viewProjection = frame.viewProjection;
    u.eye = frame.eye;
    u.reflectionModel = object.reflectionModel;
    u.material = object.material;
    u.ambient = frame.ambient;
    u.pointLights = frame.pointLights.data();
    u.pointLightCount = static_cast<int>(frame.pointLights.size());
    u.directionalLights = frame.directionalLights.data();
    u.directionalLightCount = static_cast<int>(frame.directionalLights.size());
    return u;
}

SoftwareRenderer::SoftwareRenderer(const CourseModule& module, PipelineOptions options)
    : module_(module), options_(options), rasterizer_(options.threads) {}

Image SoftwareRenderer::render(const Frame& frame) {
    const CourseApi& api = module_.api();
    const glm::mat4& viewProjection = frame.viewProjection;

    rasterizer_.begin(frame.width, frame.height, frame.background);
    std::vector<std::unique_ptr<DrawData>> draws;
    for (const FrameObject& object : frame.objects) {
        auto data = std::make_unique<DrawData>();
        data->api = &api;
        data->uniforms = shadingUniforms(frame, object);
        const ShadingUniforms& u = data->uniforms;
        if (frame.environment && !object.mirror) {
            data->environmentResponse = environmentResponse(object.reflectionModel, object.material);
            if (data->environmentResponse.kind != EnvironmentKind::None) data->environment = frame.environment.get();
        }
        const DrawData& draw = *data;

        const Mesh& mesh = *object.mesh;
        std::vector<Vertex> vertices(mesh.positions.size());
        DrawOptions options;
        options.interpolation = options_.interpolation;
        FragmentFunction fragment = nullptr;
        auto vertexInput = [&](size_t i) {
            return VertexInput{mesh.positions[i], i < mesh.normals.size() ? mesh.normals[i] : glm::vec3(0, 1, 0)};
        };
        switch (object.shading) {
            case ShadingMode::Flat: {
                // The clip positions are the framework's; the colour, one per triangle, the module's.
                const glm::mat4 toClip = viewProjection * object.model;
                parallelFor(vertices.size(), [&](size_t i) {
                    vertices[i].clip = toClip * glm::vec4(mesh.positions[i], 1.0f);
                });
                data->triangleColours.resize(mesh.triangles.size());
                parallelFor(mesh.triangles.size(), [&](size_t t) {
                    const glm::uvec3 tri = mesh.triangles[t];
                    data->triangleColours[t] = api.flatColour(u, mesh.positions[tri.x], mesh.positions[tri.y],
                                                              mesh.positions[tri.z]);
                });
                if (draw.environment) {
                    // At the centroid with the face normal, where the flat stage lights the
                    // triangle (the GL path uploads the same centroid and normal).
                    parallelFor(mesh.triangles.size(), [&](size_t t) {
                        const glm::uvec3 tri = mesh.triangles[t];
                        const glm::vec3 p[3] = {mesh.positions[tri.x], mesh.positions[tri.y], mesh.positions[tri.z]};
                        const glm::vec3 c = glm::cross(p[1] - p[0], p[2] - p[0]);
                        const float length = glm::length(c);
                        const glm::vec3 n = length > 0.0f ? c / length : glm::vec3(0.0f);
                        const glm::vec3 centroid = (p[0] + p[1] + p[2]) / 3.0f;
                        data->triangleColours[t] += draw.environmentTerm(glm::vec3(object.model * glm::vec4(centroid, 1.0f)),
                                                                         u.normalMatrix * n);
                    });
                }
                options.attributeCount = 0;
                fragment = flatFragment;
                break;
            }
            case ShadingMode::Gouraud:
                parallelFor(vertices.size(), [&](size_t i) {
                    const Varyings out = api.gouraudVertex(u, vertexInput(i));
                    vertices[i].clip = out.clipPosition;
                    glm::vec3 colour = out.colour;
                    if (draw.environment) {  // per vertex, where Gouraud lights
                        const VertexInput in = vertexInput(i);
                        colour += draw.environmentTerm(glm::vec3(object.model * glm::vec4(in.position, 1.0f)),
                                                       u.normalMatrix * in.normal);
                    }
                    for (int c = 0; c < 3; ++c) vertices[i].attributes[c] = colour[c];
                });
                options.attributeCount = 3;
                fragment = gouraudFragment;
                break;
            case ShadingMode::Phong:
                if (object.mirror) {
                    // The framework's vertex stage, as cg/surface.vert.
                    const glm::mat4 model = object.model;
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
                    fragment = draw.environment ? phongEnvironmentFragment : phongFragment;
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
