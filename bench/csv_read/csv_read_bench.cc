// Reads a logged survey CSV with trackride's reader and prints throughput and peak memory.
//   csv_read_bench generate FILE ROWS   writes a logged record (time s, acceleration m/s2)
//   csv_read_bench read FILE [--no-hash] [--chunk-kib=N]  reads both columns, prints one line of results
// run.sh runs it beside pandas.read_csv on the same file and prints the ratio.
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "core/artefact.h"
#include "core/csv.h"

namespace {

double CpuSeconds() {  // user + system time of this process: robust to other load on the machine
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

long PeakRssKiB() {  // VmHWM: the high-water mark of resident memory
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

int Generate(const char* path, long rows) {
  std::FILE* f = std::fopen(path, "wb");
  if (!f) return 1;
  std::fputs("# logged axle acceleration, 200 Hz\ntime_s,accel\n", f);
  std::string line;
  std::uint64_t state = 12345;
  for (long i = 0; i < rows; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;  // LCG: deterministic
    const double a = (static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5) * 20.0;
    char buf[64];  // a logger writes fixed decimals: time to 1 ms, acceleration to 1e-6 m/s2
    const int len = std::snprintf(buf, sizeof buf, "%.3f,%.6f\n", static_cast<double>(i) * 0.005, a);
    line.assign(buf, static_cast<std::size_t>(len));
    std::fwrite(line.data(), 1, line.size(), f);
  }
  return std::fclose(f) == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 4 && std::strcmp(argv[1], "generate") == 0) return Generate(argv[2], std::atol(argv[3]));
  if (argc < 3 || std::strcmp(argv[1], "read") != 0) {
    std::cerr << "usage: csv_read_bench generate FILE ROWS | read FILE [--no-hash] [--chunk-kib=N]\n";
    return 1;
  }
  trackride::CsvReadOptions options;
  for (int i = 3; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no-hash") == 0) options.hash = false;
    if (std::strncmp(argv[i], "--chunk-kib=", 12) == 0) options.chunk_bytes = std::size_t{1024} * std::atol(argv[i] + 12);
  }
  const long rss_before = PeakRssKiB();
  const double cpu0 = CpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  const trackride::CsvColumns c = trackride::ReadCsvColumns(argv[2], argv[2], {"time_s", "accel"}, options);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = CpuSeconds() - cpu0;
  double checksum = 0;
  for (double v : c.values[1]) checksum += v;
  const double parsed_mb = static_cast<double>(c.rows() * 2 * sizeof(double)) / 1e6;
  std::printf("rows=%zu bytes=%llu seconds=%.4f cpu_seconds=%.4f mb_per_s=%.1f peak_rss_mb=%.1f baseline_rss_mb=%.1f "
              "parsed_doubles_mb=%.1f hash=%s checksum=%.6f\n",
              c.rows(), static_cast<unsigned long long>(c.bytes), s, cpu, static_cast<double>(c.bytes) / 1e6 / cpu,
              static_cast<double>(PeakRssKiB()) / 1024.0 * 1.048576, static_cast<double>(rss_before) / 1024.0 * 1.048576,
              parsed_mb, options.hash ? "sha256" : "off", checksum);
  return 0;
}
