// The trackride command layer: a registry of subcommands and what they share (parsing,
// help text, mapping errors to exit codes). Subcommands only parse, call a library, write.
#pragma once

#include <array>
#include <boost/program_options.hpp>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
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

// Subcommands register themselves from their own file: `const bool k<Name>Registered =
// RegisterCommand({...});` at namespace scope in app/cmd_<name>.cc (a name of its own: the
// command files are compiled together in the unity build).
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
  // Makes the option `option` (declared in `options`) the next positional argument, called
  // `display` in the usage line and in the message when it is missing ("SURVEY_DIR is missing").
  void AddPositional(const std::string& option, const std::string& display);
  // Parses args into `values`. Returns false if --help was asked for (help is printed to
  // stdout). Throws UsageError for an unknown option (with the closest known one, if any), a
  // missing positional (by its display name) or required option, or a bad value.
  bool Parse(const std::vector<std::string>& args);
  std::string Help() const;

 private:
  std::vector<std::pair<std::string, std::string>> positional_names_;  // option, display
};

// Runs a subcommand body and maps what it throws to the documented exit codes, printing
// one line to stderr: UsageError and po::error -> 1, InputError -> 2, anything else -> 4.
int RunGuarded(std::string_view command, const std::function<int()>& body);

// A speed option in either unit: declares --NAME-mph and --NAME-kmh (`name` with any prefix,
// "speeds.max-speed"); `what` is the help text without the unit; a default is stated in both
// units and applied by the caller (so that giving the other unit is not "both").
void AddSpeedOption(po::options_description& d, const std::string& name, const std::string& what,
                    std::optional<double> default_mph = std::nullopt);
// The speed given as --NAME-mph or --NAME-kmh, in mph (km/h / 1.609344, the international mile);
// nullopt if neither. OptionError if both are given, or if it is outside (0, max_mph], naming
// the option as typed and the range in its unit.
std::optional<double> SpeedMphFrom(const po::variables_map& v, const std::string& name,
                                   double max_mph = std::numeric_limits<double>::infinity());
inline constexpr double kKilometresPerMile = 1.609344;  // exact
// The option a speed was given as, --NAME-kmh, else --NAME-mph: what an error about it names.
std::string SpeedOptionFrom(const po::variables_map& v, const std::string& name);

// "LOW,HIGH" -> {LOW, HIGH}; OptionError naming `option` otherwise.
std::array<double, 2> ParseNumberPair(const std::string& option, const std::string& text);

}  // namespace trackride::app
