#pragma once
// External solvers over a pipe: a process (any language) speaks the versioned JSON-lines
// ask-tell protocol of docs/protocol/README.md on its stdin/stdout; areabench scores its
// candidates through an AskTellTask (counting, budget, anytime curve, re-scoring).
//
// Failure modes, each a status (never a hang of the runner, never a lost row):
//   - no final answer by the time budget + grace_s (or within grace_s of the stop message, or
//     idle_timeout_s of silence without a time budget): the process group gets SIGTERM, 1 s
//     later SIGKILL; status timeout with the best candidate evaluated;
//   - exit or crash before the final answer, a line that is not a protocol message, a process
//     that cannot be started: status error, the message ends with the tail of its stderr;
//   - a final answer that breaks a constraint: status invalid (an infeasible candidate is
//     answered with "feasible": false and counted).
// stdout and stderr are non-blocking pipes polled with timeouts; stderr is drained all along and
// only its last kStderrTail bytes are kept. The process is started by fork + exec (no shell),
// in its own process group, with PR_SET_PDEATHSIG (it dies with the runner).
#include <functional>
#include <string>
#include <vector>

#include "areabench/runner/ask_tell.hpp"
#include "areabench/runner/execute.hpp"
#include "areabench/runner/suite.hpp"

namespace areabench::runner {

inline constexpr int kExternalProtocolVersion = 1;
inline constexpr const char* kExternalProtocolName = "areabench-ask-tell";
inline constexpr size_t kStderrTail = 2048;          // bytes of stderr kept for messages
inline constexpr size_t kMaxLineBytes = 16u << 20;   // longest protocol line accepted
inline constexpr double kTermGraceS = 1.0;           // SIGTERM -> SIGKILL, s

// Runs the process `ext.command` on `task` until it answers, fails or is killed, and finishes the
// task (AskTellTask::finish / abort). Never throws for the process's behaviour. Stats added:
// process_exit_code (or -signal), process_cpu_s, protocol_messages.
const RunResult& run_external(AskTellTask& task, const ExternalSolver& ext);

// The sweep's counterpart of execute_run for {"external": ...} entries: builds the task (a
// problem that does not apply, or one the protocol does not carry, is status unsupported), runs
// the process, returns the result. `live` sees every improvement; on_solve_start runs once the
// problem is built. Never throws.
RunResult execute_external_run(const SuiteInstance& inst, const RunSpec& run, const SuiteSolver& solver,
                               std::uint64_t suite_seed, const ProgressHook& live,
                               const std::function<void()>& on_solve_start = {});

// The problem message (the first line the runner sends), as JSON text; throws
// std::invalid_argument for a problem whose decision the protocol does not carry (policies).
std::string external_problem_message(AskTellTask& task, const ExternalSolver& ext);

// Splits `solve --external CMD` into argv: whitespace separates, '...' and "..." group, a
// backslash escapes the next character; nothing is expanded. Throws std::invalid_argument for an
// unclosed quote or an empty command.
std::vector<std::string> split_command(const std::string& text);

}  // namespace areabench::runner
