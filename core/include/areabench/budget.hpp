#pragma once
// Budget honesty: when a solve's wall time passed its time limit by more than
// kTimeLimitTolerance (10 %), note_time_limit_overrun records stats["time_limit_overrun_s"] =
// wall - limit (s) and says so in the message. The callers of Solver::solve (the CLI's solve and
// sweep, the runner) apply it, so no solver can hide an overrun.
#include "areabench/solver.hpp"

namespace areabench {

inline constexpr double kTimeLimitTolerance = 0.10;
void note_time_limit_overrun(SolveSummary& s, const Budget& b);

}  // namespace areabench
