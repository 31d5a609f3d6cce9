#pragma once
/// The batches of a ray folder that a command works on.
#include <string>
#include <vector>

#include "rays/batch_file.h"

namespace lsb {

/// The kinds named in `names` (all must exist in `dir`), or every batch present in `dir`
/// in workload order when `names` is empty. Throws InputError for an unknown name, a
/// missing folder or file, or a folder without batches.
std::vector<BatchKind> select_batches(const std::string& dir, const std::vector<std::string>& names);
/// Checks every selected batch's header against the scene before any long work starts.
void check_batch_headers(const std::string& dir, const std::vector<BatchKind>& kinds, std::uint64_t scene_hash);

}  // namespace lsb
