#include "app/batch.h"

#include <iostream>

#include "core/error.h"

namespace trackride::app {

int FinishBatch(const std::string& command, const std::string& nouns, const pipeline::BatchOutcome& r,
                OutputFolder& folder, const std::filesystem::path& out, const OptionNames& names) {
  const std::string prefix = "trackride " + command + ": ";
  // None written: exit 2 with the first error, the others listed before it.
  for (std::size_t i = r.written.empty() ? 1 : 0; i < r.errors.size(); ++i) {
    std::cerr << prefix << "error: " << NamedByOption(r.errors[i], names).what() << '\n';
  }
  if (r.written.empty()) throw NamedByOption(r.errors.front(), names);
  folder.Commit();
  if (!r.errors.empty()) {
    std::cerr << prefix << r.errors.size() << " of " << r.items << ' ' << nouns << " failed; the others are in "
              << out.string() << '\n';
    return static_cast<int>(ExitCode::kPartialBatch);
  }
  return 0;
}

}  // namespace trackride::app
