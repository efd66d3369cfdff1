#include "cg/gl/renderer.h"
#include "cg/environment_light.h"
#include "cg/reflection_models.h"

#include <algorithm>
#include <glad/gl.h>
#include <glm/gtc/type_ptr.hpp>
#include <regex>

namespace cg::gl {

// ---------------------------------------------------------------------------
Framebuffer::Framebuffer(int width, int height) : width_(width), height_(height) {
    glGenFramebuffers(1, &framebuffer_);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glGenTextures(1, &colour_);
    glBindTexture(GL_TEXTURE_2D, colour_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour_, 0);
    glGenRenderbuffers(1, &depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        throw Error("cannot create a " + std::to_string(width) + "x" + std::to_string(height) +
                    " float framebuffer (status " + std::to_string(status) + ")");
    }
}

Framebuffer::~Framebuffer() {
    glDeleteFramebuffers(1, &framebuffer_);
    glDeleteTextures(1, &colour_);
    glDeleteRenderbuffers(1, &depth_);
}

void Framebuffer::bind() const {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glViewport(0, 0, width_, height_);
}

Image Framebuffer::read() const {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    std::vector<float> rgb(static_cast<size_t>(width_) * height_ * 3);
    glReadPixels(0, 0, width_, height_, GL_RGB, GL_FLOAT, rgb.data());
    Image image(width_, height_);
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        image.pixels[i] = glm::vec3(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
    }
    image.flipVertical();
    return image;
}

// ---------------------------------------------------------------------------
struct SceneRenderer::Program {
    GLuint id = 0;
    std::vector<TodoHit> todos;
    ~Program() {
        releaseProgram(id);
    }
    GLint uniform(const char* name) const { return glGetUniformLocation(id, name); }
};

struct SceneRenderer::GpuMesh {
    GLuint vao = 0, vbo = 0, ebo = 0;
    GLsizei indexCount = 0;  // indices, or vertices when not indexed
    bool indexed = true;
    std::shared_ptr<const Mesh> keepAlive;
    ~GpuMesh() {
        glDeleteVertexArrays(1, &vao);
        glDeleteBuffers(1, &vbo);
        glDeleteBuffers(1, &ebo);
    }
};

struct SceneRenderer::GpuTable {
    GLuint texture = 0;
    std::shared_ptr<const SceneTable> keepAlive;
    ~GpuTable() { glDeleteTextures(1, &texture); }
};

struct SceneRenderer::GpuEnvironment {
    GLuint sharp = 0, blurred = 0;
    std::shared_ptr<const EnvironmentLight> keepAlive;
    ~GpuEnvironment() {
        glDeleteTextures(1, &sharp);
        glDeleteTextures(1, &blurred);
    }
};

SceneRenderer::SceneRenderer(ShaderLibrary library, RendererOptions options)
    : library_(std::move(library)), options_(options) {}
SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::reloadShaders() { programs_.clear(); }

unsigned uploadBrdfTable(const BrdfTable& t, int unit) {
    if (t.thetaCount < 2 || t.phiCount < 2 || t.values == nullptr) {
        throw Error("a tabulated material's table has " + std::to_string(t.thetaCount) + " x " +
                    std::to_string(t.phiCount) + " nodes; it needs at least 2 x 2");
    }
    std::vector<float> texels(static_cast<size_t>(t.thetaCount) * t.thetaCount * t.phiCount * 3);
    size_t at = 0;
    for (int i = 0; i < t.thetaCount; ++i) {
        for (int j = 0; j < t.thetaCount; ++j) {
            for (int k = 0; k < t.phiCount; ++k) {
                const glm::vec3 v = i <= j ? t.node(i, j, k) : t.node(j, i, k);
                texels[at++] = v.r;
                texels[at++] = v.g;
                texels[at++] = v.b;
            }
        }
    }
    GLuint texture = 0;
    glGenTextures(1, &texture);
    glActiveTexture(GL_TEXTURE0 + unit);
    glBindTexture(GL_TEXTURE_3D, texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexImage3D(GL_TEXTURE_3D, 0, GL_RGB32F, t.phiCount, t.thetaCount, t.thetaCount, 0, GL_RGB, GL_FLOAT,
                 texels.data());
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAX_LEVEL, 0);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) {
        glTexParameteri(GL_TEXTURE_3D, wrap, GL_CLAMP_TO_EDGE);
    }
    glActiveTexture(GL_TEXTURE0);
    return texture;
}

