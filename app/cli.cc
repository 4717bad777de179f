#include "app/cli.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iostream>
#include <sstream>

#include "core/artefact.h"
#include "core/toml_reader.h"

namespace trackride::app {
namespace {

std::vector<Command>& Registry() {
  static std::vector<Command> commands;
  return commands;
}

}  // namespace

bool RegisterCommand(Command command) {
  auto& r = Registry();
  r.push_back(std::move(command));
  std::sort(r.begin(), r.end(), [](const Command& a, const Command& b) {
    return a.order != b.order ? a.order < b.order : a.name < b.name;
  });
  return true;
}

const std::vector<Command>& Commands() { return Registry(); }

CommandLine::CommandLine(std::string command, std::string usage_line, std::string what)
    : name(std::move(command)), usage(std::move(usage_line)), description(std::move(what)) {
  options.add_options()("help,h", "print this help and exit");
}

std::string CommandLine::Help() const {
  std::ostringstream out;
  out << "Usage: trackride " << name << ' ' << usage << "\n\n" << description << "\n\n" << options;
  out << "\nExit codes: 0 success, 1 usage error, 2 bad input data, 3 some items of a batch "
         "failed, 4 internal error.\n";
  return out.str();
}

void CommandLine::AddPositional(const std::string& option, const std::string& display) {
  positional.add(option.c_str(), 1);
  positional_names_.emplace_back(option, display);
}

bool CommandLine::Parse(const std::vector<std::string>& args) {
  const auto bare = [](std::string o) { return o.erase(0, o.find_first_not_of('-')); };
  try {
    po::store(po::command_line_parser(args).options(options).positional(positional).run(), values);
    if (values.count("help")) {
      std::cout << Help();
      return false;
    }
    po::notify(values);
  } catch (const po::required_option& e) {
    for (const auto& [option, display] : positional_names_) {
      if (option == bare(e.get_option_name())) {
        throw UsageError(display + " is missing (usage: trackride " + name + " " + usage + ")");
      }
    }
    throw UsageError(e.what());
  } catch (const po::unknown_option& e) {
    std::vector<std::string> known;
    for (const auto& o : options.options()) known.push_back(o->long_name());
    std::string problem = "unknown option " + e.get_option_name();
    if (const auto close = ClosestWord(bare(e.get_option_name()), known)) problem += "; did you mean --" + *close + "?";
    throw UsageError(problem);
  } catch (const po::error& e) {
    throw UsageError(e.what());
  }
  return true;
}

int RunGuarded(std::string_view command, const std::function<int()>& body) {
  const std::string prefix = "trackride " + std::string(command) + ": ";
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << prefix << "usage error: " << e.what() << " (see trackride " << command
              << " --help)\n";
    return static_cast<int>(ExitCode::kUsage);
  } catch (const po::error& e) {
    std::cerr << prefix << "usage error: " << e.what() << " (see trackride " << command
              << " --help)\n";
    return static_cast<int>(ExitCode::kUsage);
  } catch (const InputError& e) {
    std::cerr << prefix << "error: " << e.what() << '\n';
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const std::exception& e) {
    std::cerr << prefix << "internal error (please report): " << e.what() << '\n';
    return static_cast<int>(ExitCode::kInternal);
  }
}

void AddSpeedOption(po::options_description& d, const std::string& name, const std::string& what,
                    std::optional<double> default_mph) {
  const std::string dflt = default_mph ? " (default " + RoundForPeople(*default_mph) + " mph = " +
                                             RoundForPeople(*default_mph * kKilometresPerMile) + " km/h)"
                                       : "";
  d.add_options()((name + "-mph").c_str(), po::value<double>(),
                  (what + " [mph]; or --" + name + "-kmh" + dflt).c_str())(
      (name + "-kmh").c_str(), po::value<double>(), (what + " [km/h]; or --" + name + "-mph").c_str());
}

std::optional<double> SpeedMphFrom(const po::variables_map& v, const std::string& name, double max_mph) {
  const std::string mph = name + "-mph", kmh = name + "-kmh";
  if (v.count(mph) && v.count(kmh)) {
    throw OptionError("--" + kmh, "the speed is given twice, as --" + mph + " and --" + kmh + ": give one of them");
  }
  if (!v.count(mph) && !v.count(kmh)) return std::nullopt;
  const bool in_kmh = v.count(kmh) > 0;
  const double given = v[in_kmh ? kmh : mph].as<double>();
  const double speed_mph = in_kmh ? given / kKilometresPerMile : given;
  if (!(speed_mph > 0 && speed_mph <= max_mph)) {
    const std::string top = std::isfinite(max_mph) ? RoundForPeople(in_kmh ? max_mph * kKilometresPerMile : max_mph) : "inf";
    throw OptionError(SpeedOptionFrom(v, name), "expected a speed in (0, " + top + "] " +
                                                    (in_kmh ? "km/h" : "mph") + ", got " +
                                                    FormatDouble(given));
  }
  return speed_mph;
}

std::string SpeedOptionFrom(const po::variables_map& v, const std::string& name) {
  return "--" + name + (v.count(name + "-kmh") ? "-kmh" : "-mph");
}

std::array<double, 2> ParseNumberPair(const std::string& option, const std::string& text) {
  const auto comma = text.find(',');
  std::array<double, 2> v{};
  const auto parse = [&](std::string_view s, double& out) {
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && end == s.data() + s.size() && !s.empty() && std::isfinite(out);
  };
  if (comma == std::string::npos || !parse(std::string_view(text).substr(0, comma), v[0]) ||
      !parse(std::string_view(text).substr(comma + 1), v[1])) {
    throw OptionError(option, "expected two numbers LOW,HIGH; got \"" + text + "\"");
  }
  return v;
}

}  // namespace trackride::app
