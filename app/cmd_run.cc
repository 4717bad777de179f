// trackride run: the nightly reprocessing of a survey archive (pipeline/run.h, docs/nightly.md).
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
        ("quiet", po::bool_switch(), "no progress on stderr (errors still)")
        ("log", po::value<std::string>(), "also append every progress line to FILE");
    AddRunOptions(cl.options);
    AddDataDirOption(cl.options, "criteria/, classes/, vehicles/, references/");
    AddProcessOptions(cl.options);
    cl.positional.add("archive", 1);  // not required: --merge takes none
    if (!cl.Parse(args)) return 0;
    const auto& v = cl.values;
    UseDataDirFrom(v);
    const pipeline::RunOptions o = RunOptionsFrom(v);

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
      r = WithOptionNames({{"shards", "--merge"}}, [&] { return pipeline::MergeShards(shards, out, o, log); });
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

const bool kRunRegistered = RegisterCommand(
    {"run", "every survey run of an archive, incrementally, into per-road tables and trends", 95,
     RunRun});

}  // namespace
}  // namespace trackride::app
