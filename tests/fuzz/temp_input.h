#pragma once
/// The readers take paths: a fuzz target writes each input to one temporary file, made once
/// (in /dev/shm when there is one) and removed at exit.
#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "tests/fuzz/fuzz_check.h"

namespace lsb::fuzz {

class TempInput {
public:
    /// A new empty file named after `target`; fails the target when none can be made.
    static TempInput& make(const char* target) {
        static TempInput input(target);
        return input;
    }
    const std::string& path() const { return path_; }
    void write(const std::uint8_t* data, std::size_t size) const {
        const int fd = ::open(path_.c_str(), O_WRONLY | O_TRUNC);
        if (fd < 0) fail(target_, "cannot open the temporary file");
        std::size_t done = 0;
        while (done < size) {
            const ssize_t n = ::write(fd, data + done, size - done);
            if (n <= 0) fail(target_, "cannot write the temporary file");
            done += std::size_t(n);
        }
        ::close(fd);
    }

private:
    explicit TempInput(const char* target) : target_(target) {
        const char* tmp = std::getenv("TMPDIR");
        const char* dir = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : (tmp ? tmp : "/tmp");
        std::string pattern = std::string(dir) + "/lsb_" + target + "_XXXXXX";
        const int fd = ::mkstemp(pattern.data());
        if (fd < 0) fail(target, "cannot create a temporary file");
        ::close(fd);
        path_ = pattern;
    }
    ~TempInput() { ::unlink(path_.c_str()); }  // at exit: the one instance is a function's static
    const char* target_;
    std::string path_;
};

}  // namespace lsb::fuzz
