#include "app/batch.h"

#include <fstream>
#include <iostream>

#include "core/error.h"

namespace trackride::app {

namespace fs = std::filesystem;

std::vector<InputFile> ArtefactFiles(const fs::path& dir, const std::string& item) {
  std::vector<InputFile> files{{item, Sha256File(dir / item)}};
  std::ifstream in(dir / item);
  const Json j = Json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_object() && j.contains("csv") && j["csv"].is_string()) {
    const std::string csv = j["csv"].get<std::string>();
    if (fs::exists(dir / csv)) files.push_back({csv, Sha256File(dir / csv)});
  }
  return files;
}

int RunItemBatch(const ItemBatch& batch, const fs::path& in, const std::string& input_stage, const fs::path& out,
                 Provenance all) {
  const StageIndex index = ReadStageIndex(in, input_stage);
  if (index.items.empty()) {
    throw InputError({.file = (in / "index.json").string(), .field = "items"},
                     "expected at least one " + batch.noun + " artefact");
  }
  EnsureOutputDir(out);
  StageIndex result{.stage = batch.command, .survey = index.survey, .items = {}, .provenance = {}};
  std::vector<InputError> errors;
  for (const std::string& item : index.items) {
    try {
      const std::vector<InputFile> files = ArtefactFiles(in, item);
      result.items.push_back(batch.one(item, files));
      all.inputs.insert(all.inputs.end(), files.begin(), files.end());
    } catch (const InputError& e) {
      errors.push_back(e);
    }
  }
  const std::string prefix = "trackride " + batch.command + ": ";
  // None written: exit 2 with the first error, the others listed before it.
  for (std::size_t i = result.items.empty() ? 1 : 0; i < errors.size(); ++i) {
    std::cerr << prefix << "error: " << errors[i].what() << '\n';
  }
  if (result.items.empty()) throw errors.front();
  result.provenance = ToJson(all);
  WriteStageIndex(out, result);
  if (!errors.empty()) {
    std::cerr << prefix << errors.size() << " of " << index.items.size() << ' ' << batch.nouns
              << " failed; the others are in " << out.string() << '\n';
    return static_cast<int>(ExitCode::kPartialBatch);
  }
  return 0;
}

}  // namespace trackride::app
