#pragma once
/// Filling result rows (results_csv.h) from a built structure, a batch and its measurements,
/// and the readable table of them that 'lsbench bench' prints.
#include <cstddef>
#include <cstdio>
#include <optional>
#include <vector>

#include "harness/batch_set.h"
#include "harness/built_accel.h"
#include "harness/results_csv.h"
#include "harness/trace_timer.h"

namespace lsb {

/// A row's accel_settings: the structure's settings, then the floating-point state every trace
/// runs in (core/fp_state.h, "fp=ftz+daz").
std::string row_settings(const Accel& accel);

/// The row fields every command fills alike for a structure and a batch (no measurement).
ResultRow batch_row(const Scene& scene, const BuiltAccel& built, const LoadedBatch& batch, int threads,
                    const RunContext& context);
/// Counters per traceable ray, only those the structure fills; the others stay empty.
void set_counters(ResultRow& row, const CounterSupport& support, const TraceCounters& counters, std::size_t traced);
void set_throughput(ResultRow& row, const std::optional<Throughput>& throughput);

/// The readable table of 'lsbench bench': one line per row.
void print_bench_table(std::FILE* out, const std::vector<ResultRow>& rows);

}  // namespace lsb
