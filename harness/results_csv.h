#pragma once
/// The CSVs lsbench writes (HARNESS.md): the comparison CSV, one row per scene x structure x
/// parameters x batch, and the update CSV of 'lsbench update'. Rows are appended and flushed
/// one by one, so an interrupted run loses no finished row.
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace lsb {

/// Where and when a row was measured.
struct RunContext {
    std::string git_sha, cpu, date;  ///< date: UTC, "YYYY-MM-DDTHH:MM:SSZ"
    static RunContext current();  ///< git commit of the source tree, CPU model, UTC now
    /// The same commit and CPU, dated now: each row carries the time it was measured.
    RunContext now() const;
};

struct ResultRow {
    std::string scene;
    std::uint64_t prims = 0;
    std::string structure, params, batch;
    std::uint64_t rays = 0;
    int threads = 0;
    std::optional<double> build_s, memory_bytes, mrays_per_s;
    std::optional<double> node_visits_per_ray, prim_tests_per_ray, ls_lookups_per_ray, ls_skips_per_ray;
    std::optional<std::uint64_t> mismatches, ties;
    RunContext context;
    // Columns beyond the contract's minimum:
    int view = 0;
    std::optional<double> mrays_per_s_stddev, peak_rss_bytes;
    std::optional<int> repetitions;
    std::uint64_t untraceable = 0;
    std::string status = "ok";  ///< ok, mismatch, failed
    std::optional<double> mrays_per_s_median, mrays_per_s_min, mrays_per_s_max;  ///< over the repetitions
    std::optional<double> coherence;  ///< of the batch's rays (rays/batch_file.h)
    std::string shape;                ///< Accel::shape(): "inner nodes=214;leaves=25816;..."
    std::string accel_settings;       ///< how the structure was built beyond params (Accel::settings)
    std::string order = "recorded";   ///< the ray order traced: recorded or sorted (ray_order.h)
    std::optional<std::uint64_t> false_occlusions, false_visibilities;  ///< an approximate structure's error
    std::vector<double> round_mrays_per_s;  ///< the rate of each repetition, in the order they ran
    /// Rows with the same timing_group were timed in the same interleaved rounds (paired
    /// ratios pair them round by round); empty when not interleaved.
    std::string timing_group;
    std::optional<double> ci_halfwidth;  ///< Throughput::ci_halfwidth
    /// The walk's parts per ray (TraceCounters; empty where the structure does not count them).
    std::optional<double> empty_cells_per_ray, leaf_visits_per_ray, blocks_per_ray, lanes_kept_per_ray,
        exact_tests_per_ray, sphere_blocks_per_ray, sphere_exact_tests_per_ray, cache_lines_per_ray, misses_32k_per_ray, misses_512k_per_ray, misses_16m_per_ray, skippable_cells_per_ray,
        skippable_walks_per_ray, tail_cells_per_ray;
    std::vector<double> node_entries_per_ray;  ///< by depth, root first, up to the deepest entered
    std::string cache = "warm";  ///< the cache state timed and counted: warm or cold (cache_state.h)
    std::optional<double> jumps_per_ray;  ///< cell expansion's jumps (expand=1 only)
    /// packet=8 only: the share of the traced rays walked in packets, and of the node entries
    /// where 2+ rays of a packet asked a line space, the share where they all asked one shaft.
    std::optional<double> packet_ray_share, shared_shaft_share, tile_skip_share;
};

/// Column names, in order (the column table, result_columns.h).
const std::vector<std::string>& result_columns();
std::string csv_header();
std::string csv_line(const ResultRow& row);
/// Splits one CSV line (RFC 4180 quoting) into fields.
std::vector<std::string> split_csv_line(const std::string& line);

/// One field, RFC 4180 quoted when it needs to be.
std::string csv_quote(const std::string& s);

/// Appends lines to a CSV file with the given header: writes the header when the file is new
/// or empty and refuses (InputError) a file whose header differs. Every line is flushed and
/// synced before append() returns, so an interrupted run loses no finished row.
class CsvAppender {
public:
    CsvAppender(const std::string& path, const std::string& header);
    ~CsvAppender();
    CsvAppender(const CsvAppender&) = delete;
    CsvAppender& operator=(const CsvAppender&) = delete;
    /// Fields already quoted (csv_quote), joined by commas.
    void append(const std::vector<std::string>& fields);

private:
    std::FILE* file_ = nullptr;
    std::string path_;
};

/// One row of the update CSV (HARNESS.md, "Update CSV"): a step of one structure (batch empty:
/// every batch verified), or after the last step the throughput of one batch (timings empty).
struct UpdateRow {
    std::string scene;
    std::uint64_t prims = 0;
    std::string structure, params, accel_settings;
    int threads = 0;
    int step = 0;
    double move_fraction = 0;
    std::string motion = "band";  ///< harness/scene_motion.h
    std::uint64_t moved_prims = 0;
    std::string batch;
    std::uint64_t rays = 0;
    std::optional<double> remove_s, insert_s;  ///< the update_s column is their sum
    std::optional<double> rebuild_s, embree_rebuild_s;
    std::optional<std::uint64_t> mismatches, ties, rebuild_differences;
    std::optional<double> memory_bytes, rebuilt_memory_bytes, mrays_per_s, rebuilt_mrays_per_s;
    std::string status = "ok";  ///< ok, mismatch
    RunContext context;
};

/// The columns of the update CSV, in order, its header line and a row's line.
const std::vector<std::string>& update_columns();
std::string update_csv_header();
std::string csv_line(const UpdateRow& row);

/// Appends rows of one CSV to a file (see CsvAppender), each as its csv_line().
template <class Row>
class CsvWriter {
public:
    CsvWriter(const std::string& path, const std::string& header) : file_(path, header) {}
    void write(const Row& row) { file_.append({csv_line(row)}); }

private:
    CsvAppender file_;
};

/// The results CSV and the update CSV; both throw InputError if unwritable.
struct ResultsCsvWriter : CsvWriter<ResultRow> {
    explicit ResultsCsvWriter(const std::string& path) : CsvWriter(path, csv_header()) {}
};
struct UpdateCsvWriter : CsvWriter<UpdateRow> {
    explicit UpdateCsvWriter(const std::string& path) : CsvWriter(path, update_csv_header()) {}
};

}  // namespace lsb
