#pragma once
// Random but physically plausible instances (`areabench generate`): a shelf or flat-bottom section
// with a parametric thermocline prior (the "thermocline" model and "shelf_break" bathymetry of
// instances/README.md). Drawn from a seeded mt19937_64, so (family, seed, index) fixes the file.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace areabench::runner {

// Known family points: "shelf" (shelf break, thermocline deepening offshore, internal wave),
// "flat" (flat bottom, level thermocline), and graded families whose point fixes one difficulty
// knob while the rest is drawn: size-1..5 (about 10^3, 10^5, 10^7, 10^9.5, 10^12 paths),
// corr-1..5 (Lr = 0.25..4 stage spacings), thermo-1..4 (thermocline thickness 0.5..4 level
// spacings), bathy-flat / bathy-shelf / bathy-seamount, noise-1..4 (Rω 0.01..0.64 (m/s)²).
// Every member's SVP grid resolves its thermocline: its σ peak is at least 90 % of the peak on a
// 0.25 m-step twin of the same draw (the file's description states the figure).
std::vector<std::string> generator_families();
// One line on what a family point fixes; "" for an unknown name.
std::string generator_family_help(const std::string& family);

// The instance JSON text of member `index` of a family; it parses with load_instance and has a
// path graph with at least one path. Deterministic in (family, seed, index).
std::string generate_instance(const std::string& family, std::uint64_t seed, int index);

// Writes `count` files DIR/FAMILY-SEED-III.json; returns their paths. `written` (may be empty)
// is called after each file with its index and path.
std::vector<std::string> generate_instances(const std::string& family, int count, std::uint64_t seed,
                                            const std::string& out_dir,
                                            const std::function<void(int, const std::string&)>& written = {});

}  // namespace areabench::runner
