// Scene files and the JSON reader behind them: every error names the file and the key
// path (or the line and column of a syntax error).
#include "cg/brdf_table.h"
#include "cg/error.h"
#include "cg/json_util.h"
#include "cg/scene.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <filesystem>

using Catch::Matchers::Contains;

namespace {

// A valid scene with `objects` spliced in, written to a temp file; returns its path.
std::string sceneFile(const std::string& dir, const std::string& objects, const std::string& extra = "") {
    const std::string path = dir + "/scene.json";
    cg::test::writeText(path, R"({
  "image": {"width": 64, "height": 48},
  "camera": {"eye": [0, 0, 3], "target": [0, 0, 0]},
  "lights": [{"type": "point", "position": [1, 2, 3], "intensity": 10}],
  "materials": {"red": {"model": "lambert", "kd": [0.8, 0.1, 0.1]}},)" + extra + R"(
  "objects": )" + objects + "\n}\n");
    return path;
}

std::string errorOf(const std::string& path) {
    try {
        cg::loadScene(path);
    } catch (const cg::Error& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

TEST_CASE("JSON syntax errors name the line and the column", "[json]") {
    const std::string dir = cg::test::tempDir("json-syntax");
    cg::test::writeText(dir + "/bad.json", "{\n  \"a\": 1,\n  \"b\": [1, 2,, 3]\n}\n");
    try {
        cg::json::parseFile(dir + "/bad.json");
        FAIL("no error");
    } catch (const cg::Error& e) {
        CHECK_THAT(e.what(), Contains("bad.json:3:"));
        CHECK_THAT(e.what(), Contains("invalid JSON"));
    }
    CHECK_THROWS_WITH(cg::json::parseFile(dir + "/missing.json"), Contains("missing.json: cannot open"));
}

TEST_CASE("JSON nodes check types and ranges and say where", "[json]") {
    const nlohmann::json doc = nlohmann::json::parse(R"({"m": {"roughness": -1, "kd": [1, "x", 0], "n": 2.5}})");
    const cg::json::Node root(doc, "f.json");
    CHECK_THROWS_WITH(root.get("m").get("roughness").number(1e-4, 1.0),
                      "f.json: m.roughness: expected a number in [0.0001, 1], got -1");
    CHECK_THROWS_WITH(root.get("m").get("kd").colour(), Contains("m.kd[1]: expected a number"));
    CHECK_THROWS_WITH(root.get("m").get("n").integer(0, 10), Contains("m.n: expected a whole number"));
    CHECK_THROWS_WITH(root.get("m").get("absent"), "f.json: m.absent: missing (required)");
    CHECK(root.get("m").number("absent", 7.0, 0.0, 10.0) == 7.0);
    CHECK_THROWS_WITH(root.get("m").allowKeys({"roughness", "kd", "ks"}), Contains("m.n: unknown key"));
}

TEST_CASE("a misspelt key gets a suggestion", "[json]") {
    const nlohmann::json doc = nlohmann::json::parse(R"({"roughnes": 0.5})");
    CHECK_THROWS_WITH(cg::json::Node(doc, "f.json").allowKeys({"roughness", "shininess"}),
                      "f.json: roughnes: unknown key; did you mean \"roughness\"?");
}

TEST_CASE("the assignment 1 scene loads with everything it names", "[scene]") {
    const cg::Scene scene = cg::loadScene(cg::test::sourcePath("meshes/scenes/a1_sphere.json"));
    CHECK(scene.width == 256);
    CHECK(scene.height == 256);
    REQUIRE(scene.lights.size() == 2);
    CHECK(scene.lights[0].type == cg::Light::Type::Point);
    CHECK(scene.lights[1].type == cg::Light::Type::Directional);
    CHECK(glm::length(scene.lights[1].direction) == Approx(1.0f));
    REQUIRE(scene.objects.size() == 1);
    CHECK(scene.objects[0].mesh->triangleCount() > 1000);
    CHECK(scene.materials[static_cast<size_t>(scene.objects[0].material)].model == cg::ReflectionModel::Mirror);
    CHECK(scene.objects[0].shading == cg::ShadingMode::Phong);
}

TEST_CASE("scene errors name the key path of the bad value", "[scene]") {
    const std::string dir = cg::test::tempDir("scene-errors");
    CHECK_THAT(errorOf(sceneFile(dir, R"([{"mesh": "cube", "material": {"model": "cook-torrance", "roughness": -1}}])")),
               Contains("scene.json: objects[0].material.roughness: expected a number in [0.0001, 1], got -1"));
    CHECK_THAT(errorOf(sceneFile(dir, R"([{"mesh": "cube", "material": "blue"}])")),
               Contains("objects[0].material: no material named \"blue\""));
    CHECK_THAT(errorOf(sceneFile(dir, R"([{"mesh": "cube", "material": {"model": "phong-blinn"}}])")),
               Contains("objects[0].material.model: unknown reflection model \"phong-blinn\"; expected one of: lambert"));
    CHECK_THAT(errorOf(sceneFile(dir, R"([{"mesh": "teapot", "material": "red"}])")),
               Contains("objects[0].mesh: unknown mesh \"teapot\""));
    CHECK_THAT(errorOf(sceneFile(dir, R"([{"mesh": "cube", "material": "red", "shading": "smooth"}])")),
               Contains("objects[0].shading: unknown shading mode \"smooth\"; expected one of: flat, gouraud, phong"));
    CHECK_THAT(errorOf(sceneFile(dir, R"([])")), Contains("objects: a scene needs at least one object"));
    CHECK_THAT(errorOf(sceneFile(dir, R"([{"mesh": "cube", "material": "red", "scale": 0}])")),
               Contains("objects[0].scale: expected scale factors > 0"));
}

TEST_CASE("the camera and the lights are checked", "[scene]") {
    const std::string dir = cg::test::tempDir("scene-camera");
    const std::string object = R"([{"mesh": "cube", "material": "red"}])";
    std::string path = dir + "/camera.json";
    cg::test::writeText(path, R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 3]}, "objects": )" + object + "}");
    CHECK_THAT(errorOf(path), Contains("camera: eye and target must differ"));
    cg::test::writeText(path, R"({"camera": {"eye": [0, 3, 0], "target": [0, 0, 0], "up": [0, 1, 0]}, "objects": )" + object + "}");
    CHECK_THAT(errorOf(path), Contains("camera: up must not be parallel"));
    cg::test::writeText(path, R"({"lights": [{"type": "spot", "position": [0, 1, 0]}], "objects": )" + object + "}");
    CHECK_THAT(errorOf(path), Contains("lights[0].type: unknown light type \"spot\""));
    cg::test::writeText(path, R"({"lights": [{"type": "directional", "direction": [0, 0, 0], "irradiance": 1}], "objects": )" + object + "}");
    CHECK_THAT(errorOf(path), Contains("lights[0].direction: the direction must not be zero"));
    cg::test::writeText(path, R"({"image": {"width": 0}, "objects": )" + object + "}");
    CHECK_THAT(errorOf(path), Contains("image.width: expected a whole number in [1, 8192], got 0"));
}

