#pragma once
// sift's exit codes (README, DESIGN §7), chosen by the commands (commands/); the workflows below
// return results. (A sweep records each run's would-be `sift run` status in its outcome file.)
namespace sift::cli {

inline constexpr int exit_ok = 0;          // success; a verification that passed
inline constexpr int exit_verdict = 1;     // the verdict failed, or the engines disagree
inline constexpr int exit_usage = 2;       // bad input or usage (ConfigError, IoError)
inline constexpr int exit_failed_run = 3;  // a run that failed or was interrupted

}  // namespace sift::cli
