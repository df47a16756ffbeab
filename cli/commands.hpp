#pragma once
// The subcommand table: one line per subcommand in commands.cpp.
#include <vector>

#include "common.hpp"

namespace areabench::cli {
std::vector<CommandAdder> commands();
}
