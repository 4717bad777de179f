// The reuse of A(omega) factored once per frequency (ResponseCache) against building and
// solving A q = B T u for every frequency and speed (SolveDirect, eq 2.38), on the 8-DOF
// gondola car; prints the ratio of the two in the same run and the absolute throughput.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "vehicle_response/catalogue.h"
#include "vehicle_response/response.h"

namespace vr = trackride::vehicle_response;

namespace {

constexpr int kFrequencies = 2000;
constexpr int kSpeeds = 200;

const vr::LinearSystem& Gondola() {
  static const vr::LinearSystem s = vr::Assemble(vr::LoadVehicle("gondola_car"));
  return s;
}
std::vector<double> Frequencies() {
  std::vector<double> f;
  for (int k = 0; k < kFrequencies; ++k) f.push_back(0.01 + k * 0.01);  // 0.01 ... 20 Hz
  return f;
}
std::vector<double> Speeds() {
  std::vector<double> v;
  for (int k = 0; k < kSpeeds; ++k) v.push_back(0.5 + k * 0.1);  // 0.5 ... 20.4 m/s
  return v;
}

// Everything counted: the 2000 factorisations, then H for all 200 speeds.
void BM_FactoredReuse(benchmark::State& state) {
  const auto f = Frequencies();
  const auto v = Speeds();
  for (auto _ : state) {
    const vr::ResponseCache cache(Gondola(), f);
    double sink = 0;
    for (double speed : v) {
      const Eigen::MatrixXcd h = cache.Dofs(speed);
      sink += std::abs(h(0, 0));
    }
    benchmark::DoNotOptimize(sink);
  }
  state.SetItemsProcessed(state.iterations() * kFrequencies * kSpeeds);
}

void BM_FullSolve(benchmark::State& state) {
  const auto f = Frequencies();
  const auto v = Speeds();
  for (auto _ : state) {
    double sink = 0;
    for (double speed : v) {
      for (double freq : f) sink += std::abs(vr::SolveDirect(Gondola(), freq, speed)(0));
    }
    benchmark::DoNotOptimize(sink);
  }
  state.SetItemsProcessed(state.iterations() * kFrequencies * kSpeeds);
}

BENCHMARK(BM_FactoredReuse)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_FullSolve)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// Keeps each benchmark's time per iteration to print the ratio after the run.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Iteration && r.iterations > 0) {
        seconds_[r.run_name.function_name] = r.real_accumulated_time / static_cast<double>(r.iterations);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> seconds_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto& s = reporter.seconds_;
  if (s.count("BM_FactoredReuse") && s.count("BM_FullSolve")) {
    const double reuse = s.at("BM_FactoredReuse"), full = s.at("BM_FullSolve");
    const double points = static_cast<double>(kFrequencies) * kSpeeds;
    std::printf("\ngondola_car (8 DOF, 6 inputs), %d frequencies x %d speeds = %.0f transfer-function vectors\n",
                kFrequencies, kSpeeds, points);
    std::printf("factored reuse: %.1f ms (%.2f M vectors/s)\n", 1e3 * reuse, points / reuse / 1e6);
    std::printf("full solve:     %.1f ms (%.2f M vectors/s)\n", 1e3 * full, points / full / 1e6);
    std::printf("ratio full / reuse = %.1f x (aim: >= 10 x)\n", full / reuse);
  }
  benchmark::Shutdown();
  return 0;
}
