#pragma once
#include <string>

#include "areabench/errors.hpp"
#include "areabench/instance.hpp"

namespace areabench::test {

inline std::string instance_path(const std::string& name) { return std::string(AREABENCH_INSTANCES) + "/" + name; }
inline Instance bundled(const std::string& name) { return load_instance(instance_path(name)); }

}  // namespace areabench::test
