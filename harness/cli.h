#pragma once
/// lsbench's command line (HARNESS.md, "Commands"): parses argv, runs the subcommand and turns
/// its errors into one line on stderr and the exit status (0 ok, 1 a mismatch, 2 bad input,
/// 3 an internal error). harness/main.cpp is only this call; a test program may change the
/// registry (registry.h) first and then hand over to it.
namespace lsb {

int lsbench_main(int argc, char** argv);

}  // namespace lsb
