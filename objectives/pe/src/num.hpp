#pragma once
// Numbers in the PE's error messages as a person writes them (areabench::num's rule; the PE
// library does not depend on areabench_core).
#include <fmt/format.h>

#include <string>

namespace areabench::pe::detail {
inline std::string num(double v) { return fmt::format("{:.10g}", v); }
}  // namespace areabench::pe::detail
