#include "cg/course.h"

#include "cg/error.h"

#include <dlfcn.h>
#include <utility>

namespace cg {

CourseModule CourseModule::load(const std::string& libraryPath) {
    // RTLD_LOCAL: the submission's and the solution's modules define the same names;
    // each must see only its own.
    void* handle = dlopen(libraryPath.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* why = dlerror();
        throw Error(libraryPath + ": cannot load the course module: " + (why ? why : "unknown error") +
                    "; build it first (cmake --build <build>)");
    }
    auto entry = reinterpret_cast<CgCourseApiFunction>(dlsym(handle, CG_COURSE_API_SYMBOL));
    if (!entry) {
        dlclose(handle);
        throw Error(libraryPath + ": not a course module (no " CG_COURSE_API_SYMBOL "())");
    }
    const CourseApi* api = entry();
    if (!api || api->abiVersion != kCourseAbiVersion || api->structSize != sizeof(CourseApi)) {
        dlclose(handle);
        throw Error(libraryPath +
                    ": the course module was built against another version of the framework; "
                    "rebuild it (cmake --build <build>)");
    }
    CourseModule module;
    module.handle_ = handle;
    module.api_ = api;
    module.path_ = libraryPath;
    return module;
}

CourseModule::CourseModule(CourseModule&& other) noexcept
    : handle_(std::exchange(other.handle_, nullptr)),
      api_(std::exchange(other.api_, nullptr)),
      path_(std::move(other.path_)) {}

CourseModule& CourseModule::operator=(CourseModule&& other) noexcept {
    if (this != &other) {
        if (handle_) dlclose(handle_);
        handle_ = std::exchange(other.handle_, nullptr);
        api_ = std::exchange(other.api_, nullptr);
        path_ = std::move(other.path_);
    }
    return *this;
}

CourseModule::~CourseModule() {
    // Left loaded on purpose: code of the module may still run in static destructors
    // or in threads the module started; unloading under them would crash at exit.
    (void)handle_;
}

std::vector<TodoHit> CourseModule::todos() const {
    std::vector<TodoHit> out;
    const int n = api_->todoCount();
    // A null string from a module is read as empty, not followed.
    auto text = [](const char* s) { return s ? std::string(s) : std::string(); };
    for (int i = 0; i < n; ++i) {
        const TodoRecord hit = api_->todoAt(i);
        out.push_back({text(hit.tag), text(hit.file), hit.line, text(hit.function)});
    }
    return out;
}

std::string describeTodo(const TodoHit& hit) {
    const std::string what = hit.function.empty() ? "that function" : hit.function;
    return displayPath(hit.file) + ":" + std::to_string(hit.line) + ": CG_TODO(" + hit.tag +
           ") is still there: " + what + " is not implemented yet";
}

}  // namespace cg
