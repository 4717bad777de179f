#include "pipeline/run_threads.h"

#include <algorithm>
#include <atomic>
#include <thread>

namespace trackride::pipeline {
namespace {
std::atomic<unsigned> g_threads{0};
}  // namespace

unsigned StageThreads() {
  const unsigned n = g_threads.load();
  return n > 0 ? n : std::max(1u, std::thread::hardware_concurrency());
}

void SetStageThreads(unsigned n) { g_threads.store(n); }

}  // namespace trackride::pipeline