void bindBrdfTable(unsigned program, unsigned texture, const BrdfTable& table, int unit) {
    glActiveTexture(GL_TEXTURE0 + unit);
    glBindTexture(GL_TEXTURE_3D, texture);
    glActiveTexture(GL_TEXTURE0);
    glUniform1i(glGetUniformLocation(program, "uBrdfTable"), unit);
    glUniform1i(glGetUniformLocation(program, "uBrdfThetaCount"), table.thetaCount);
    glUniform1i(glGetUniformLocation(program, "uBrdfPhiCount"), table.phiCount);
}

const SceneRenderer::GpuTable& SceneRenderer::table(const FrameObject& object) {
    const BrdfTable* source = object.material.table;
    // Cached by address only while the texture holds the table's owner: a table nobody
    // owns here (a material made by hand) may be freed and its address reused, so it is
    // uploaded again for each draw.
    const bool owned = object.table != nullptr && &object.table->view == source;
    auto it = tables_.find(source);
    if (owned && it != tables_.end()) return *it->second;
    auto gpu = std::make_unique<GpuTable>();
    gpu->texture = uploadBrdfTable(*source, kBrdfTableUnit);
    if (!owned) {
        transientTables_.push_back(std::move(gpu));
        return *transientTables_.back();
    }
    gpu->keepAlive = object.table;
    return *(tables_[source] = std::move(gpu));
}

// The baked maps as GL_RGB32F textures: two 2D arrays, the sharp levels (0 and 1) and the
// blurred ones (2 to 5), each of one size; no mipmaps. cg/environment_light.glsl reads
// texels with texelFetch and filters them itself (it says why), so the filter state is
// only nearest. Uploaded once per environment.
const SceneRenderer::GpuEnvironment& SceneRenderer::environment(const std::shared_ptr<const EnvironmentLight>& source) {
    auto it = environments_.find(source.get());
    if (it != environments_.end()) return *it->second;
    auto gpu = std::make_unique<GpuEnvironment>();
    gpu->keepAlive = source;
    const auto upload = [&](GLuint& texture, int unit, int first, int count) {
        const LatLongMap& size = source->level(first);
        glActiveTexture(GL_TEXTURE0 + unit);
        glGenTextures(1, &texture);
        glBindTexture(GL_TEXTURE_2D_ARRAY, texture);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_RGB32F, size.width, size.height, count, 0, GL_RGB, GL_FLOAT, nullptr);
        for (int layer = 0; layer < count; ++layer) {
            glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, layer, size.width, size.height, 1, GL_RGB, GL_FLOAT,
                            source->level(first + layer).texels.data());
        }
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_LEVEL, 0);
    };
    upload(gpu->sharp, kEnvironmentSharpUnit, 0, EnvironmentLight::kSharpLevels);
    upload(gpu->blurred, kEnvironmentBlurredUnit, EnvironmentLight::kSharpLevels,
           EnvironmentLight::kLevels - EnvironmentLight::kSharpLevels);
    glActiveTexture(GL_TEXTURE0);
    return *(environments_[source.get()] = std::move(gpu));
}

std::vector<TodoHit> SceneRenderer::todos() const {
    std::vector<TodoHit> all;
    for (const auto& [key, program] : programs_) {
        for (const TodoHit& todo : program->todos) {
            bool known = false;
            for (const TodoHit& t : all) known = known || (t.file == todo.file && t.line == todo.line);
            if (!known) all.push_back(todo);
        }
    }
    return all;
}

