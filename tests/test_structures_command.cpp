// lsbench structures --json (harness/commands/structures_command.cpp, run_structures in
// harness/commands/commands.h): every structure of the registry with every key, its accepted
// values, its default and whether the canonical name writes it at its default, as the registry
// itself says (scripts/lsb/registry.py reads it).
#include <gtest/gtest.h>

#include <string>

#include "harness/registry.h"
#include "tests/support/lsbench_process.h"

using namespace lsb::testing;

namespace {

/// Whether the canonical name of `structure` at its defaults writes `key=`.
bool canonical_names(const std::string& structure, const std::string& key) {
    const std::string name = lsb::parse_accel_spec(structure).canonical();
    const auto colon = name.find(':');
    if (colon == std::string::npos) return false;
    const std::string keys = std::string(",").append(name, colon + 1), item = std::string(",").append(key).append("=");
    return keys.find(item) != std::string::npos;
}

TEST(StructuresCommand, JsonListsEveryKeyWithItsDefaultAndCanonicalNaming) {
    const CliResult r = lsbench("structures --json");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out.rfind("{\"structures\": [", 0), 0u) << r.out;
    int keys = 0;
    for (const auto& s : lsb::structure_infos()) {
        EXPECT_NE(r.out.find("{\"name\": \"" + s.name + "\""), std::string::npos) << s.name;
        for (const auto& k : s.keys) {
            const std::string entry = "{\"key\": \"" + k.key + "\", \"accepted\": \"" + k.accepted + "\", \"default\": \"" +
                                      k.default_value + "\", \"canonical\": " +
                                      (canonical_names(s.name, k.key) ? "true" : "false");
            EXPECT_NE(r.out.find(entry), std::string::npos) << s.name << ": " << entry;
            ++keys;
        }
    }
    EXPECT_GT(keys, 20);
}

TEST(StructuresCommand, ExtensionKeysAreLeftOutOfTheNameAndThePapersAreNot) {
    const CliResult r = lsbench("structures --json");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("{\"key\": \"N\", \"accepted\": \"N=2..16\", \"default\": \"8\", \"canonical\": true"),
              std::string::npos);
    EXPECT_NE(r.out.find("{\"key\": \"share\", \"accepted\": \"share=0..1000\", \"default\": \"0\", \"canonical\": false"),
              std::string::npos);
    EXPECT_NE(r.out.find("\"default\": \"paper\", \"canonical\": false"), std::string::npos);
}

TEST(StructuresCommand, TextListsEveryStructure) {
    const CliResult r = lsbench("structures");
    ASSERT_EQ(r.status, 0) << r.err;
    for (const auto& s : lsb::structure_infos()) EXPECT_NE(r.out.find(s.name + ": " + s.help), std::string::npos) << s.name;
    EXPECT_NE(r.out.find("default 128 (left out of the name at its default)"), std::string::npos) << r.out;
}

}  // namespace
