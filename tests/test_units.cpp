// core/units.h: sizes for people in binary units with three significant digits, exact bytes
// below a KiB.
#include <gtest/gtest.h>

#include "core/units.h"

namespace lsb {
namespace {

TEST(FormatBytes, BinaryUnitsWithThreeSignificantDigits) {
    EXPECT_EQ(format_bytes(0), "0 bytes");
    EXPECT_EQ(format_bytes(1023), "1023 bytes");
    EXPECT_EQ(format_bytes(1024), "1.00 KiB");
    EXPECT_EQ(format_bytes(1536), "1.50 KiB");
    EXPECT_EQ(format_bytes(20 * 1024 + 512), "20.5 KiB");
    EXPECT_EQ(format_bytes(300 * 1024), "300 KiB");
    EXPECT_EQ(format_bytes(1024 * 1024), "1.00 MiB");
    EXPECT_EQ(format_bytes(3ull << 30), "3.00 GiB");
    EXPECT_EQ(format_bytes(5ull << 40), "5.00 TiB");
    EXPECT_EQ(format_bytes(2048ull << 40), "2048 TiB") << "no unit past TiB";
}

}  // namespace
}  // namespace lsb
