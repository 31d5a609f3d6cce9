#pragma once
// Runs programs as a user would, for the CLI-level tests: exit status, stdout and stderr of
// one command line. lsbench is the binary in the LSB_LSBENCH compile definition, lsbench_faulty
// (tests/support/faulty_lsbench.cpp) the one in LSB_LSBENCH_FAULTY.
#include <gtest/gtest.h>
#include <sys/types.h>

#include <string>
#include <vector>

namespace lsb::testing {

struct CliResult {
    int status = -1;  ///< exit status, or 128 + the signal that ended it
    std::string out, err;
};

/// Runs `command` through the shell (quote what needs quoting).
CliResult run_command(const std::string& command);

/// lsbench with `args`, through the shell as written.
inline CliResult lsbench(const std::string& args) { return run_command(std::string(LSB_LSBENCH) + " " + args); }

/// The environment that makes lsbench_faulty's `linespace` break its line spaces: `fault` is
/// "full" (every shaft marked non-empty: exact, no skips) or "inverted" (every bit flipped:
/// wrong skips); "" runs it healthy.
inline std::string fault_environment(const std::string& fault) { return "LSB_FAULTY_LINESPACE=" + fault + " "; }
/// lsbench_faulty with `fault` (see fault_environment) and `args`, through the shell.
inline CliResult faulty_lsbench(const std::string& fault, const std::string& args) {
    return run_command(fault_environment(fault) + LSB_LSBENCH_FAULTY + " " + args);
}

/// Starts `argv` (argv[0] a path) without waiting, stdout and stderr appended to `log`;
/// returns the child's pid.
pid_t spawn_program(const std::vector<std::string>& argv, const std::string& log);
/// Waits for `pid`: its exit status, or minus the signal that ended it.
int wait_exit(pid_t pid);
/// spawn_program of lsbench with `args`.
inline pid_t spawn_lsbench(std::vector<std::string> args, const std::string& log) {
    args.insert(args.begin(), LSB_LSBENCH);
    return spawn_program(args, log);
}

/// Status 2, and stderr ends with one error line "lsbench: error: ..." naming `needle`
/// (progress lines may come before it).
void expect_input_error(const CliResult& r, const std::string& needle);

}  // namespace lsb::testing
