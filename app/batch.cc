#include "app/batch.h"

#include <iostream>
#include <optional>

#include "core/error.h"

namespace trackride::app {

namespace fs = std::filesystem;

std::vector<InputFile> ArtefactFiles(const fs::path& dir, const StageIndex& index, const std::string& item) {
  const fs::path path = FileInFolder(dir, item, (dir / "index.json").string(), "items");
  const std::string file = path.string();
  std::vector<InputFile> files{{item, Sha256File(path)}};
  const Json j = ReadJsonFile(path);
  if (!j.is_object()) throw InputError({.file = file}, "expected a JSON object (an artefact)");
  // Without a write id it is no file of this write either.
  CheckSameWrite(index, j.contains("write_id") && j["write_id"].is_string() ? j["write_id"].get<std::string>() : "none",
                 file);
  if (j.contains("csv") && j["csv"].is_string()) {
    const std::string csv = j["csv"].get<std::string>();
    const fs::path csv_path = FileInFolder(dir, csv, file, "csv");
    if (fs::exists(csv_path)) {
      files.push_back({csv, Sha256File(csv_path)});
      CheckCsvHash(files.back().sha256, j.value("csv_sha256", ""), file, csv);
    }
  }
  return files;
}

int RunItemBatch(const ItemBatch& batch, const fs::path& in, const std::string& input_stage, const fs::path& out,
                 Provenance all) {
  OutputFolder folder(out, {in});
  const StageIndex index = ReadStageIndex(in, input_stage);
  if (index.items.empty()) {
    throw InputError({.file = (in / "index.json").string(), .field = "items"},
                     "expected at least one " + batch.noun + " artefact");
  }
  // Every item's files first: a folder that mixes writes is refused as a whole, before anything
  // is computed; an item that cannot be read costs only itself.
  const std::size_t n = index.items.size();
  std::vector<std::vector<InputFile>> files(n);
  std::vector<std::optional<InputError>> failed(n);
  Provenance basis = all;
  for (std::size_t i = 0; i < n; ++i) {
    try {
      files[i] = ArtefactFiles(in, index, index.items[i]);
      basis.inputs.insert(basis.inputs.end(), files[i].begin(), files[i].end());
    } catch (const ForeignFileError&) {
      throw;
    } catch (const InputError& e) {
      failed[i] = e;
    }
  }
  folder.SetWriteBasis(basis);
  StageIndex result{.stage = batch.command, .survey = index.survey, .items = {}, .provenance = {},
                    .write_id = folder.write_id()};
  std::vector<InputError> errors;
  for (std::size_t i = 0; i < n; ++i) {
    try {
      if (failed[i]) throw *failed[i];
      result.items.push_back(batch.one({in, index, index.items[i], files[i], folder}));
      all.inputs.insert(all.inputs.end(), files[i].begin(), files[i].end());
    } catch (const ForeignFileError&) {
      throw;  // the folder changed while it was read: nothing of it is trusted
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
  WriteStageIndex(folder.staging(), result);
  folder.Commit();
  if (!errors.empty()) {
    std::cerr << prefix << errors.size() << " of " << index.items.size() << ' ' << batch.nouns
              << " failed; the others are in " << out.string() << '\n';
    return static_cast<int>(ExitCode::kPartialBatch);
  }
  return 0;
}

}  // namespace trackride::app
