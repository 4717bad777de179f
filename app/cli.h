// The trackride command layer: a registry of subcommands and what they share (parsing,
// help text, mapping errors to exit codes). Subcommands only parse, call a library, write.
#pragma once

#include <array>
#include <boost/program_options.hpp>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace trackride::app {

namespace po = boost::program_options;

// Thrown for a bad command line (exit code 1): unknown option, missing argument.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Command {
  std::string name;     // "ingest"
  std::string summary;  // one line for `trackride --help`
  int order;            // position in the listing: the pipeline's order
  std::function<int(const std::vector<std::string>& args)> run;  // args exclude the name
};

// Subcommands register themselves from their own file: `const bool kRegistered =
// RegisterCommand({...});` at namespace scope in app/cmd_<name>.cc.
bool RegisterCommand(Command command);
const std::vector<Command>& Commands();  // sorted by order

// A subcommand's command line: options, positional arguments and a usage line.
struct CommandLine {
  std::string name;   // "ingest"
  std::string usage;  // "SURVEY_DIR_OR_TOML --out DIR [options]"
  std::string description;
  po::options_description options{"Options", 100};
  po::positional_options_description positional;
  po::variables_map values;

  CommandLine(std::string command, std::string usage_line, std::string what);
  // Parses args into `values`. Returns false if --help was asked for (help is printed to
  // stdout). Throws UsageError for an unknown option, a missing required one or a bad value.
  bool Parse(const std::vector<std::string>& args);
  std::string Help() const;
};

// Runs a subcommand body and maps what it throws to the documented exit codes, printing
// one line to stderr: UsageError and po::error -> 1, InputError -> 2, anything else -> 4.
int RunGuarded(std::string_view command, const std::function<int()>& body);

// "LOW,HIGH" -> {LOW, HIGH}; OptionError naming `option` otherwise.
std::array<double, 2> ParseNumberPair(const std::string& option, const std::string& text);

}  // namespace trackride::app
