#pragma once
// gnuplot as a child process, never through a shell (paths and names may hold any character).
// Private to the runner library.
#include <string>

namespace areabench::runner {

// Runs `gnuplot` (an executable path) in working directory `dir` with `script` on its stdin and
// its stdout and stderr in the file `log`. Returns gnuplot's exit status; -1 when it could not be
// started, 127 when exec failed, 128 + N when killed by signal N.
int run_gnuplot(const std::string& gnuplot, const std::string& dir, const std::string& script, const std::string& log);

// A string inside a gnuplot double-quoted literal printed with `noenhanced`: quotes and
// backslashes escaped, a backquote (gnuplot's command substitution) made an apostrophe, control
// characters made spaces. gnuplot_quote() in report.hpp is the enhanced-text variant.
std::string gnuplot_plain_quote(const std::string& s);

}  // namespace areabench::runner