namespace {

struct LightCounts {
    int point = 0;
    int directional = 0;
};

LightCounts countLights(const Frame& frame) {
    return {static_cast<int>(frame.pointLights.size()), static_cast<int>(frame.directionalLights.size())};
}

// Which shader pair draws which object: assignment 1's mirror is the framework's own;
// every other model is drawn by the student's shaders of the object's shading mode.
void programFiles(const FrameObject& object, std::string& vertex, std::string& fragment) {
    if (object.mirror) {
        vertex = "cg/surface.vert";
        fragment = "cg/mirror.frag";
        return;
    }
    const ShadingMode mode = object.shading;
    const char* name = mode == ShadingMode::Flat ? "flat" : mode == ShadingMode::Gouraud ? "gouraud" : "phong";
    vertex = std::string(name) + ".vert";
    fragment = std::string(name) + ".frag";
}

// The model's number in cg/brdf_dispatch.glsl.
int modelNumber(ReflectionModel model) { return glslModelNumber(model); }

// Whether an object reads a measured table: only then is the student's measured.glsl
// compiled in (CG_TABULATED), so that a scene without one neither pays for it nor needs
// assignment 4 done.
bool readsTable(const FrameObject& object) {
    return !object.mirror && object.reflectionModel == ReflectionModel::Tabulated && object.material.table != nullptr;
}

// Whether the framework adds the environment's term to this object (cg/environment_light.h):
// only then are its stages wrapped (environmentWrapper), so a scene without one compiles
// exactly the student's shaders.
bool addsEnvironment(const Frame& frame, const FrameObject& object) {
    return frame.environment && !object.mirror &&
           environmentResponse(object.reflectionModel, object.material).kind != EnvironmentKind::None;
}

// The student's stage, renamed by the preprocessor, called from the framework's main,
// which then adds the term where the mode lights. The framework's own varyings carry what
// it needs, computed from the framework's attributes (names the framework binds), so that
// only the fragment stage's output is the student's name (`output`, found in its text):
// Phong: the world position and normal, the term per pixel; Gouraud: the term per vertex,
// interpolated; flat: the term at the centroid with the face normal, not interpolated.
// (The C++ twin is in raster/pipeline.cpp.) The student's files are unchanged and keep
// their own file and line in messages.
std::string environmentWrapper(const std::string& name, ShadingMode mode, bool vertexStage,
                               const std::string& output) {
    std::string declarations, add;
    if (vertexStage) {
        if (mode == ShadingMode::Phong) {
            declarations = "out vec3 cgEnvPosition;\nout vec3 cgEnvNormal;\n";
            add = "    cgEnvPosition = (uModel * vec4(aPosition, 1.0)).xyz;\n    cgEnvNormal = uNormalMatrix * aNormal;\n";
        } else if (mode == ShadingMode::Gouraud) {
            declarations = "out vec3 cgEnvColour;\n";
            add = "    cgEnvColour = cgEnvironmentTerm((uModel * vec4(aPosition, 1.0)).xyz, uNormalMatrix * aNormal);\n";
        } else {
            declarations = "flat out vec3 cgEnvColour;\n";
            add = "    cgEnvColour = cgEnvironmentTerm((uModel * vec4(aCentroid, 1.0)).xyz, uNormalMatrix * aFaceNormal);\n";
        }
    } else if (mode == ShadingMode::Phong) {
        declarations = "in vec3 cgEnvPosition;\nin vec3 cgEnvNormal;\n";
        add = "    " + output + ".rgb += cgEnvironmentTerm(cgEnvPosition, cgEnvNormal);\n";
    } else {
        declarations = mode == ShadingMode::Flat ? "flat in vec3 cgEnvColour;\n" : "in vec3 cgEnvColour;\n";
        add = "    " + output + ".rgb += cgEnvColour;\n";
    }
    return "#define main cgStudentMain\n#include \"" + name + "\"\n#undef main\n#include \"cg/environment_light.glsl\"\n" +
           declarations + "void main() {\n    cgStudentMain();\n" + add + "}\n";
}

// The name of the fragment stage's `out vec4` (any name: framework/shaders/cg/README.md),
// or empty where its text declares none.
std::string fragmentOutput(const std::string& text) {
    static const std::regex declaration(R"((?:^|[;\s)])out\s+(?:(?:highp|mediump|lowp)\s+)?vec4\s+([A-Za-z_]\w*)\s*;)");
    std::smatch match;
    return std::regex_search(text, match, declaration) ? match[1].str() : std::string();
}

}  // namespace

