#pragma once
/// The comparison CSV's columns as one table (HARNESS.md, "Comparison CSV"): each column's
/// name, the getter that writes a row's cell and its meaning. The CSV header, the row writer
/// and `lsbench columns` (the table HARNESS.md shows) all come from it.
#include <map>
#include <span>
#include <string>

#include "harness/results_csv.h"

namespace lsb {

struct ResultColumn {
    const char* name;
    std::string (*cell)(const ResultRow&);  ///< the row's field as written: CSV-quoted text, numbers to 6 digits
    const char* meaning;                    ///< one Markdown line, no '|'
    /// A number of the row's own measurement other than time: a user counter of the JSON.
    bool user_counter = false;
};

/// Every column, in the order written.
std::span<const ResultColumn> result_column_table();

/// The row's user counters (ResultColumn::user_counter) that it has, by column name: what
/// `sweep --json` adds to Google Benchmark's entries of the row.
std::map<std::string, double> result_user_counters(const ResultRow& row);

/// The Markdown table `| column | meaning | JSON |` of result_column_table(), as HARNESS.md holds it.
std::string result_columns_markdown();

}  // namespace lsb
