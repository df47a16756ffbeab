#pragma once
// Numbers in messages, the way a person writes them: up to `significant` digits (default 10), no
// trailing zeros ("1000 m", "0.25 m", "1e-09 m/s"), never std::to_string's fixed six decimals.
#include <string>

namespace areabench {

std::string num(double v, int significant = 10);

}  // namespace areabench
