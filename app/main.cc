// trackride: permissible speeds for mine railways from track surveys.
// The executable only dispatches to the subcommands registered in app/cmd_*.cc.
#include <iostream>
#include <string>
#include <vector>

#include "app/cli.h"
#include "core/artefact.h"

namespace {

void PrintHelp() {
  std::cout << "Usage: trackride COMMAND [options]   (trackride COMMAND --help for its options)\n\n"
               "Turns survey runs of mine railways into per-road permissible-speed tables by the\n"
               "method of van Manen (NCB). Conventions: spatial frequency in cycles/m, one-sided\n"
               "spectral densities, SI units inside; speeds in mph and km/h.\n\nCommands:\n";
  for (const auto& c : trackride::app::Commands()) {
    std::cout << "  " << c.name << std::string(c.name.size() < 10 ? 10 - c.name.size() : 1, ' ')
              << c.summary << '\n';
  }
  std::cout << "\nOptions:\n  -h [ --help ]  print this help\n  --version      print the version\n"
               "\nExit codes: 0 success, 1 usage error, 2 bad input data, 3 some items of a batch "
               "failed,\n4 internal error.\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    PrintHelp();
    return static_cast<int>(trackride::ExitCode::kUsage);
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    PrintHelp();
    return 0;
  }
  if (args[0] == "--version") {
    std::cout << "trackride " << trackride::TrackrideVersion() << '\n';
    return 0;
  }
  for (const auto& c : trackride::app::Commands()) {
    if (c.name == args[0]) return c.run(std::vector<std::string>(args.begin() + 1, args.end()));
  }
  std::cerr << "trackride: usage error: unknown command \"" << args[0]
            << "\" (see trackride --help)\n";
  return static_cast<int>(trackride::ExitCode::kUsage);
}
