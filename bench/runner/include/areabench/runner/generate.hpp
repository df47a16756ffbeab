#pragma once
// Random but physically plausible instances (`areabench generate`): a shelf or flat-bottom section
// with a parametric thermocline prior (the "thermocline" model and "shelf_break" bathymetry of
// instances/README.md). Drawn from a seeded mt19937_64, so (family, seed, index) fixes the file.
#include <cstdint>
#include <string>
#include <vector>

namespace areabench::runner {

// Known families: "shelf" (shelf break, thermocline deepening offshore, internal wave) and
// "flat" (flat bottom, level thermocline). Throws std::invalid_argument for another name.
std::vector<std::string> generator_families();

// The instance JSON text of member `index` of a family; it parses with load_instance and has a
// path graph with at least one path. Deterministic in (family, seed, index).
std::string generate_instance(const std::string& family, std::uint64_t seed, int index);

// Writes `count` files DIR/FAMILY-SEED-III.json; returns their paths.
std::vector<std::string> generate_instances(const std::string& family, int count, std::uint64_t seed,
                                            const std::string& out_dir);

}  // namespace areabench::runner
