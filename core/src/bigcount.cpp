#include "areabench/bigcount.hpp"

#include <cmath>

namespace areabench {

namespace {
constexpr std::uint32_t kBase = 1000000000u;
}

BigCount::BigCount(std::uint64_t v) {
  while (v) {
    limbs_.push_back(static_cast<std::uint32_t>(v % kBase));
    v /= kBase;
  }
}

BigCount& BigCount::operator+=(const BigCount& o) {
  if (o.limbs_.size() > limbs_.size()) limbs_.resize(o.limbs_.size(), 0);
  std::uint64_t carry = 0;
  for (size_t i = 0; i < limbs_.size(); ++i) {
    std::uint64_t s = carry + limbs_[i] + (i < o.limbs_.size() ? o.limbs_[i] : 0);
    limbs_[i] = static_cast<std::uint32_t>(s % kBase);
    carry = s / kBase;
  }
  if (carry) limbs_.push_back(static_cast<std::uint32_t>(carry));
  return *this;
}

bool BigCount::operator<=(const BigCount& o) const {
  if (limbs_.size() != o.limbs_.size()) return limbs_.size() < o.limbs_.size();
  for (size_t i = limbs_.size(); i-- > 0;)
    if (limbs_[i] != o.limbs_[i]) return limbs_[i] < o.limbs_[i];
  return true;
}

bool BigCount::fits_uint64() const { return *this <= BigCount(UINT64_MAX); }

std::uint64_t BigCount::to_uint64() const {
  std::uint64_t v = 0;
  for (size_t i = limbs_.size(); i-- > 0;) v = v * kBase + limbs_[i];
  return v;
}

bool BigCount::exact_in_double() const { return *this <= BigCount(std::uint64_t{1} << 53); }

double BigCount::to_double() const {
  double v = 0;
  for (size_t i = limbs_.size(); i-- > 0;) v = v * kBase + limbs_[i];
  return v;
}

std::string BigCount::str() const {
  if (limbs_.empty()) return "0";
  std::string s = std::to_string(limbs_.back());
  for (size_t i = limbs_.size() - 1; i-- > 0;) {
    std::string part = std::to_string(limbs_[i]);
    s += std::string(9 - part.size(), '0') + part;
  }
  return s;
}

}  // namespace areabench
