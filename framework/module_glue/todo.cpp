// The record of CG_TODOs reached, one per course module (assignments/include/cg/todo.h).
#include "cg/course_api.h"
#include "cg/todo.h"

#include <mutex>
#include <vector>

namespace cg::course {
std::atomic<unsigned> todoGeneration{1};

namespace {
std::mutex mutex;
std::vector<TodoRecord> hits;
}  // namespace

void reportTodo(const char* tag, const char* file, int line, const char* function) {
    std::lock_guard<std::mutex> lock(mutex);
    for (const TodoRecord& hit : hits) {
        if (hit.line == line && hit.file == file) return;
    }
    hits.push_back({tag, file, line, function});
}

void resetTodos() {
    std::lock_guard<std::mutex> lock(mutex);
    hits.clear();
    todoGeneration.fetch_add(1, std::memory_order_relaxed);
}

int todoCount() {
    std::lock_guard<std::mutex> lock(mutex);
    return static_cast<int>(hits.size());
}

TodoRecord todoAt(int index) {
    std::lock_guard<std::mutex> lock(mutex);
    if (index < 0 || index >= static_cast<int>(hits.size())) return {"", "", 0, ""};
    return hits[static_cast<size_t>(index)];
}
}  // namespace cg::course
