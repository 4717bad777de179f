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
#include "core/output_folder.h"

namespace trackride::app {

// The artefact `item` of the folder `dir` read with `index` (a JSON file) and the CSV it
// names (its "csv" member), with their SHA-256: the CSV holds the numbers, so provenance
// hashes it too. Throws InputError for an unreadable item; ForeignFileError for an item of
// another write than the index's, a CSV name leading out of `dir`, or a CSV other than the
// one the JSON was written with (its "csv_sha256").
std::vector<InputFile> ArtefactFiles(const std::filesystem::path& dir, const StageIndex& index,
                                     const std::string& item);

// One item of a batch, as the stage's function sees it.
struct BatchItem {
  const std::filesystem::path& dir;      // the input folder
  const StageIndex& index;               // its index (for ReadChannelItem / ReadSpectrumItem)
  const std::string& name;               // the item: a JSON file in `dir`
  const std::vector<InputFile>& inputs;  // its files (ArtefactFiles), for its own provenance
  const OutputFolder& out;               // write into out.staging(), with out.write_id()
};

// A stage command run over the items of its input folder's index.json, one at a time.
struct ItemBatch {
  std::string command;  // "psd": this stage, in messages and as the output index's stage
  std::string noun;     // "channel", "spectrum": what an item is, in messages
  std::string nouns;    // "channels", "spectra"
  // Reads the item, computes and writes its artefact, and returns the artefact's file name.
  // Throws InputError for a bad item.
  std::function<std::string(const BatchItem& item)> one;
};

// Opens `out` as an OutputFolder (lock; `in` must not overlap it), reads `in`/index.json (which
// must be of stage `input_stage`), checks that every item is of the index's write (exit 2 for a
// mix, before anything is computed), and runs `batch.one` on every item. Writes index.json
// listing the artefacts written, with the provenance `all` plus every written item's files,
// and commits the folder. The write id is derived from `all` with every item's files. A bad
// item is reported on stderr and skipped: the result is exit code 3 if others were written; if
// none was, the first error is thrown (exit 2) after the others are reported, and `out` is
// left as it was. An index without items is exit 2.
int RunItemBatch(const ItemBatch& batch, const std::filesystem::path& in, const std::string& input_stage,
                 const std::filesystem::path& out, Provenance all);

}  // namespace trackride::app
