// io/ply_cursors.h: the two ways through a PLY body. Binary: every type in either byte order,
// and a short read is the end of the data. ASCII: records are lines (blank lines skipped and
// counted), a value past its type's range or a word that is no number is a bad number, and
// the position names the line.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "io/ply_cursors.h"

namespace lsb::ply {
namespace {

template <class T>
std::string bytes_of(T v, bool big_endian) {
    std::string out(sizeof(T), '\0');
    std::memcpy(out.data(), &v, sizeof(T));
    if (big_endian != (std::endian::native == std::endian::big)) std::reverse(out.begin(), out.end());
    return out;
}

TEST(PlyCursors, BinaryReadsEveryTypeInEitherByteOrder) {
    for (bool big : {false, true}) {
        const std::string body = bytes_of<std::int8_t>(-5, big) + bytes_of<std::uint16_t>(65000, big) +
                                 bytes_of<std::int32_t>(-70000, big) + bytes_of<float>(1.5f, big) +
                                 bytes_of<double>(-0.125, big) + bytes_of<std::uint32_t>(4000000000u, big);
        BinaryCursor c(body, big);
        double v = 0;
        const struct {
            PlyType type;
            double want;
        } reads[] = {{PlyType::int8, -5},     {PlyType::uint16, 65000},  {PlyType::int32, -70000},
                     {PlyType::float32, 1.5}, {PlyType::float64, -0.125}, {PlyType::uint32, 4000000000.0}};
        for (const auto& r : reads) {
            ASSERT_EQ(c.read(r.type, v), ReadStatus::ok) << "big " << big;
            EXPECT_EQ(v, r.want) << "big " << big;
        }
        EXPECT_TRUE(c.at_end());
        EXPECT_EQ(c.read(PlyType::uint8, v), ReadStatus::end_of_data);
    }
    BinaryCursor short_body(std::string(3, '\0'), false);
    double v = 0;
    EXPECT_EQ(short_body.read(PlyType::int32, v), ReadStatus::end_of_data) << "3 bytes are no int";
    EXPECT_EQ(short_body.remaining(), 3u);
    EXPECT_EQ(short_body.position(), "byte 0 of the body");
}

TEST(PlyCursors, AsciiReadsRecordsLineByLine) {
    AsciiCursor c("1 +2.5  -3\n\n\n  4e1\t5\n", 10);
    double v = 0;
    ASSERT_TRUE(c.begin_record());
    EXPECT_EQ(c.position(), "line 10");
    ASSERT_EQ(c.read(PlyType::int32, v), ReadStatus::ok);
    EXPECT_EQ(v, 1.0);
    ASSERT_EQ(c.read(PlyType::float32, v), ReadStatus::ok);
    EXPECT_EQ(v, 2.5) << "a leading '+' is a number";
    ASSERT_EQ(c.read(PlyType::int16, v), ReadStatus::ok);
    EXPECT_EQ(v, -3.0);
    EXPECT_EQ(c.read(PlyType::int16, v), ReadStatus::end_of_record);
    EXPECT_TRUE(c.end_record());
    ASSERT_TRUE(c.begin_record());
    EXPECT_EQ(c.position(), "line 13") << "the blank lines are counted";
    ASSERT_EQ(c.read(PlyType::float64, v), ReadStatus::ok);
    EXPECT_EQ(v, 40.0);
    EXPECT_FALSE(c.end_record()) << "a value is left on the line";
    ASSERT_EQ(c.read(PlyType::uint8, v), ReadStatus::ok);
    EXPECT_TRUE(c.end_record());
    EXPECT_TRUE(c.at_end());
    EXPECT_FALSE(c.begin_record());
}

TEST(PlyCursors, AsciiRefusesWordsThatAreNoNumberOfTheirType) {
    const struct {
        const char* body;
        PlyType type;
    } bad[] = {{"256", PlyType::uint8}, {"-1", PlyType::uint8},  {"-129", PlyType::int8}, {"70000", PlyType::int16},
               {"1.5", PlyType::int32}, {"x1", PlyType::float32}, {"1e", PlyType::float64}, {"3000000000", PlyType::int32}};
    for (const auto& b : bad) {
        AsciiCursor c(b.body, 1);
        double v = 0;
        ASSERT_TRUE(c.begin_record());
        EXPECT_EQ(c.read(b.type, v), ReadStatus::bad_number) << b.body;
        EXPECT_EQ(c.last_word(), b.body);
    }
    AsciiCursor ok("255 -128 4294967295", 1);
    double v = 0;
    ASSERT_TRUE(ok.begin_record());
    EXPECT_EQ(ok.read(PlyType::uint8, v), ReadStatus::ok);
    EXPECT_EQ(ok.read(PlyType::int8, v), ReadStatus::ok);
    EXPECT_EQ(ok.read(PlyType::uint32, v), ReadStatus::ok);
    EXPECT_EQ(v, 4294967295.0);
}

}  // namespace
}  // namespace lsb::ply
