#include "areabench/format.hpp"

#include <fmt/format.h>

namespace areabench {

std::string num(double v) { return fmt::format("{:.10g}", v); }

}  // namespace areabench
