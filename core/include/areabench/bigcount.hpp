#pragma once
// Exact non-negative integer for path counts (they pass 10^9 easily and 2^128 on big graphs):
// base-10^9 limbs, addition only, never wraps.
#include <cstdint>
#include <string>
#include <vector>

namespace areabench {

class BigCount {
 public:
  BigCount(std::uint64_t v = 0);
  BigCount& operator+=(const BigCount& o);
  bool operator<=(const BigCount& o) const;
  bool operator==(const BigCount& o) const { return limbs_ == o.limbs_; }
  bool fits_uint64() const;
  std::uint64_t to_uint64() const;  // precondition: fits_uint64()
  // True when the value is exactly representable as an IEEE double (<= 2^53).
  bool exact_in_double() const;
  double to_double() const;  // nearest double (for ratios and logs)
  std::string str() const;

 private:
  std::vector<std::uint32_t> limbs_;  // little-endian base 1e9; empty means 0
};

}  // namespace areabench
