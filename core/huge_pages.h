// Memory for large arrays that are filled once (a record's columns, its grid values).
#pragma once

#include <vector>

namespace trackride {

// Asks the kernel for transparent huge pages on the reserved memory of `v`, before it is
// touched: filling fresh memory a 4 KiB page at a time costs a page fault per 512 doubles, more
// than parsing them (bench/csv_read/README.md). Debian's kernel gives huge pages to regions that
// ask ("madvise" mode). A hint only: under 4 MiB of capacity, or where the kernel declines,
// nothing changes.
void AdviseHugePages(const std::vector<double>& v);

}  // namespace trackride
