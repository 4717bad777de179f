#include "core/huge_pages.h"

#include <sys/mman.h>

#include <cstdint>

namespace trackride {

void AdviseHugePages(const std::vector<double>& v) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHugePage = std::uintptr_t{1} << 21;
  if (v.capacity() < 2 * kHugePage / sizeof(double)) return;  // under 4 MiB: no gain
  // The whole huge pages within the reserved memory.
  const auto begin =
      (reinterpret_cast<std::uintptr_t>(v.data()) + kHugePage - 1) & ~(kHugePage - 1);
  const auto end = reinterpret_cast<std::uintptr_t>(v.data() + v.capacity()) & ~(kHugePage - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)v;
#endif
}

}  // namespace trackride
