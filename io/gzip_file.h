#pragma once
/// Whole-file reads for the scene loaders: a `.gz` file is gunzipped with zlib on the way in.
#include <cstdint>
#include <string>
#include <string_view>

namespace lsb {

/// No scene file, compressed or not, may exceed this: far above the largest bundled scene
/// (34 MB raw), and it stops a gzip bomb or a bogus path (a device) from eating the memory.
inline constexpr std::uint64_t kMaxSceneFileBytes = std::uint64_t(4) << 30;

/// The content of `path`, decompressed when the name ends in `.gz`. Throws InputError
/// (naming the file) when it is missing, unreadable, too large or not valid gzip.
std::string read_scene_file(const std::string& path);

/// Decompresses a gzip stream (one or more members); `name` is for error messages.
std::string gunzip(std::string_view compressed, const std::string& name);

/// Whether the file name ends with `suffix`, ignoring ASCII case.
bool ends_with_ignoring_case(std::string_view name, std::string_view suffix);

}  // namespace lsb