TEST_CASE("OBJ meshes are found relative to the scene file", "[scene]") {
    const std::string dir = cg::test::tempDir("scene-obj");
    cg::test::writeText(dir + "/meshes/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const cg::Scene scene = cg::loadScene(sceneFile(dir, R"([{"mesh": "meshes/tri.obj", "material": "red"},
        {"mesh": {"type": "obj", "file": "meshes/tri.obj"}, "material": "red"}])"));
    REQUIRE(scene.objects.size() == 2);
    CHECK(scene.objects[0].mesh->triangleCount() == 1);
    CHECK(scene.objects[0].mesh == scene.objects[1].mesh);  // loaded once
    CHECK_THAT(errorOf(sceneFile(dir, R"([{"mesh": "meshes/none.obj", "material": "red"}])")),
               Contains("objects[0].mesh: mesh file"));
    // A malformed OBJ's own error (file and line) comes through.
    cg::test::writeText(dir + "/meshes/bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
    CHECK_THAT(errorOf(sceneFile(dir, R"([{"mesh": "meshes/bad.obj", "material": "red"}])")), Contains("bad.obj:3:"));
}

TEST_CASE("transforms compose translate * rotate * scale", "[scene]") {
    const std::string dir = cg::test::tempDir("scene-transform");
    const cg::Scene scene = cg::loadScene(sceneFile(
        dir, R"([{"mesh": "cube", "material": "red", "translate": [1, 2, 3], "rotate": {"axis": [0, 0, 1], "degrees": 90}, "scale": 2}])"));
    const glm::vec4 p = scene.objects[0].modelMatrix * glm::vec4(1, 0, 0, 1);
    CHECK(p.x == Approx(1.0f).margin(1e-5));
    CHECK(p.y == Approx(4.0f).margin(1e-5));
    CHECK(p.z == Approx(3.0f).margin(1e-5));
}

TEST_CASE("every model and mode name round-trips", "[scene]") {
    for (auto model : {cg::ReflectionModel::Lambert, cg::ReflectionModel::Phong, cg::ReflectionModel::PhongNormalized,
                       cg::ReflectionModel::BlinnPhong, cg::ReflectionModel::BlinnPhongNormalized,
                       cg::ReflectionModel::CookTorrance, cg::ReflectionModel::Ward, cg::ReflectionModel::Tabulated,
                       cg::ReflectionModel::Mirror}) {
        cg::ReflectionModel back;
        REQUIRE(cg::parseReflectionModel(cg::toString(model), back));
        CHECK(back == model);
    }
    for (auto mode : {cg::ShadingMode::Flat, cg::ShadingMode::Gouraud, cg::ShadingMode::Phong}) {
        cg::ShadingMode back;
        REQUIRE(cg::parseShadingMode(cg::toString(mode), back));
        CHECK(back == mode);
    }
}

TEST_CASE("a tabulated material reads its table relative to the scene file, once per file", "[scene]") {
    const std::string dir = cg::test::tempDir("scene-table");
    const cg::MeasuredBrdf written = cg::MeasuredBrdf::fromFunction(
        5, 7, [](float ti, float to, float dp) { return glm::vec3(ti + 2.0f * to, dp, 0.25f); });
    std::filesystem::create_directories(dir + "/tables");
    written.save(dir + "/tables/t.cgbrdf");
    const cg::Scene scene = cg::loadScene(sceneFile(
        dir, R"([{"mesh": "cube", "material": "measured"}, {"mesh": "cube", "material": "again"},
                 {"mesh": "cube", "material": "red"}])",
        R"(
  "materials": {"measured": {"model": "tabulated", "table": "tables/t.cgbrdf", "ka": 0.2},
                "again": {"model": "tabulated", "table": "tables/../tables/t.cgbrdf"},
                "red": {"model": "lambert"}},)"));
    REQUIRE(scene.materials.size() == 3);
    const auto named = [&](const std::string& name) -> const cg::SceneMaterial& {
        for (const cg::SceneMaterial& m : scene.materials) {
            if (m.name == name) return m;
        }
        FAIL("no material " << name);
        return scene.materials[0];
    };
    const cg::SceneMaterial& measured = named("measured");
    CHECK(measured.model == cg::ReflectionModel::Tabulated);
    REQUIRE(measured.table != nullptr);
    REQUIRE(measured.params.table == &measured.table->view);  // the pointer the dispatch reads
    CHECK(measured.params.table->thetaCount == 5);
    CHECK(measured.params.table->phiCount == 7);
    CHECK(measured.params.table->node(1, 3, 6) == written.value(1, 3, 6));
    CHECK(measured.params.ka == glm::vec3(0.2f));
    CHECK(named("again").table == measured.table);  // one file, loaded once
    CHECK(named("red").table == nullptr);
    CHECK(named("red").params.table == nullptr);
}

TEST_CASE("a tabulated material's table errors name the scene file, the key and what to do", "[scene]") {
    const std::string dir = cg::test::tempDir("scene-table-errors");
    cg::MeasuredBrdf::fromFunction(3, 3, [](float, float, float) { return glm::vec3(1.0f); }).save(dir + "/ok.cgbrdf");
    const auto withMaterial = [&](const std::string& material) {
        return sceneFile(dir, R"([{"mesh": "cube", "material": "m"}])", "\n  \"materials\": {\"m\": " + material + "},");
    };
    const std::string missingKey = errorOf(withMaterial(R"({"model": "tabulated"})"));
    CHECK_THAT(missingKey, Contains("scene.json: materials.m: a \"tabulated\" material needs \"table\""));
    const std::string missingFile = errorOf(withMaterial(R"({"model": "tabulated", "table": "none.cgbrdf"})"));
    CHECK_THAT(missingFile, Contains("scene.json: materials.m.table: table file"));
    CHECK_THAT(missingFile, Contains("relative to the scene file"));
    CHECK_THAT(errorOf(withMaterial(R"({"model": "tabulated", "table": "."})")), Contains("is not a file"));
    CHECK_THAT(errorOf(withMaterial(R"({"model": "lambert", "table": "ok.cgbrdf"})")),
               Contains("materials.m.table: only a \"tabulated\" material takes a table (this one is \"lambert\")"));
    // A malformed table's own error (its file and what is wrong) comes through, after the key.
    cg::test::writeText(dir + "/bad.cgbrdf", "CGBRDF 1\nnot json\n");
    const std::string malformed = errorOf(withMaterial(R"({"model": "tabulated", "table": "bad.cgbrdf"})"));
    CHECK_THAT(malformed, Contains("scene.json: materials.m.table: cannot use the table: "));
    CHECK_THAT(malformed, Contains("bad.cgbrdf"));
}

TEST_CASE("the assignment 4 scenes load with the bundled tables", "[scene]") {
    for (const char* name : {"a4_measured_sphere.json", "a4_measured_scene.json"}) {
        INFO(name);
        const cg::Scene scene = cg::loadScene(cg::test::sourcePath(std::string("meshes/scenes/") + name));
        bool tabulated = false;
        for (const cg::SceneMaterial& m : scene.materials) {
            if (m.model != cg::ReflectionModel::Tabulated) continue;
            tabulated = true;
            REQUIRE(m.params.table != nullptr);
            CHECK(m.params.table->thetaCount >= 2);
        }
        CHECK(tabulated);
    }
}
