// Structure arguments: defaults, canonical form, and clear errors that list what is accepted.
#include <gtest/gtest.h>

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
