#pragma once
// gnuplot as a child process, never through a shell (paths and names may hold any character).
// Private to the runner library.
#include <string>

namespace areabench::runner {

// Runs `gnuplot` (an executable path) in working directory `dir` with `script` on its stdin and
// its stdout and stderr in the file `log`. Returns gnuplot's exit status; -1 when it could not be
// started, 127 when exec failed, 128 + N when killed by signal N.
int run_gnuplot(const std::string& gnuplot, const std::string& dir, const std::string& script, const std::string& log);

// One SVG figure: runs `head`, `set output '<temporary>'`, `tail`, where the temporary is a file
// that mkstemp made in `dir` (gnuplot never opens NAME.svg, so a link or device planted there is
// not written through); on exit status 0 the SVG text is moved into *svg and the temporary removed.
// Returns the exit status as run_gnuplot does (-1 also when no temporary could be made).
int run_gnuplot_svg(const std::string& gnuplot, const std::string& dir, const std::string& head, const std::string& tail,
                    const std::string& log, std::string* svg);

// A string inside a gnuplot double-quoted literal printed with `noenhanced`: quotes and
// backslashes escaped, a backquote (gnuplot's command substitution) made an apostrophe, control
// characters made spaces. gnuplot_quote() in report.hpp is the enhanced-text variant.
std::string gnuplot_plain_quote(const std::string& s);

}  // namespace areabench::runner
