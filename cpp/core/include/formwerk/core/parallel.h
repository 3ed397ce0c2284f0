// A minimal parallel loop for independent work items (texture tiles, evaluation views). Native
// builds use up to `threads` std::threads (0 = all hardware threads); the wasm build runs serially.
// Results must not depend on the order items run in; callers write to disjoint places.
#pragma once
#include <cstddef>
#include <functional>

namespace formwerk {

// Calls body(i) for every i in [0, count). The first exception thrown by a body is rethrown after
// every thread has finished.
void parallel_for(size_t count, const std::function<void(size_t)>& body, unsigned threads = 0);

}  // namespace formwerk
