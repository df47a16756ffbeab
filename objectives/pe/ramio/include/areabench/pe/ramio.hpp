// RAM 1.5 file formats for areabench_pe: reader of ram.in, writers of tl.line and an ASCII
// tl.grid. The solver library itself does no I/O.
//
// ram.in (Fortran list-directed records, one per line; text after the needed values on a line
// is ignored, blank lines are skipped, Fortran 'd' exponents are accepted, values may continue
// on the next line when the rest of a line is empty):
//   title
//   freq zs zr
//   rmax dr ndr
//   zmax dz ndz zmplt
//   c0 np ns rs
//   rb zb            (repeated; terminated by a line with rb < 0, e.g. "-1 -1")
//   z cw             (repeated; terminated by z < 0)   } profile set at range 0
//   z cb             (terminated by z < 0)             }
//   z rhob           (terminated by z < 0)             }
//   z attn           (terminated by z < 0)             }
//   rp               } optional, repeated: range of the next profile set,
//   z cw ... / z cb ... / z rhob ... / z attn ...       } followed by its four profiles
//
// tl.line (as RAM): one line per march range, "range_m TL_dB" at zr.
// tl.grid (areabench ASCII, replaces RAM's unformatted binary):
//   line 1: a '#' comment naming the format
//   line 2: n_ranges n_depths
//   line 3: the n_depths depths (m) of RAM's tl.grid rows, (I-1)·dz for I = ndz, 2ndz, .. <= nzplt
//   then n_ranges lines: range (m, every ndr-th march range) and n_depths TL values (dB re 1 m).
#pragma once

#include <istream>
#include <stdexcept>
#include <string>

#include "areabench/pe/input.hpp"
#include "areabench/pe/solver.hpp"

namespace areabench::pe {

// Malformed ram.in: what() is "<file>:<line>: expected <what>, found '<text>'" (or, for a
// problem that fails validation, "<file>: <validation message>").
class RamFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RamInput {
  std::string title;
  Problem problem;
};

// Parses ram.in text; `name` is used in error messages.
RamInput parse_ram_in(std::istream& in, const std::string& name);
// Reads and parses a file; also throws RamFormatError if it cannot be opened.
RamInput read_ram_in(const std::string& path);

struct RamRun {
  RamInput input;
  Result result;  // line_* (tl.line) filled, grid_* (tl.grid) too when asked for
};

// Reads ram_in_path, validates, runs the march with RAM's tl.line output and, with_grid, the
// tl.grid (its TL at every grid point and ndr-th range costs a logarithm each; skipped otherwise).
RamRun run_ram_file(const std::string& ram_in_path, bool with_grid = true);

// Atomic writers by areabench::write_file_atomic (areabench/fileio.hpp: a symlink, device, FIFO or
// folder at `path` is refused; InputError naming `label` and the errno on any I/O failure).
void write_tl_line(const std::string& path, const Result& result, const std::string& label = "tl.line");
void write_tl_grid(const std::string& path, const Result& result, const std::string& label = "tl.grid");

}  // namespace areabench::pe
