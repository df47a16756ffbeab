#pragma once
// The fleet-file branch of parse_instance (fleet.cpp): a JSON object with a "fleet" member.
#include <string>

#include "areabench/instance.hpp"
#include "areabench/json_reader.hpp"

namespace areabench::detail {

// Parses the area and its vehicles (instances/README.md, "Fleet files"); each section is parsed
// by parse_instance. Throws InputError naming the fleet file and the field.
Instance parse_fleet(const json& doc, const std::string& file);

}  // namespace areabench::detail
