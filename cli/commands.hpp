#pragma once
// The subcommand table: one line per subcommand in commands.cpp.
#include <string_view>
#include <vector>

#include "common.hpp"

namespace areabench::cli {
// A top-level subcommand name and one adder of it (a group such as `export` has several).
struct Command {
  std::string_view name;
  CommandAdder add;
};
std::vector<Command> commands();
}
