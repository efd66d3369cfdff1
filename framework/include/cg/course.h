#pragma once
// Loading an implementation of the student contract (a course module, built by
// cg_add_course_module in cmake/CgCourse.cmake) at run time.
#include "cg/course_api.h"

#include <string>
#include <vector>

namespace cg {

// A CG_TODO(tag) still in a student's code: reached by the module's C++ code, or
// present in a student shader of a program that was compiled (function empty then).
struct TodoHit {
    std::string tag;       // "A1T1"
    std::string file;      // C++: the .cpp as the compiler saw it; GLSL: as the shader library shows it
    int line = 0;
    std::string function;  // "reflection"; empty for a GLSL hit
};

// The line cg-render prints for a hit (after "note: "), file:line first so that editors
// jump to it: "a1_vectors/vectors.cpp:12: CG_TODO(A1T1) is still there: reflection is
// not implemented yet".
std::string describeTodo(const TodoHit& hit);

class CourseModule {
public:
    // Opens the module and checks its table; throws cg::Error naming the file and
    // saying what to rebuild.
    static CourseModule load(const std::string& libraryPath);

    CourseModule(CourseModule&& other) noexcept;
    CourseModule& operator=(CourseModule&& other) noexcept;
    CourseModule(const CourseModule&) = delete;
    CourseModule& operator=(const CourseModule&) = delete;
    ~CourseModule();

    const CourseApi& api() const { return *api_; }
    const std::string& path() const { return path_; }

    // The CG_TODOs this module's code has reached since the last reset.
    std::vector<TodoHit> todos() const;
    void resetTodos() const { api_->resetTodos(); }

private:
    CourseModule() = default;
    void* handle_ = nullptr;
    const CourseApi* api_ = nullptr;
    std::string path_;
};

}  // namespace cg
