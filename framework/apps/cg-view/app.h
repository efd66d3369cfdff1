#pragma once
// cg-view's state and frame loop: a scene, one or two views of it side by side with one
// camera, the panel that edits it, hot reload of the student shaders, screenshots and
// frame times.
#include "cg/runtime_config.h"
#include "cg/scene.h"
#include "display.h"
#include "frame_times.h"
#include "incidence_panel.h"
#include "lobe3d.h"
#include "lobe_plot.h"
#include "orbit_camera.h"
#include "profile_plot.h"
#include "scene_view.h"
#include "sh_panel.h"
#include "shader_watch.h"
#include "table_library.h"
#include "window.h"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace cg::view {

struct Options {
    std::string scenePath;
    std::string impl = "submission";
    std::string path = "gl";
    std::string compare = "none";  // none, models, impl, path
    std::string compareModel;      // the right view's model for --compare models
    std::string rightParams;       // --right: the right view's parameters, "ks=1,m=0.2" (material_match.h)
    bool match = false;            // --match: the right view's material the left's in its model (material_match.h)
    std::string compareImpl = "solution";
    std::string shaderDir;         // searched first for student shader files
    std::string model, shading;    // override every object's, at the start
    int width = 1280, height = 720;  // 0 x 0: the scene's image size (--size scene)
    int threads = 0;               // software path; 0: every core
    bool noUi = false;
    int frames = 0;                // > 0: quit after this many frames
    std::string screenshot;        // with frames: the PNG written after the last frame
    bool printFrameTime = false;
    float orbitDegrees = 0.0f;     // > 0: the camera turns this much about its target every frame (the bench)
    std::vector<std::string> panels;  // opened at the start: "poi", "sh"
    int shOrder = -1;                 // the SH panel's order at the start; -1: its default
    std::string shEnvironment;        // "sky" or "sun"; empty: the sky
    std::string table;                // a .cgbrdf file or the name of one in data/, shown first
    float thetaI = -1.0f;             // the plane-of-incidence panel's θi, degrees; < 0: its default
    std::string fitModel;             // its fitted model: "blinn-phong" or "cook-torrance"
    bool demo = false;                // --demo: PageDown/PageUp end run() asking for the next/previous scene
    std::string caption;              // shown in a strip at the window's bottom (the demo's slide and caption)
    bool affine = false;              // the software path's interpolation affine at the start (slide 59)
};

// A signal handler: the frame loop ends after the current frame.
void requestStop(int signal);

// What the right-hand view differs in.
enum class Compare { None, Models, Implementations, Paths };

class App {
public:
    // Loads the scene and opens the window; throws cg::Error naming what is wrong.
    explicit App(const Options& options);
    // Runs until the window closes or --frames are done; the exit status.
    int run();
    // With --demo, after run(): +1 (PageDown), -1 (PageUp) or 0 (closed: the demo ends).
    int demoStep() const { return demoStep_; }

private:
    struct View {
        Implementation* impl;
        RenderPath path;
        Scene scene;
        std::string label;
    };

    // One frame, in order.
    void handleMouse();
    void handleKeys();
    void reloadIfChanged(const std::vector<View>& views);
    std::vector<View> views(int fbWidth, int fbHeight) const;
    void drawViews(std::vector<View>& views, int fbWidth, int fbHeight);
    void drawPanel(int fbWidth, int fbHeight);  // panel.cpp
    void drawPlots();                           // panel.cpp
    bool tableCombo(SceneMaterial& material);  // panel.cpp: a tabulated material's table
    void drawAssignment4();                     // panel.cpp: the buttons that open A4's panels
    void drawA4Panels(int fbWidth);             // panel.cpp: the panels themselves
    void drawLobe3d(int fbWidth);               // the 3D lobe of the selected material
    void drawProfile(int fbWidth, int fbHeight, int sides);  // the Mach-band profile of the left view
    void drawOverlays(const std::vector<View>& views);

    // Editing.
    std::vector<int> selectedObjects() const;  // every object when none is selected
    std::vector<int> selectedMaterials() const;
    void setModel(ReflectionModel model);
    // --compare models: the materials the panel edits (the left's, scene_, or the right's).
    std::vector<SceneMaterial>& editedMaterials();
    void startRight();  // the right's materials, a copy of the left's in compareModel_
    void matchRight();  // the right's selected materials the left's in their model
    void setShading(ShadingMode mode);
    void resetView();
    Camera camera(float viewAspect) const;
    void moveLight(float dx, float dy);
    Rect viewRect(int side, int sides, int fbWidth, int fbHeight) const;
    int panelWidth(int fbWidth) const;
    std::vector<std::string> implementationNames() const;
    Implementation& implementation(const std::string& name);
    void report(int side, const std::string& error);
    void saveScreenshot(const std::string& path);
    int findTable(const std::string& nameOrPath);
    void attachTables(Scene& scene);

    Options options_;
    RuntimeConfig config_;
    Scene loaded_;  // as the file says, for reset
    Scene scene_;   // as edited
    Window window_;
    Presenter presenter_;
    RenderTarget targets_[2];
    std::map<std::string, std::unique_ptr<Implementation>> impls_;
    std::unique_ptr<ShaderWatch> watch_;

    std::string impl_;
    RenderPath path_ = RenderPath::GL;
    Compare compare_ = Compare::None;
    ReflectionModel compareModel_ = ReflectionModel::CookTorrance;
    // --compare models: the right view's own materials (model and parameters), indexed as
    // scene_.materials; empty until the comparison is first shown. editRight_: the panel
    // and M edit them instead of the left's.
    std::vector<SceneMaterial> right_;
    bool editRight_ = false;
    std::string compareImpl_;
    int selected_ = -1;  // object index; -1: all objects
    Orbit orbit_, lightOrbit_;
    bool cameraMoved_ = false;
    float incidence_ = 30.0f;  // the plots' light angle, degrees
    bool showUi_ = true;
    std::string errors_[2];
    bool errorExpanded_[2] = {false, false};  // the error bar shows the whole text
    std::string panelLine_;  // what the panel offers, as last printed (panel.cpp)
    std::string printed_[2];  // what stderr was last told, so each error prints once
    bool todosPrinted_ = false;
    bool affine_ = false;  // the software path interpolates affinely (A toggles it)

    FrameTimes times_;
    int frame_ = 0;
    int screenshots_ = 0;
    bool screenshotRequested_ = false;
    std::map<int, bool> keyWasDown_;
    int demoStep_ = 0;
    ImageTexture spheres_[2];
    std::string plotKey_, plotError_;
    std::vector<LobeCurve> plotCurves_;
    ShPanel sh_;
    TableLibrary tables_;
    Lobe3dPanel lobe3d_;
    ProfilePanel profile_;
    IncidencePanel poi_{tables_};  // after impls_: its background fits use their modules
};

}  // namespace cg::view