const SceneRenderer::Program& SceneRenderer::program(const Frame& frame, const FrameObject& object) {
    std::string vertex, fragment;
    programFiles(object, vertex, fragment);
    std::string prologue;
    if (options_.specialize) {
        const LightCounts lights = countLights(frame);
        prologue = "#define CG_NUM_POINT_LIGHTS " + std::to_string(lights.point) +
                   "\n#define CG_POINT_LIGHT_CAPACITY " + std::to_string(std::max(lights.point, 1)) +
                   "\n#define CG_NUM_DIR_LIGHTS " + std::to_string(lights.directional) +
                   "\n#define CG_DIR_LIGHT_CAPACITY " + std::to_string(std::max(lights.directional, 1)) +
                   "\n#define CG_MODEL " + std::to_string(modelNumber(object.reflectionModel)) + "\n";
    } else {
        const std::string capacity = std::to_string(kMaxDynamicLights);
        prologue = "#define CG_DYNAMIC 1\n#define CG_NUM_POINT_LIGHTS uPointLightCount\n#define CG_POINT_LIGHT_CAPACITY " +
                   capacity + "\n#define CG_NUM_DIR_LIGHTS uDirLightCount\n#define CG_DIR_LIGHT_CAPACITY " + capacity +
                   "\n#define CG_MODEL -1\n";
    }
    const bool tabulated = readsTable(object);
    if (tabulated) prologue += "#define CG_TABULATED 1\n";
    const bool environment = addsEnvironment(frame, object);
    if (environment) prologue += "#define CG_ENVIRONMENT 1\n";
    const std::string key = vertex + "|" + fragment + "|" + prologue;
    auto it = programs_.find(key);
    if (it != programs_.end()) return *it->second;
    // measured.glsl comes first, so that cg/brdf_dispatch.glsl (through the stage's own
    // includes) finds tabulatedBrdf defined; each file is included once.
    std::string output;
    if (environment) {
        output = fragmentOutput(library_.assemble(fragment, prologue).text);
        if (output.empty()) {
            throw Error(frame.scenePath + ": the environment light adds its term to the fragment stage's output, but " +
                        fragment + " declares no `out vec4`");
        }
    }
    const auto assemble = [&](const std::string& name) {
        if (environment) {
            return library_.assembleText(environmentWrapper(name, object.shading, name == vertex, output),
                                         "the environment light's wrapper of " + name, prologue);
        }
        if (!tabulated) return library_.assemble(name, prologue);
        return library_.assembleText("#include \"measured.glsl\"\n#include \"" + name + "\"\n", name, prologue);
    };
    const ShaderSource vs = assemble(vertex);
    const ShaderSource fs = assemble(fragment);
    auto compiled = std::make_unique<Program>();
    compiled->id = compileProgram(vs, fs);
    compiled->todos = vs.todos;
    compiled->todos.insert(compiled->todos.end(), fs.todos.begin(), fs.todos.end());
    return *(programs_[key] = std::move(compiled));
}

