#include "formwerk/core/parallel.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <string>
#include <vector>

#include "formwerk/core/error.h"

#if !defined(__EMSCRIPTEN__) || defined(__EMSCRIPTEN_PTHREADS__)
#define FORMWERK_PARALLEL 1
#include <thread>
#endif

namespace formwerk {

namespace {
#if defined(__EMSCRIPTEN_PTHREADS__)
// The wasm build's thread pool holds one worker per hardware thread but the caller's, at most 15
// (wasm_bindings/CMakeLists.txt): never ask for more, or a blocked caller would wait forever for a
// worker to load. Nested loops run serially for the same reason.
constexpr unsigned kMaxThreads = 16;
thread_local bool in_parallel_body = false;
#endif
}  // namespace

unsigned default_threads() {
  if (const char* env = std::getenv("FORMWERK_THREADS"); env && *env) {
    const std::string s(env);
    const bool digits = s.size() <= 4 && s.find_first_not_of("0123456789") == std::string::npos;
    const unsigned n = digits ? unsigned(std::stoul(s)) : 0;
    if (n < 1 || n > 1024) throw Error("FORMWERK_THREADS must be a whole number from 1 to 1024, not '" + s + "'");
    return n;
  }
#if defined(__EMSCRIPTEN_PTHREADS__)
  return std::max(1u, std::min(kMaxThreads, std::thread::hardware_concurrency()));
#elif defined(__EMSCRIPTEN__)
  return 1;
#else
  return std::max(1u, std::thread::hardware_concurrency());
#endif
}

void parallel_for(size_t count, const std::function<void(size_t)>& body, unsigned threads) {
#ifndef FORMWERK_PARALLEL
  (void)threads;
  for (size_t i = 0; i < count; ++i) body(i);
#else
  if (threads == 0) threads = default_threads();
#if defined(__EMSCRIPTEN_PTHREADS__)
  const unsigned cap = std::max(1u, std::min(kMaxThreads, std::thread::hardware_concurrency()));
  threads = in_parallel_body ? 1u : std::min(threads, cap);
#endif
  threads = unsigned(std::min<size_t>(threads, count));
  if (threads <= 1) {
    for (size_t i = 0; i < count; ++i) body(i);
    return;
  }
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
#if defined(__EMSCRIPTEN_PTHREADS__)
    const bool outer = in_parallel_body;
    in_parallel_body = true;
#endif
    for (size_t i; (i = next.fetch_add(1)) < count;) {
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = count;  // stop handing out work
      }
    }
#if defined(__EMSCRIPTEN_PTHREADS__)
    in_parallel_body = outer;
#endif
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
#endif
}

}  // namespace formwerk
