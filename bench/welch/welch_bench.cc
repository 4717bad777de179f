// Times trackride's Welch estimator (spectral/welch.h) on a record of raw little-endian
// doubles and writes the density for comparison; run_bench.py drives it against
// scipy.signal.welch on the same data. Usage:
//   welch_bench RECORD.f64 SPACING_M NPERSEG {linear|mean|none} OUT.f64 [REPEATS]
// Prints one JSON line: best time [s], segments, extra memory [bytes].
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "spectral/welch.h"

namespace {

long MaxRssKiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

}  // namespace

int main(int argc, char** argv) {
  using trackride::spectral::Detrend;
  if (argc < 6) {
    std::cerr << "usage: welch_bench RECORD.f64 SPACING_M NPERSEG {linear|mean|none} OUT.f64 [REPEATS]\n";
    return 1;
  }
  const std::string path = argv[1];
  const double dx = std::atof(argv[2]);
  const auto n = static_cast<std::size_t>(std::atol(argv[3]));
  const auto detrend = trackride::spectral::ParseDetrend(argv[4]);
  const int repeats = argc > 6 ? std::atoi(argv[6]) : 3;
  if (!detrend || n < 2 || !(dx > 0) || repeats < 1) {
    std::cerr << "welch_bench: bad arguments\n";
    return 1;
  }
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) {
    std::cerr << "welch_bench: cannot read " << path << '\n';
    return 1;
  }
  const auto bytes = static_cast<std::size_t>(in.tellg());
  std::vector<double> x(bytes / sizeof(double));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(x.data()), static_cast<std::streamsize>(x.size() * sizeof(double)));

  const long rss_before = MaxRssKiB();
  double best = 1e300;
  std::vector<double> density;
  std::size_t segments = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    // Plan lookup, window and buffers are part of the timed work (scipy builds its window too).
    trackride::spectral::WelchAccumulator acc(n, n - n / 2, trackride::Window::kHann, *detrend);
    acc.Add(x);
    density = acc.Density(dx);
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
    segments = acc.segments();
  }
  const long rss_after = MaxRssKiB();
  // What the estimator holds besides the record: window, centred abscissa, |X|^2 sums (doubles),
  // FFTW's real and complex buffers, and the density returned.
  const std::size_t held = sizeof(double) * (3 * n + 3 * (n / 2 + 1) + (n / 2 + 1));
  std::ofstream out(argv[5], std::ios::binary);
  out.write(reinterpret_cast<const char*>(density.data()),
            static_cast<std::streamsize>(density.size() * sizeof(double)));
  std::printf("{\"time_s\": %.6f, \"segments\": %zu, \"samples\": %zu, \"extra_bytes_held\": %zu, "
              "\"max_rss_growth_kib\": %ld}\n",
              best, segments, x.size(), held, rss_after - rss_before);
  return 0;
}
