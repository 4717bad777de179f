#include "app/cli.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iostream>
#include <sstream>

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

bool CommandLine::Parse(const std::vector<std::string>& args) {
  try {
    po::store(po::command_line_parser(args).options(options).positional(positional).run(), values);
    if (values.count("help")) {
      std::cout << Help();
      return false;
    }
    po::notify(values);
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
