#include "reports/reference_curves.h"

#include <algorithm>
#include <map>
#include <set>

namespace trackride::reports {

ReferenceCurves LoadReferenceCurves(const std::filesystem::path& dir,
                                    const std::vector<std::pair<std::string, std::string>>& wanted,
                                    std::vector<std::string>& missing) {
  ReferenceCurves out;
  std::map<std::string, std::vector<ReferenceSpectrum>> files;  // file name -> its references
  for (const auto& want : wanted) {
    const std::string& file = want.first;
    const std::string& id = want.second;
    const std::filesystem::path path = dir / file;
    if (!files.count(file)) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec)) {
        missing.push_back(file + ": " + id);
        continue;
      }
      std::set<std::string> ids;
      files.emplace(file, ReadReferenceFile(path, ids));
      out.files.push_back({"references/" + file, Sha256File(path)});
    }
    const std::vector<ReferenceSpectrum>& refs = files.at(file);
    const auto found = std::find_if(refs.begin(), refs.end(), [&](const ReferenceSpectrum& r) { return r.id == id; });
    if (found == refs.end()) {
      missing.push_back(file + ": " + id);
      continue;
    }
    out.curves.push_back(*found);
  }
  return out;
}

}  // namespace trackride::reports
