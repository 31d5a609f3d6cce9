#pragma once
// Files the tests write: a temporary folder that cleans up after itself, whole-file reads and
// writes, gzip streams and random bytes.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace lsb::testing {

/// A fresh, empty folder <system temp>/<prefix>_<pid>_<n>, removed with everything in it when
/// the object goes.
class TempDir {
public:
    explicit TempDir(const std::string& prefix);
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
    std::string file(const std::string& name) const { return (path_ / name).string(); }

private:
    std::filesystem::path path_;
};

/// Writes `bytes` to `path` as they are; returns the path.
std::string write_file(const std::filesystem::path& path, const std::string& bytes);
std::string read_file(const std::filesystem::path& path);
/// `bytes` as one gzip member (zlib, level 9).
std::string gzipped(const std::string& bytes);
/// `n` bytes from a fixed-seed generator: garbage that is the same on every run.
std::string random_bytes(std::size_t n, std::uint32_t seed);

}  // namespace lsb::testing
