#pragma once
// Reads a comparison CSV back as rows keyed by column name, for the tests of the commands
// that write one (bench, sweep, update).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "harness/results_csv.h"

namespace lsb::testing {

using CsvRow = std::map<std::string, std::string>;

/// Rows of a CSV by column name; the header must be `header` (default: the results CSV's).
inline std::vector<CsvRow> read_rows(const std::filesystem::path& path, const std::string& header = lsb::csv_header()) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, header);
    const std::vector<std::string> columns = lsb::split_csv_line(line);
    std::vector<CsvRow> rows;
    while (std::getline(in, line)) {
        const std::vector<std::string> f = lsb::split_csv_line(line);
        EXPECT_EQ(f.size(), columns.size()) << line;
        CsvRow row;
        for (std::size_t i = 0; i < columns.size() && i < f.size(); ++i) row[columns[i]] = f[i];
        rows.push_back(row);
    }
    return rows;
}

}  // namespace lsb::testing
