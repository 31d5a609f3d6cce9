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
    // share is left out at its default (0: the paper's structure, every inner node).
    EXPECT_EQ(parse_accel_spec("linespace").canonical(), "linespace:N=8,d=3");
    EXPECT_EQ(parse_accel_spec("linespace:share=0").canonical(), "linespace:N=8,d=3");
    EXPECT_EQ(parse_accel_spec("linespace:d=4,N=7").canonical(), "linespace:N=7,d=4");
    EXPECT_EQ(parse_accel_spec("linespace:share=10,N=9").canonical(), "linespace:N=9,d=3,share=10");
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
    EXPECT_NE(error_of("embree:x=1").find("no keys"), std::string::npos);
}

TEST(Registry, OutOfRangeAndMalformedValues) {
    EXPECT_NE(error_of("ntree:N=1").find("out of range"), std::string::npos);
    EXPECT_NE(error_of("ntree:N=17").find("N=2..16"), std::string::npos);
    EXPECT_NE(error_of("grid:res=513").find("out of range"), std::string::npos);
    EXPECT_NE(error_of("octree:depth=13").find("out of range"), std::string::npos);
    EXPECT_NE(error_of("linespace:share=1001").find("share=0..1000"), std::string::npos);
    EXPECT_NE(error_of("linespace:share=-1").find("out of range"), std::string::npos);
    EXPECT_NE(error_of("ntree:share=10").find("unknown or malformed key"), std::string::npos);  // plain tree: no share
    EXPECT_FALSE(error_of("grid:res=12x").empty());
    EXPECT_FALSE(error_of("grid:res=").empty());
    EXPECT_FALSE(error_of("grid:res").empty());
    EXPECT_FALSE(error_of("grid:").empty());
    EXPECT_FALSE(error_of("ntree:N=4,,d=2").empty());
}
