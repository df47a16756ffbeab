// A plugin of another ABI: compiled against a fingerprint of the public headers in which
// make_ga(const GaOptions&) became make_ga(GaOptions) (tests/plugins/CMakeLists.txt), with no
// number bumped by hand. The loader must refuse it by the first member alone, naming the file
// and both ABI fingerprints.
#include "areabench/plugin.hpp"

namespace {
constexpr areabench::Plugin kPlugin{areabench::kPluginAbi, "0.0.0", "none", nullptr, 0, nullptr, 0};
}  // namespace

AREABENCH_PLUGIN_EXPORT const areabench::Plugin* areabench_plugin() { return &kPlugin; }
