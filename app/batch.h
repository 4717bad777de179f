// What the stage commands that read a previous stage's folder share: the files an artefact
// is made of, for provenance, and a run over the items in which a bad item costs only itself.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/artefact.h"
#include "core/channel_io.h"

namespace trackride::app {

// The artefact `item` (a JSON file in `dir`) and the CSV it names (its "csv" member), with
// their SHA-256: the CSV holds the numbers, so provenance hashes it too.
std::vector<InputFile> ArtefactFiles(const std::filesystem::path& dir, const std::string& item);

// A stage command run over the items of its input folder's index.json, one at a time.
struct ItemBatch {
  std::string command;  // "psd": this stage, in messages and as the output index's stage
  std::string noun;     // "channel", "spectrum": what an item is, in messages
  std::string nouns;    // "channels", "spectra"
  // Reads item `item` of `in`, computes and writes its artefact into `out`, and returns the
  // artefact's file name; `inputs` are its files (ArtefactFiles) for its own provenance.
  // Throws InputError for a bad item.
  std::function<std::string(const std::string& item, const std::vector<InputFile>& inputs)> one;
};

// Reads `in`/index.json (which must be of stage `input_stage`), creates `out`, and runs
// `batch.one` on every item. Writes `out`/index.json listing the artefacts written, with the
// provenance `all` plus every written item's files. A bad item is reported on stderr and
// skipped: the result is exit code 3 if others were written; if none was, the first error is
// thrown (exit 2) after the others are reported. An index without items is exit 2.
int RunItemBatch(const ItemBatch& batch, const std::filesystem::path& in, const std::string& input_stage,
                 const std::filesystem::path& out, Provenance all);

}  // namespace trackride::app
