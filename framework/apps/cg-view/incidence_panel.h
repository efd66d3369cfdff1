#pragma once
// The plane-of-incidence panel (assignment 4; the gonioreflectometer's curve of slides
// 12–14): for a measured table and a chosen θi, f·cos θo (or f) over θo from −90° to 90°
// in the plane of incidence, with three curves: the table through the module's
// tableLookup (and the table's own nodes as dots), the model fitted to the table by the
// framework's Levenberg–Marquardt on the module's fitResidual (cg/fit.h), and the
// contract's Cook-Torrance at the parameters the sample was made with (the table's header).
#include "cg/course.h"
#include "cg/fit.h"
#include "table_library.h"

#include <future>
#include <map>
#include <memory>
#include <optional>
#include <string>

namespace cg::view {

class IncidencePanel {
public:
    explicit IncidencePanel(TableLibrary& tables) : tables_(tables) {}

    bool open = false;
    int table = 0;                // index in the library's files()
    float thetaIDegrees = 30.0f;  // the light's angle from the normal
    bool withCosine = true;       // f·cos θo (the gonioreflectometer's reading) or f
    bool logScale = false;
    int channel = 0;              // 0: the mean of R, G, B; 1 to 3: R, G, B
    FitModel fitModel = FitModel::CookTorrance;

    // Draws the panel's window, when open, at (x, y) the first time, for the module of the
    // implementation `name`. The fit of a table and model runs once, in the background;
    // `wait` (scripted runs, --frames) waits for it so the frame shows its result.
    void draw(const std::string& name, const CourseModule& course, float x, float y, bool wait);

private:
    struct Fit {
        std::shared_future<FitResult> future;
        std::optional<FitResult> result;
        std::string error;  // the fit threw: why
    };
    Fit& fit(const std::string& name, const CourseModule& course, const std::shared_ptr<const MeasuredBrdf>& measured,
             const Material& base, bool wait);

    TableLibrary& tables_;
    std::map<std::string, Fit> fits_;  // by implementation, table file and model
};

}  // namespace cg::view
