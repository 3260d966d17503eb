// jointdyn/core/memory.cpp: glibc's malloc thresholds (core/memory.hpp).
#include "core/memory.hpp"

#include <mutex>
#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace jointdyn {

void retain_freed_memory() {
#ifdef __GLIBC__
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
  });
#endif
}

}  // namespace jointdyn
