#pragma once
// Runs the lsbench binary (path in the LSB_LSBENCH compile definition) as a user would, for
// the CLI-level tests: exit status, stdout and stderr of one command line.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace lsb::testing {

struct CliResult {
    int status = -1;  ///< exit status, or 128 + the signal that ended it
    std::string out, err;
};

/// `args` go through the shell as written (quote what needs quoting).
inline CliResult lsbench(const std::string& args) {
    namespace fs = std::filesystem;
    const fs::path err_file = fs::temp_directory_path() / ("lsb_cli_err_" + std::to_string(::getpid()));
    const std::string cmd = std::string(LSB_LSBENCH) + " " + args + " 2>" + err_file.string();
    CliResult r;
    FILE* p = popen(cmd.c_str(), "r");
    std::array<char, 4096> buf{};
    while (std::fgets(buf.data(), int(buf.size()), p)) r.out += buf.data();
    const int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    std::ifstream in(err_file);
    std::stringstream ss;
    ss << in.rdbuf();
    r.err = ss.str();
    fs::remove(err_file);
    return r;
}

/// Status 2, and stderr ends with one error line "lsbench: error: ..." naming `needle`
/// (progress lines may come before it).
inline void expect_input_error(const CliResult& r, const std::string& needle) {
    EXPECT_EQ(r.status, 2) << r.err;
    ASSERT_FALSE(r.err.empty());
    ASSERT_EQ(r.err.back(), '\n') << r.err;
    const auto start = r.err.rfind('\n', r.err.size() - 2);
    const std::string last = r.err.substr(start == std::string::npos ? 0 : start + 1);
    EXPECT_EQ(last.rfind("lsbench: error: ", 0), 0u) << r.err;
    EXPECT_NE(last.find(needle), std::string::npos) << "expected '" << needle << "' in: " << r.err;
}

}  // namespace lsb::testing
