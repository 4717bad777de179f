// How the stage commands that run over the items of their input folder (psd, invert) end: a
// bad item costs only itself (exit 3 when others were written); none written is exit 2.
#pragma once

#include <filesystem>
#include <string>

#include "core/output_folder.h"
#include "pipeline/stages.h"

namespace trackride::app {

// Reports `r`'s errors on stderr ("trackride COMMAND: error: ..."). If no item was written,
// throws the first error (exit 2) after the others, and `folder` is not committed: the target
// is left as it was. Otherwise commits `folder` and returns 0, or exit code 3 with a line saying
// how many of the `nouns` failed. An error about a quantity of `names` names its option.
int FinishBatch(const std::string& command, const std::string& nouns, const pipeline::BatchOutcome& r,
                OutputFolder& folder, const std::filesystem::path& out, const OptionNames& names = {});

}  // namespace trackride::app
