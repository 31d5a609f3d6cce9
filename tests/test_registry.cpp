// Structure arguments: defaults, canonical form, and clear errors that list what is accepted.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "harness/registry.h"

using namespace lsb;

namespace {
std::string error_of(const std::string& text) {
    try {
        parse_accel_spec(text);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(Registry, DefaultsAndCanonicalForm) {
    EXPECT_EQ(parse_accel_spec("embree").canonical(), "embree");
    // Embree's single-ray mode is its default and the name existing results carry.
    EXPECT_EQ(parse_accel_spec("embree:mode=single").canonical(), "embree");
    EXPECT_EQ(parse_accel_spec("embree:mode=packet8").canonical(), "embree:mode=packet8");
    // share is left out at its default (0: the paper's structure, every inner node).
    EXPECT_EQ(parse_accel_spec("linespace").canonical(), "linespace:N=8,d=3");
    EXPECT_EQ(parse_accel_spec("linespace:share=0").canonical(), "linespace:N=8,d=3");
    EXPECT_EQ(parse_accel_spec("linespace:d=4,N=7").canonical(), "linespace:N=7,d=4");
    EXPECT_EQ(parse_accel_spec("linespace:share=10,N=9").canonical(), "linespace:N=9,d=3,share=10");
    // The extensions of the paper's structure are named only away from their defaults.
    EXPECT_EQ(parse_accel_spec("linespace:mode=paper,leaf=128,M=0").canonical(), "linespace:N=8,d=3");
    EXPECT_EQ(parse_accel_spec("linespace:M=5,mode=table").canonical(), "linespace:N=8,d=3,mode=table,M=5");
    EXPECT_EQ(parse_accel_spec("ntree:leaf=4,N=9").canonical(), "ntree:N=9,d=3,leaf=4");
    EXPECT_EQ(parse_accel_spec("ntree:N=9,d=3").canonical(), "ntree:N=9,d=3");
    EXPECT_EQ(parse_accel_spec("grid:res=128").params.at("res"), 128);
    EXPECT_EQ(parse_accel_spec("octree:depth=9").canonical(), "octree:depth=9,leaf=8");
}

/// Values of a key other than its default: every name of a choice, else both ends of its range.
std::vector<std::string> other_values(const StructureKey& k) {
    const std::string values = k.accepted.substr(k.accepted.find('=') + 1);
    std::vector<std::string> out;
    const auto dots = values.find("..");
    if (dots != std::string::npos) out = {values.substr(0, dots), values.substr(dots + 2)};
    else
        for (std::size_t pos = 0; pos <= values.size();) {
            const auto bar = std::min(values.find('|', pos), values.size());
            out.push_back(values.substr(pos, bar - pos));
            pos = bar + 1;
        }
    std::erase(out, k.default_value);
    return out;
}

// Results name a structure by its spec(): it is the registry's canonical form for every key of
// every built-in structure, at its defaults and with each key alone away from its default.
TEST(Registry, EveryStructureIsNamedByItsCanonicalForm) {
    int named = 0;
    for (const StructureInfo& s : structure_infos()) {
        std::vector<std::string> texts = {s.name};
        for (const StructureKey& k : s.keys)
            for (const std::string& v : other_values(k)) texts.push_back(s.name + ":" + k.key + "=" + v);
        for (const std::string& text : texts) {
            const AccelSpec spec = parse_accel_spec(text);
            std::unique_ptr<Accel> accel;
            try {
                accel = make_accel(spec);
            } catch (const InputError&) {
                continue;  // a key that goes with another (M with mode=table, lookup with packet=8)
            }
            EXPECT_EQ(accel->spec(), spec.canonical()) << text;
            ++named;
        }
    }
    EXPECT_GE(named, 35);  // 39 today: the ones refused alone are few
}

// The keys the N-tree and the line space share keep their names and order (results' params).
TEST(Registry, TheTreesKeysKeepTheirNamesAndOrder) {
    const auto keys_of = [](const std::string& name) {
        std::string out;
        for (const StructureInfo& s : structure_infos())
            if (s.name == name)
                for (const StructureKey& k : s.keys) out += (out.empty() ? "" : ",") + k.key;
        return out;
    };
    EXPECT_EQ(keys_of("ntree"), "N,d,leaf,dense,expand,auto,packet");
    EXPECT_EQ(keys_of("linespace"), "N,d,leaf,dense,share,mode,M,count,approx,expand,auto,packet,lookup");
}

TEST(Registry, UnknownNameListsStructures) {
    const std::string e = error_of("kdtree");
    EXPECT_NE(e.find("unknown structure 'kdtree'"), std::string::npos);
    EXPECT_NE(e.find("linespace"), std::string::npos);
    EXPECT_NE(e.find("bruteforce"), std::string::npos);
}

TEST(Registry, UnknownKeyListsKeys) {
    const std::string e = error_of("ntree:M=3");
    EXPECT_NE(e.find("M=3"), std::string::npos);
    EXPECT_NE(e.find("N=2..16"), std::string::npos);
    EXPECT_NE(error_of("embree:x=1").find("mode=single|packet4|packet8|packet16|stream"), std::string::npos);
    EXPECT_NE(error_of("bruteforce:x=1").find("no keys"), std::string::npos);
}

TEST(Registry, OutOfRangeAndMalformedValues) {
    EXPECT_NE(error_of("ntree:N=1").find("out of range"), std::string::npos);
    EXPECT_NE(error_of("ntree:N=17").find("N=2..16"), std::string::npos);
    EXPECT_NE(error_of("grid:res=513").find("out of range"), std::string::npos);
    EXPECT_NE(error_of("octree:depth=13").find("out of range"), std::string::npos);
    EXPECT_NE(error_of("linespace:share=1001").find("share=0..1000"), std::string::npos);
    EXPECT_NE(error_of("linespace:share=-1").find("out of range"), std::string::npos);
    // A key with named values lists them.
    EXPECT_NE(error_of("linespace:mode=fast").find("mode=paper|table"), std::string::npos);
    EXPECT_NE(error_of("linespace:mode=1").find("mode=paper|table"), std::string::npos);
    EXPECT_NE(error_of("ntree:share=10").find("unknown or malformed key"), std::string::npos);  // plain tree: no share
    EXPECT_FALSE(error_of("grid:res=12x").empty());
    EXPECT_FALSE(error_of("grid:res=").empty());
    EXPECT_FALSE(error_of("grid:res").empty());
    EXPECT_FALSE(error_of("grid:").empty());
    EXPECT_FALSE(error_of("ntree:N=4,,d=2").empty());
}

TEST(Registry, KeysThatDoNotGoTogetherAreRefusedWhenMade) {
    auto made = [](const std::string& text) {
        try {
            make_accel(parse_accel_spec(text));
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(made("linespace:share=10,mode=table").find("goes with mode=paper"), std::string::npos);
    EXPECT_NE(made("linespace:M=4").find("goes with mode=table"), std::string::npos);
    EXPECT_NE(made("linespace:N=4,M=5,mode=table").find("above N=4"), std::string::npos);
    EXPECT_NE(made("linespace:M=1,mode=table").find("M=2..N"), std::string::npos);
    EXPECT_EQ(made("linespace:N=4,M=4,mode=table"), "");
}

namespace {
/// What register_structure refuses, as its message ("" when it registers).
std::string registered(const std::string& name, const std::vector<KeyDef>& keys) {
    try {
        register_structure(name, "a test structure", keys,
                           [](const std::map<std::string, int>&) -> std::unique_ptr<Accel> { return nullptr; });
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(Registry, AStructureFromOutsideIsParsedListedAndMadeLikeTheOwnOnes) {
    int made_with = -1;
    register_structure("outside", "a structure from outside lsbench", {{"k", 1, 8, 2, "a key"}, {"N", 0, 3, 0, "n"}},
                       [&](const std::map<std::string, int>& p) -> std::unique_ptr<Accel> {
                           made_with = p.at("k");
                           return nullptr;
                       });
    EXPECT_EQ(parse_accel_spec("outside").canonical(), "outside:k=2,N=0");
    EXPECT_EQ(parse_accel_spec("outside:N=3,k=5").canonical(), "outside:k=5,N=3");
    make_accel(parse_accel_spec("outside:k=7"));
    EXPECT_EQ(made_with, 7);
    EXPECT_NE(error_of("outside:k=9").find("k=1..8"), std::string::npos);
    EXPECT_NE(error_of("outside:j=1").find("accepted: k=1..8, N=0..3"), std::string::npos);
    EXPECT_NE(accel_help().find("outside     a structure from outside lsbench (k=1..8, N=0..3)"), std::string::npos);
    EXPECT_NE(error_of("nosuch").find("outside"), std::string::npos);
}

TEST(Registry, AStructureFromOutsideNeedsAFreeNameAndSoundKeys) {
    EXPECT_NE(registered("ntree", {}).find("'ntree' is taken"), std::string::npos);
    EXPECT_NE(registered("Bvh", {}).find("bad name"), std::string::npos);
    EXPECT_NE(registered("bvh:2", {}).find("bad name"), std::string::npos);
    EXPECT_NE(registered("", {}).find("bad name"), std::string::npos);
    EXPECT_NE(registered("a1", {{"k=1", 0, 1, 0, ""}}).find("bad key"), std::string::npos);
    EXPECT_NE(registered("a2", {{"k", 1, 4, 5, ""}}).find("outside its range"), std::string::npos);
    EXPECT_NE(registered("a3", {{"k", 0, 1, 0, ""}, {"k", 0, 1, 0, ""}}).find("'k' twice"), std::string::npos);
    EXPECT_EQ(registered("a4", {{"k", 0, 1, 0, ""}}), "");
    EXPECT_NE(registered("a4", {}).find("taken"), std::string::npos);
    EXPECT_NE(parse_accel_spec("a4:k=1").canonical().find("a4:k=1"), std::string::npos);
}
