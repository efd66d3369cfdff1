#pragma once
// Work split across the machine's cores: a pool of threads made once per process.
#include <cstddef>
#include <functional>

namespace cg {

// Calls body(i) for every i in [0, n), in chunks, on all hardware threads (and the calling
// one); returns when all are done. body must be safe to call concurrently. Exceptions
// from body are rethrown in the caller (the first one).
void parallelFor(size_t n, const std::function<void(size_t)>& body);

// The number of threads parallelFor uses.
int parallelism();

}  // namespace cg
