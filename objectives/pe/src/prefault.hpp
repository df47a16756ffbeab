// Vectors whose pages are mapped in one system call instead of one page fault per page touched.
// A PE march writes every page of its stage matrices (np·(n+1)·96 bytes: 2.5 MB for a 3200-point,
// 8-term grid) once per process; on virtual machines a page fault costs tens of microseconds, so
// the faults of a short march weigh like the march itself (issue 25.5).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace areabench::pe::detail {

// Maps the whole pages inside [p, p + bytes) writable (MADV_POPULATE_WRITE, Linux >= 5.14); a
// failure (older kernel, other system) only loses the speed-up: the pages then fault as usual.
inline void prefault(void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  static const std::uintptr_t page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  if (bytes < 4 * page) return;
  const std::uintptr_t a = (reinterpret_cast<std::uintptr_t>(p) + page - 1) & ~(page - 1);
  const std::uintptr_t b = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(page - 1);
  if (b > a) (void)madvise(reinterpret_cast<void*>(a), b - a, MADV_POPULATE_WRITE);
#else
  (void)p;
  (void)bytes;
#endif
}

// v.assign(n, x), with a new allocation prefaulted before it is filled.
template <class T>
void assign_prefaulted(std::vector<T>& v, std::size_t n, const T& x) {
  if (v.capacity() < n) {
    std::vector<T>().swap(v);
    v.reserve(n);
    prefault(v.data(), n * sizeof(T));
  }
  v.assign(n, x);
}

}  // namespace areabench::pe::detail