// Only what the shading mode reads is uploaded: positions and normals,
// indexed, for Gouraud, Phong and the mirror; for flat shading each triangle's own three
// vertices with its face normal and centroid (the vertex stage lights the centroid).
const SceneRenderer::GpuMesh& SceneRenderer::mesh(const std::shared_ptr<const Mesh>& source, bool perTriangle) {
    const auto key = std::make_pair(source.get(), perTriangle);
    auto it = meshes_.find(key);
    if (it != meshes_.end()) return *it->second;
    auto gpu = std::make_unique<GpuMesh>();
    gpu->keepAlive = source;
    const Mesh& m = *source;
    std::vector<float> vertices;
    glGenVertexArrays(1, &gpu->vao);
    glBindVertexArray(gpu->vao);
    glGenBuffers(1, &gpu->vbo);
    glBindBuffer(GL_ARRAY_BUFFER, gpu->vbo);
    if (perTriangle) {
        vertices.reserve(m.triangles.size() * 27);
        for (const glm::uvec3& t : m.triangles) {
            const glm::vec3 p[3] = {m.positions[t.x], m.positions[t.y], m.positions[t.z]};
            const glm::vec3 c = glm::cross(p[1] - p[0], p[2] - p[0]);
            const float length = glm::length(c);
            const glm::vec3 n = length > 0.0f ? c / length : glm::vec3(0.0f);
            const glm::vec3 centroid = (p[0] + p[1] + p[2]) / 3.0f;
            for (const glm::vec3& q : p) {
                vertices.insert(vertices.end(), {q.x, q.y, q.z, n.x, n.y, n.z, centroid.x, centroid.y, centroid.z});
            }
        }
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(),
                     GL_STATIC_DRAW);
        const GLsizei stride = 9 * sizeof(float);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
        glEnableVertexAttribArray(3);
        glVertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
        glEnableVertexAttribArray(4);
        glVertexAttribPointer(4, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(6 * sizeof(float)));
        gpu->indexCount = static_cast<GLsizei>(m.triangles.size() * 3);
        gpu->indexed = false;
    } else {
        vertices.reserve(m.positions.size() * 6);
        for (size_t i = 0; i < m.positions.size(); ++i) {
            const glm::vec3 p = m.positions[i];
            const glm::vec3 n = i < m.normals.size() ? m.normals[i] : glm::vec3(0.0f, 1.0f, 0.0f);
            vertices.insert(vertices.end(), {p.x, p.y, p.z, n.x, n.y, n.z});
        }
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(),
                     GL_STATIC_DRAW);
        const GLsizei stride = 6 * sizeof(float);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
        glGenBuffers(1, &gpu->ebo);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu->ebo);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.triangles.size() * sizeof(glm::uvec3)),
                     m.triangles.data(), GL_STATIC_DRAW);
        gpu->indexCount = static_cast<GLsizei>(m.triangles.size() * 3);
        gpu->indexed = true;
    }
    glBindVertexArray(0);
    return *(meshes_[key] = std::move(gpu));
}

