// A plugin built for another plugin ABI (kPluginAbi + 1000): the loader must refuse it by
// the first member alone, naming the file and both ABI numbers.
#include "areabench/plugin.hpp"

namespace {
constexpr areabench::Plugin kPlugin{areabench::kPluginAbi + 1000, "0.0.0", "none", nullptr, 0, nullptr, 0};
}  // namespace

AREABENCH_PLUGIN_EXPORT const areabench::Plugin* areabench_plugin() { return &kPlugin; }
