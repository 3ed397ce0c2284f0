// A minimal parallel loop for independent work items (texture tiles, evaluation views). Native
// builds use up to `threads` std::threads (0 = the default: the environment variable
// FORMWERK_THREADS where set, otherwise all hardware threads). The default wasm build runs
// serially; the threaded one (-pthread, build/wasm-threads) on up to 16 threads, with nested
// loops run serially. Results must not depend on the order items run in; callers write to
// disjoint places.
#pragma once
#include <cstddef>
#include <functional>

namespace formwerk {

// Calls body(i) for every i in [0, count). The first exception thrown by a body is rethrown after
// every thread has finished.
void parallel_for(size_t count, const std::function<void(size_t)>& body, unsigned threads = 0);

// The thread count parallel_for uses by default: FORMWERK_THREADS (a whole number 1..1024) where
// set, otherwise the hardware's threads (1 in the default wasm build, at most 16 in the threaded
// one). Throws formwerk::Error for any other value of
// FORMWERK_THREADS, so a typo is reported instead of silently using every core.
unsigned default_threads();

}  // namespace formwerk