void SceneRenderer::draw(const Frame& frame) {
    glClearColor(frame.background.r, frame.background.g, frame.background.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);

    const LightCounts lights = countLights(frame);
    for (const FrameObject& object : frame.objects) {
        const Program& p = program(frame, object);
        // The mirror's shading is Phong in the frame, so only a flat object of the
        // student's takes per-triangle data.
        const GpuMesh& gpu = mesh(object.mesh, object.shading == ShadingMode::Flat);
        glUseProgram(p.id);
        glUniformMatrix4fv(p.uniform("uModel"), 1, GL_FALSE, glm::value_ptr(object.model));
        glUniformMatrix4fv(p.uniform("uView"), 1, GL_FALSE, glm::value_ptr(frame.view));
        glUniformMatrix4fv(p.uniform("uProjection"), 1, GL_FALSE, glm::value_ptr(frame.projection));
        glUniformMatrix4fv(p.uniform("uViewProjection"), 1, GL_FALSE, glm::value_ptr(frame.viewProjection));
        glUniformMatrix3fv(p.uniform("uNormalMatrix"), 1, GL_FALSE, glm::value_ptr(object.normalMatrix));
        glUniform3fv(p.uniform("uCameraPosition"), 1, glm::value_ptr(frame.eye));
        glUniform3fv(p.uniform("uAmbient"), 1, glm::value_ptr(frame.ambient));
        glUniform3fv(p.uniform("uBackground"), 1, glm::value_ptr(frame.background));

        const Material& m = object.material;
        if (!options_.specialize) {
            glUniform1i(p.uniform("uReflectionModel"), modelNumber(object.reflectionModel));
            if (lights.point > kMaxDynamicLights || lights.directional > kMaxDynamicLights) {
                throw Error(frame.scenePath + ": the uber-shader holds at most " + std::to_string(kMaxDynamicLights) +
                            " lights of each kind");
            }
            glUniform1i(p.uniform("uPointLightCount"), lights.point);
            glUniform1i(p.uniform("uDirLightCount"), lights.directional);
        }
        glUniform3fv(p.uniform("uMaterial.ka"), 1, glm::value_ptr(m.ka));
        glUniform3fv(p.uniform("uMaterial.kd"), 1, glm::value_ptr(m.kd));
        glUniform3fv(p.uniform("uMaterial.ks"), 1, glm::value_ptr(m.ks));
        glUniform1f(p.uniform("uMaterial.shininess"), m.shininess);
        glUniform1f(p.uniform("uMaterial.roughness"), m.roughness);
        glUniform3fv(p.uniform("uMaterial.eta"), 1, glm::value_ptr(m.eta));
        glUniform3fv(p.uniform("uMaterial.k"), 1, glm::value_ptr(m.k));
        glUniform2fv(p.uniform("uMaterial.alpha"), 1, glm::value_ptr(m.alpha));
        if (readsTable(object)) bindBrdfTable(p.id, table(object).texture, *m.table, kBrdfTableUnit);
        if (addsEnvironment(frame, object)) {
            const GpuEnvironment& env = environment(frame.environment);
            const EnvironmentResponse response = environmentResponse(object.reflectionModel, m);
            glActiveTexture(GL_TEXTURE0 + kEnvironmentSharpUnit);
            glBindTexture(GL_TEXTURE_2D_ARRAY, env.sharp);
            glActiveTexture(GL_TEXTURE0 + kEnvironmentBlurredUnit);
            glBindTexture(GL_TEXTURE_2D_ARRAY, env.blurred);
            glActiveTexture(GL_TEXTURE0);
            glUniform1i(p.uniform("uEnvSharp"), kEnvironmentSharpUnit);
            glUniform1i(p.uniform("uEnvBlurred"), kEnvironmentBlurredUnit);
            glUniform1i(p.uniform("uEnvKind"), static_cast<int>(response.kind));
            glUniform1f(p.uniform("uEnvLevel"), response.level);
        }

        for (size_t i = 0; i < frame.pointLights.size(); ++i) {
            const std::string index = "[" + std::to_string(i) + "]";
            const PointLight& light = frame.pointLights[i];
            glUniform3fv(p.uniform(("uPointLightPosition" + index).c_str()), 1, glm::value_ptr(light.position));
            glUniform3fv(p.uniform(("uPointLightIntensity" + index).c_str()), 1, glm::value_ptr(light.intensity));
        }
        for (size_t i = 0; i < frame.directionalLights.size(); ++i) {
            const std::string index = "[" + std::to_string(i) + "]";
            const DirectionalLight& light = frame.directionalLights[i];
            glUniform3fv(p.uniform(("uDirLightDirection" + index).c_str()), 1, glm::value_ptr(light.direction));
            glUniform3fv(p.uniform(("uDirLightIrradiance" + index).c_str()), 1, glm::value_ptr(light.irradiance));
        }
        glBindVertexArray(gpu.vao);
        if (gpu.indexed) {
            glDrawElements(GL_TRIANGLES, gpu.indexCount, GL_UNSIGNED_INT, nullptr);
        } else {
            glDrawArrays(GL_TRIANGLES, 0, gpu.indexCount);
        }
    }
    glBindVertexArray(0);
    glUseProgram(0);
    transientTables_.clear();
}

Image SceneRenderer::render(const Frame& frame) {
    Framebuffer target(frame.width, frame.height);
    target.bind();
    draw(frame);
    glFinish();
    return target.read();
}

}  // namespace cg::gl
