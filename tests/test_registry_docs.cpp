// The registry is the one home of the structures' keys: docs/tour.md's structure table and HARNESS.md's
// key table must name exactly its structures and keys, with its values and defaults.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "harness/registry.h"

using namespace lsb;

namespace {

std::string read_doc(const std::string& name) {
    std::ifstream in(std::string(LSB_SOURCE_DIR) + "/" + name);
    EXPECT_TRUE(in) << name;
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// The text from heading `heading` to the next heading of the same level.
std::string section(const std::string& doc, const std::string& heading) {
    const auto begin = doc.find(heading + "\n");
    if (begin == std::string::npos) return {};
    const auto end = doc.find("\n## ", begin + heading.size());
    return doc.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

/// The cells of a Markdown table row (`\|` stays in its cell as `\|`), trimmed.
std::vector<std::string> cells_of(std::string line) {
    const auto first = line.find('|');
    std::vector<std::string> out;
    std::string cell;
    for (std::size_t i = first + 1; i < line.size(); ++i) {
        if (line[i] == '|' && line[i - 1] != '\\') {
            const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
            out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
            cell.clear();
        } else {
            cell += line[i];
        }
    }
    return out;
}

/// The rows of the first table in `text` whose first cell names a structure in backticks.
std::vector<std::vector<std::string>> structure_rows(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        const auto b = line.find_first_not_of(' ');
        if (b == std::string::npos || line.compare(b, 3, "| `") != 0) continue;
        rows.push_back(cells_of(line));
    }
    return rows;
}

/// The words in backticks of a cell: "`ntree`, `linespace`" -> {ntree, linespace}.
std::vector<std::string> quoted(const std::string& cell) {
    std::vector<std::string> out;
    static const std::regex word("`([^`]*)`");
    for (auto it = std::sregex_iterator(cell.begin(), cell.end(), word); it != std::sregex_iterator(); ++it)
        out.push_back((*it)[1]);
    return out;
}

/// `text` in backticks, with `|` escaped as a Markdown table cell holds it.
std::string cell_code(const std::string& text) {
    std::string out(1, '`');
    for (char c : text) {
        if (c == '|') out += '\\';
        out += c;
    }
    out += '`';
    return out;
}

}  // namespace

TEST(RegistryDocs, HarnessKeyTableIsTheRegistrys) {
    const auto rows = structure_rows(section(read_doc("HARNESS.md"), "## Structures"));
    ASSERT_FALSE(rows.empty()) << "HARNESS.md, \"Structures\": no key table";
    std::map<std::pair<std::string, std::string>, std::vector<std::string>> documented;
    std::set<std::string> documented_without_keys;
    for (const auto& row : rows) {
        ASSERT_EQ(row.size(), 5u) << "HARNESS.md key table: structure | key | values | default | meaning";
        for (const auto& name : quoted(row[0])) {
            if (row[1].empty()) {
                documented_without_keys.insert(name);
            } else {
                documented[{name, quoted(row[1]).at(0)}] = row;
            }
        }
    }
    std::size_t keys = 0;
    for (const auto& s : structure_infos()) {
        if (s.keys.empty()) {
            EXPECT_TRUE(documented_without_keys.count(s.name)) << s.name << ": no row";
        }
        for (const auto& k : s.keys) {
            ++keys;
            const auto it = documented.find({s.name, k.key});
            ASSERT_NE(it, documented.end()) << s.name << ":" << k.key << " is not in HARNESS.md's key table";
            EXPECT_EQ(it->second[2], cell_code(k.accepted.substr(k.key.size() + 1))) << s.name << ":" << k.key << " values";
            EXPECT_EQ(it->second[3], cell_code(k.default_value)) << s.name << ":" << k.key << " default";
        }
    }
    EXPECT_EQ(documented.size(), keys) << "HARNESS.md names a key the registry does not have";
}

TEST(RegistryDocs, TourTableNamesEveryStructureAndKey) {
    const std::string readme = read_doc("docs/tour.md");
    const auto at = readme.find("- **Structures**");
    ASSERT_NE(at, std::string::npos) << "docs/tour.md: no Structures item";
    const auto rows = structure_rows(readme.substr(at, readme.find("\n- **", at + 1) - at));
    std::map<std::string, std::vector<std::string>> keys_of;
    for (const auto& row : rows) {
        ASSERT_EQ(row.size(), 4u) << "docs/tour.md's structure table: structure | what | keys | see";
        keys_of[quoted(row[0]).at(0)] = quoted(row[2]);
    }
    const auto infos = structure_infos();
    EXPECT_EQ(keys_of.size(), infos.size()) << "docs/tour.md's structure table and the registry differ in structures";
    for (const auto& s : infos) {
        ASSERT_TRUE(keys_of.count(s.name)) << s.name << " is not in docs/tour.md's structure table";
        std::vector<std::string> expected;
        for (const auto& k : s.keys) expected.push_back(k.key);
        EXPECT_EQ(keys_of[s.name], expected) << s.name << ": docs/tour.md's keys, in the registry's order";
    }
}

TEST(RegistryDocs, HelpListsEveryKey) {
    const std::string help = accel_help();
    for (const auto& s : structure_infos()) {
        EXPECT_NE(help.find("  " + s.name + " "), std::string::npos) << s.name;
        for (const auto& k : s.keys) EXPECT_NE(help.find(k.accepted), std::string::npos) << s.name << ":" << k.key;
    }
}
