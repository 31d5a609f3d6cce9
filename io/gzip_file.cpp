#include "io/gzip_file.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "core/error.h"

namespace lsb {

namespace {

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};

std::string read_raw_file(const std::string& path) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) throw InputError(path + ": no such file");
    if (std::filesystem::is_directory(status)) throw InputError(path + ": is a directory, not a scene file");
    std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
    if (!file) throw InputError(path + ": cannot open (" + std::strerror(errno) + ")");

    // Read in chunks rather than trusting file_size(), which lies for pipes and special
    // files; it only sizes the first allocation.
    std::string bytes;
    const auto size_hint = std::filesystem::file_size(path, ec);
    if (!ec) bytes.reserve(std::size_t(std::min<std::uintmax_t>(size_hint, kMaxSceneFileBytes)) + 1);
    constexpr std::size_t kChunk = std::size_t(1) << 20;
    for (;;) {
        const std::size_t old = bytes.size();
        bytes.resize(old + kChunk);
        const std::size_t got = std::fread(bytes.data() + old, 1, kChunk, file.get());
        bytes.resize(old + got);
        if (bytes.size() > kMaxSceneFileBytes)
            throw InputError(path + ": larger than the " + std::to_string(kMaxSceneFileBytes >> 20) + " MiB limit");
        if (got < kChunk) break;
    }
    if (std::ferror(file.get())) throw InputError(path + ": read error (" + std::strerror(errno) + ")");
    return bytes;
}

bool only_zero_bytes(const unsigned char* p, std::size_t n) {
    return std::all_of(p, p + n, [](unsigned char c) { return c == 0; });
}

/// The gzip trailer's ISIZE (size mod 2^32 of the last member) sizes the buffer in one go,
/// clamped to deflate's 1032:1 ceiling so a lying trailer cannot make us allocate gigabytes.
std::size_t initial_output_size(std::string_view compressed) {
    std::uint64_t isize = 0;
    if (compressed.size() >= 18)  // a gzip member is at least 18 bytes; ISIZE is little endian
        for (int i = 1; i <= 4; ++i) isize = (isize << 8) | static_cast<unsigned char>(compressed[compressed.size() - i]);
    const std::uint64_t ceiling = std::uint64_t(compressed.size()) * 1032 + (1 << 16);
    const std::uint64_t hint = std::max<std::uint64_t>(isize + 1, compressed.size() * 4ull);
    return std::size_t(std::min({hint, ceiling, kMaxSceneFileBytes}));
}

}  // namespace

bool ends_with_ignoring_case(std::string_view name, std::string_view suffix) {
    if (name.size() < suffix.size()) return false;
    return std::equal(suffix.begin(), suffix.end(), name.end() - suffix.size(), [](char a, char b) {
        return std::tolower(static_cast<unsigned char>(a)) == std::tolower(static_cast<unsigned char>(b));
    });
}

std::string gunzip(std::string_view compressed, const std::string& name) {
    if (compressed.size() < 2 || static_cast<unsigned char>(compressed[0]) != 0x1f ||
        static_cast<unsigned char>(compressed[1]) != 0x8b)
        throw InputError(name + ": not a gzip file (no gzip magic bytes)");

    z_stream zs{};
    if (inflateInit2(&zs, 16 + MAX_WBITS) != Z_OK) throw InputError(name + ": zlib could not start inflating");
    std::unique_ptr<z_stream, int (*)(z_stream*)> guard(&zs, inflateEnd);

    const auto* in = reinterpret_cast<const unsigned char*>(compressed.data());
    std::size_t in_left = compressed.size();
    std::string out;
    out.resize(initial_output_size(compressed));
    std::size_t produced = 0;

    for (;;) {
        if (produced == out.size()) {
            if (out.size() >= kMaxSceneFileBytes)
                throw InputError(name + ": decompresses to more than the " +
                                 std::to_string(kMaxSceneFileBytes >> 20) + " MiB limit");
            out.resize(std::min<std::size_t>(out.size() * 2, kMaxSceneFileBytes));
        }
        // zlib counts in uInt: feed at most 1 GiB per call.
        const std::size_t in_chunk = std::min<std::size_t>(in_left, std::size_t(1) << 30);
        const std::size_t out_chunk = std::min<std::size_t>(out.size() - produced, std::size_t(1) << 30);
        zs.next_in = const_cast<unsigned char*>(in);
        zs.avail_in = static_cast<uInt>(in_chunk);
        zs.next_out = reinterpret_cast<unsigned char*>(out.data() + produced);
        zs.avail_out = static_cast<uInt>(out_chunk);
        const int rc = inflate(&zs, Z_NO_FLUSH);
        const std::size_t consumed = in_chunk - zs.avail_in;
        in += consumed;
        in_left -= consumed;
        produced += out_chunk - zs.avail_out;

        if (rc == Z_STREAM_END) {
            // gzip allows concatenated members; zero padding after the last one is harmless.
            if (in_left == 0 || only_zero_bytes(in, in_left)) break;
            if (in_left < 2 || in[0] != 0x1f || in[1] != 0x8b)
                throw InputError(name + ": trailing garbage after the gzip stream");
            if (inflateReset(&zs) != Z_OK) throw InputError(name + ": zlib could not restart inflating");
            continue;
        }
        if (rc == Z_BUF_ERROR && in_left == 0 && zs.avail_out != 0)
            throw InputError(name + ": truncated gzip file");
        if (rc != Z_OK && rc != Z_BUF_ERROR)
            throw InputError(name + ": corrupt gzip data (" + (zs.msg ? zs.msg : "zlib error " + std::to_string(rc)) + ")");
    }
    out.resize(produced);
    return out;
}

std::string read_scene_file(const std::string& path) {
    std::string bytes = read_raw_file(path);
    if (ends_with_ignoring_case(path, ".gz")) return gunzip(bytes, path);
    return bytes;
}

}  // namespace lsb
