#pragma once
/// The cost model of a walk (HARNESS.md, "Cost model"): a ray's time is the sum over the parts
/// of its walk of (count per ray) x (unit cost), the counts from the counting pass and the unit
/// costs from `lsbench calibrate` on the machine. Nothing is fitted on the rows it explains.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/accel.h"

namespace lsb {

/// The priced parts, in file order.
enum class Part {
    ray, cell, incoherent_cell, walk, incoherent_walk, leaf, block, sphere_block, exact, sphere_exact, lookup,
    miss_32k, miss_512k, miss_16m
};
inline constexpr int kParts = 14;
/// Their names in the calibration file and explain's columns.
inline constexpr const char* kPartNames[kParts] = {
    "ray",          "cell",  "incoherent_cell", "walk",   "incoherent_walk", "leaf",      "block",
    "sphere_block", "exact", "sphere_exact",    "lookup", "miss_32k",        "miss_512k", "miss_16m"};
/// What each part is, for --help and the files.
inline constexpr const char* kPartMeanings[kParts] = {
    "a ray traced: set-up, root clip, answer",
    "a cell stepped (empty or not)",
    "a cell stepped, times 1 - the batch's coherence (what mispredicted branches add)",
    "an inner node's walk begun (clip, first cell)",
    "a walk begun, times 1 - the batch's coherence",
    "a non-empty leaf handed to the leaf loop",
    "an 8-slot block of triangles pre-tested with SIMD",
    "an 8-slot block of spheres pre-tested with SIMD",
    "a scalar exact test of a triangle",
    "a scalar exact test of a sphere",
    "a line-space lookup",
    "a line missed by a 32 KiB cache, held by 512 KiB",
    "a line missed by a 512 KiB cache, held by 16 MiB",
    "a line missed by a 16 MiB cache",
};

/// Counts per ray of each part.
using PartCounts = std::array<double, kParts>;

/// The parts of `rays` rays' counters (counters of a structure that fills `parts`) from a batch
/// of coherence `coherence` (rays/batch_file.h).
PartCounts part_counts(const TraceCounters& c, double rays, double coherence);
/// One row of a comparison CSV, by column name.
using CsvRecord = std::map<std::string, std::string>;
/// The parts of a comparison CSV row; empty when the row lacks a counter the model needs.
std::optional<PartCounts> part_counts(const CsvRecord& row);

/// Unit costs in ns, and where they were measured.
struct Calibration {
    PartCounts ns{};
    std::string git_sha, cpu, date;
    int threads = 1;
};

/// Predicted ns per ray, and its terms.
double predicted_ns(const Calibration& cal, const PartCounts& counts);
PartCounts predicted_terms(const Calibration& cal, const PartCounts& counts);

/// What-if factors (`lsbench explain --what-if`): "leaf=0.5,block=0.5" scales those parts' unit
/// costs, every part not named keeps factor 1. Throws InputError on an unknown part, a part named
/// twice, or a factor that is not a finite number >= 0.
PartCounts parse_what_if(const std::string& text);
/// The calibration with each part's unit cost times its factor.
Calibration scaled(const Calibration& cal, const PartCounts& factors);

/// Non-negative least squares on relative error: unit costs x >= 0 minimising
/// sum_i ((counts_i . x - ns_i) / ns_i)^2 (coordinate descent; the system is tiny).
PartCounts fit_unit_costs(const std::vector<PartCounts>& counts, const std::vector<double>& ns);

/// The calibration file: `# key=value` lines (git_sha, cpu, date, threads), then CSV
/// `part,ns,meaning`. Throws InputError on a file it cannot read or that lacks a part.
void write_calibration(const std::string& path, const Calibration& cal);
Calibration read_calibration(const std::string& path);

}  // namespace lsb
