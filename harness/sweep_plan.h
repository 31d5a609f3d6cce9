#pragma once
/// Sweep plans (harness/plans/*.csv): what to run, as data. A CSV with a header; '#' lines
/// are comments. Columns: scene, accel, batches, res, bounces, view (required), lights,
/// memory_budget, threads, cache, order (optional). One row is one structure on one recorded view of a
/// scene.
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "harness/cache_state.h"
#include "harness/ray_order.h"
#include "harness/registry.h"
#include "rays/batch_file.h"
#include "rays/recorder.h"

namespace lsb {

struct PlanRow {
    int line = 0;                           ///< in the plan file, for messages
    std::string scene;                      ///< a scene argument (HARNESS.md, "Scenes")
    AccelSpec accel;
    std::vector<BatchKind> batches;         ///< "all": primary, bounce1..bounces, shadow
    int resolution = 0, bounces = 0, view = 0, lights = 3;
    std::uint64_t memory_budget_bytes = 0;  ///< 0: the sweep's budget
    int threads = 0;                        ///< build and trace threads; 0: the sweep's --threads
    CacheState cache = CacheState::warm;    ///< timed and counted warm or cold (cache_state.h)
    std::optional<RayOrder> order;          ///< the ray order traced (ray_order.h); unset: the sweep's --order
};

/// Parses a plan; throws InputError "<name> line N: ..." on an unknown or missing column,
/// a wrong field count, a bad structure, batch or number.
std::vector<PlanRow> parse_plan(std::istream& in, const std::string& name);
std::vector<PlanRow> read_plan(const std::string& path);

/// Folder (below DIR/rays) of the batches a row replays: <scene>-r<res>-b<bounces>-v<view>,
/// plus -l<lights> when not 3 and -d<diffuse bounces> when it needs the incoherent batches.
/// A path scene is named by its file stem and a hash of the path, any other scene by its
/// argument with each character but letters, digits, - and _ as _ (sparse:0.25: sparse_0_25).
std::string ray_folder_name(const PlanRow& row);

/// What to record for a row: the paper's workload, or all of it with as many diffuse bounces
/// as its batches need (at least 1) when it asks for diffuse, ao or random batches.
RecordConfig plan_record_config(const PlanRow& row);
/// The batches a recording of `config` writes, in workload order.
std::vector<BatchKind> recorded_kinds(const RecordConfig& config);

}  // namespace lsb
