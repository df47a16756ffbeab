#include "areabench/format.hpp"

#include <fmt/format.h>

namespace areabench {

std::string num(double v, int significant) { return fmt::format("{:.{}g}", v, significant); }

}  // namespace areabench
