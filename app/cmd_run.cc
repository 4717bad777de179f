// trackride run: the nightly reprocessing of a survey archive (pipeline/run.h, docs/nightly.md).
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <mutex>
#include <unistd.h>

#include "app/cli.h"
#include "app/stage_options.h"
#include "core/data_dir.h"
#include "pipeline/run.h"

namespace trackride::app {
namespace {

namespace fs = std::filesystem;

// "I/N" with 1 <= I <= N.
std::pair<int, int> ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  try {
    if (slash != std::string::npos) {
      std::size_t a = 0, b = 0;
      const int i = std::stoi(text.substr(0, slash), &a);
      const int n = std::stoi(text.substr(slash + 1), &b);
      if (a == slash && b == text.size() - slash - 1 && n >= 1 && i >= 1 && i <= n) return {i, n};
    }
  } catch (const std::exception&) {
  }
  throw OptionError("--shard", "expected I/N with 1 <= I <= N (\"2/3\"), got \"" + text + "\"");
}

int RunRun(const std::vector<std::string>& args) {
  return RunGuarded("run", [&] {
    CommandLine cl("run", "ARCHIVE --out DIR [options] | --merge SHARD_DIR... --out DIR",
                   "Processes every survey run under ARCHIVE (each folder holding a survey.toml, at any\n"
                   "depth) as trackride process does, into DIR/runs/<id>/, and writes the per-road tables\n"
                   "DIR/roads.csv, roads.json, roads.md, roads.html (the latest survey of each road, its\n"
                   "change since the previous one, the trend of its roughness) and DIR/summary.json.\n"
                   "A run whose inputs, data files, options and trackride version are unchanged since it\n"
                   "last succeeded is not processed again. A run that fails costs only itself (exit 3);\n"
                   "its road keeps its last good result, flagged STALE. Every stage option of process\n"
                   "is available as --STAGE.OPTION. docs/nightly.md.");
    cl.options.add_options()
        ("archive", po::value<std::string>(), "folder of survey runs")
        ("out", po::value<std::string>()->required(), "the run's folder (created; docs/nightly.md)")
        ("data-dir", po::value<std::string>(),
         "folder holding criteria/, classes/, vehicles/, references/ (default: the installed data, or $TRACKRIDE_DATA)")
        ("jobs", po::value<unsigned>()->default_value(0), "survey runs processed at once (0: the machine's cores)")
        ("force", po::bool_switch(), "process every run again, changed or not")
        ("shard", po::value<std::string>(), "I/N: process only the runs of shard I of N (by id hash)")
        ("merge", po::value<std::vector<std::string>>()->multitoken(),
         "build DIR's tables from the shard folders given (each written with --shard)")
        ("wait", po::bool_switch(),
         "if another trackride run holds DIR, wait for it (up to TRACKRIDE_LOCK_WAIT_S, default 3600 s) "
         "instead of exiting 2 at once")
        ("trend.limits-mph", po::value<std::string>()->default_value("5,10,15,20,25,30,35,40"),
         "the posted speed limits [mph], comma-separated, for the trend's next lower limit")
        ("quiet", po::bool_switch(), "no progress on stderr (errors still)")
        ("log", po::value<std::string>(), "also append every progress line to FILE");
    AddProcessOptions(cl.options);
    cl.positional.add("archive", 1);
    if (!cl.Parse(args)) return 0;
    const auto& v = cl.values;
    if (v.count("data-dir")) SetDataDir(v["data-dir"].as<std::string>());
    pipeline::RunOptions o;
    o.process = ProcessOptionsFrom(v);
    o.jobs = v["jobs"].as<unsigned>();
    o.force = v["force"].as<bool>();
    if (v.count("shard")) std::tie(o.shard_index, o.shard_count) = ParseShard(v["shard"].as<std::string>());
    {
      o.posted_limits_mph.clear();
      const std::string text = v["trend.limits-mph"].as<std::string>();
      std::size_t from = 0;
      while (from <= text.size()) {
        const std::size_t comma = std::min(text.find(',', from), text.size());
        const std::string item = text.substr(from, comma - from);
        char* end = nullptr;
        const double mph = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0') {
          throw OptionError("--trend.limits-mph", "expected speeds in mph separated by commas, got \"" + text + "\"");
        }
        o.posted_limits_mph.push_back(mph);
        from = comma + 1;
      }
    }
    o.Validate();

    // The lock of DIR: at once (exit 2 naming the holder), or waiting with --wait.
    if (std::getenv("TRACKRIDE_LOCK_WAIT_S") == nullptr || !v["wait"].as<bool>()) {
      ::setenv("TRACKRIDE_LOCK_WAIT_S", v["wait"].as<bool>() ? "3600" : "0", 1);
    }

    const bool quiet = v["quiet"].as<bool>();
    std::ofstream log_file;
    if (v.count("log")) {
      log_file.open(v["log"].as<std::string>(), std::ios::app);
      if (!log_file) throw OptionError("--log", "expected a file that can be written, got \"" + v["log"].as<std::string>() + "\"");
    }
    std::mutex m;
    const bool terminal = ::isatty(2) != 0;
    const pipeline::RunLog log = [&](const std::string& line) {
      std::lock_guard<std::mutex> lock(m);
      if (log_file.is_open()) log_file << line << '\n' << std::flush;
      if (quiet) return;
      // A terminal gets one line rewritten in place; a file or a pipe one line per event.
      if (terminal) {
        std::cerr << "\r\033[K" << line.substr(0, 160) << std::flush;
      } else {
        std::cerr << "trackride run: " << line << '\n';
      }
    };

    const fs::path out = v["out"].as<std::string>();
    pipeline::RunOutcome r;
    if (v.count("merge")) {
      if (v.count("archive") || v.count("shard")) {
        throw UsageError("--merge builds the tables from shard folders: give no ARCHIVE and no --shard");
      }
      std::vector<fs::path> shards;
      for (const std::string& s : v["merge"].as<std::vector<std::string>>()) shards.emplace_back(s);
      r = pipeline::MergeShards(shards, out, o, log);
    } else {
      if (!v.count("archive")) throw UsageError("the argument ARCHIVE is missing (or give --merge SHARD_DIR...)");
      r = pipeline::RunArchive(v["archive"].as<std::string>(), out, o, log);
    }
    if (terminal && !quiet) std::cerr << "\r\033[K";
    std::cout << r.found << " survey runs: " << r.processed << " processed, " << r.skipped << " unchanged, " << r.failed
              << " failed";
    if (r.archive_problems > 0) std::cout << ", " << r.archive_problems << " folders could not be read";
    std::cout << "\nwrote " << (out / "roads.md").string() << " (the table), " << (out / "roads.html").string()
              << " (trends) and " << (out / "summary.json").string() << '\n';
    return r.exit_code;
  });
}

const bool kRegistered = RegisterCommand(
    {"run", "every survey run of an archive, incrementally, into per-road tables and trends", 95, RunRun});

}  // namespace
}  // namespace trackride::app
