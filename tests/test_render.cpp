// lsbench render and its PNG writer: the file is a PNG any reader opens, with our pixels.
#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "harness/commands/commands.h"
#include "harness/png_writer.h"
#include "tests/support/temp_files.h"

namespace {

namespace fs = std::filesystem;

std::uint32_t be32(const std::vector<std::uint8_t>& b, std::size_t at) {
    return std::uint32_t(b[at]) << 24 | std::uint32_t(b[at + 1]) << 16 | std::uint32_t(b[at + 2]) << 8 | b[at + 3];
}

struct Chunk {
    std::string type;
    std::vector<std::uint8_t> data;
};

/// Splits a PNG into chunks, checking the signature and every CRC.
std::vector<Chunk> read_chunks(const std::vector<std::uint8_t>& png) {
    const std::vector<std::uint8_t> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    EXPECT_TRUE(png.size() >= 8 && std::equal(signature.begin(), signature.end(), png.begin()));
    std::vector<Chunk> chunks;
    std::size_t at = 8;
    while (at + 12 <= png.size()) {
        const std::uint32_t length = be32(png, at);
        Chunk c{std::string(png.begin() + std::ptrdiff_t(at + 4), png.begin() + std::ptrdiff_t(at + 8)),
                std::vector<std::uint8_t>(png.begin() + std::ptrdiff_t(at + 8),
                                          png.begin() + std::ptrdiff_t(at + 8 + length))};
        const uLong crc = crc32(crc32(0L, Z_NULL, 0), png.data() + at + 4, uInt(length + 4));
        EXPECT_EQ(be32(png, at + 8 + length), std::uint32_t(crc)) << "CRC of " << c.type;
        chunks.push_back(std::move(c));
        at += 12 + length;
    }
    EXPECT_EQ(at, png.size()) << "trailing bytes after the last chunk";
    return chunks;
}

std::vector<std::uint8_t> inflate_all(const std::vector<std::uint8_t>& packed, std::size_t expected) {
    std::vector<std::uint8_t> raw(expected + 16);
    uLongf size = uLongf(raw.size());
    EXPECT_EQ(uncompress(raw.data(), &size, packed.data(), uLong(packed.size())), Z_OK);
    raw.resize(size);
    return raw;
}

TEST(PngWriter, RoundTripsSignatureHeaderAndPixels) {
    const int w = 5, h = 3;
    std::vector<std::uint8_t> rgb(w * h * 3);
    for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = std::uint8_t(i * 37 + 11);
    const std::vector<Chunk> chunks = read_chunks(lsb::encode_png(w, h, rgb));
    ASSERT_EQ(chunks.size(), 3u);
    EXPECT_EQ(chunks[0].type, "IHDR");
    EXPECT_EQ(chunks[1].type, "IDAT");
    EXPECT_EQ(chunks[2].type, "IEND");
    EXPECT_TRUE(chunks[2].data.empty());
    const auto& ihdr = chunks[0].data;
    ASSERT_EQ(ihdr.size(), 13u);
    EXPECT_EQ(be32(ihdr, 0), std::uint32_t(w));
    EXPECT_EQ(be32(ihdr, 4), std::uint32_t(h));
    EXPECT_EQ(ihdr[8], 8);   // bit depth
    EXPECT_EQ(ihdr[9], 2);   // truecolour RGB
    EXPECT_EQ(ihdr[10], 0);  // deflate
    EXPECT_EQ(ihdr[11], 0);  // filter method
    EXPECT_EQ(ihdr[12], 0);  // no interlace

    // Every scanline is filter type 0 followed by the row's pixels, unchanged.
    const std::vector<std::uint8_t> raw = inflate_all(chunks[1].data, std::size_t(h) * (w * 3 + 1));
    ASSERT_EQ(raw.size(), std::size_t(h) * (w * 3 + 1));
    for (int y = 0; y < h; ++y) {
        EXPECT_EQ(raw[std::size_t(y) * (w * 3 + 1)], 0) << "filter byte of row " << y;
        for (int i = 0; i < w * 3; ++i)
            EXPECT_EQ(raw[std::size_t(y) * (w * 3 + 1) + 1 + i], rgb[std::size_t(y) * w * 3 + i]);
    }
}

TEST(PngWriter, RefusesPixelsThatDoNotMatchTheSize) {
    std::vector<std::uint8_t> rgb(10);
    EXPECT_THROW(lsb::encode_png(2, 2, rgb), std::invalid_argument);
    EXPECT_THROW(lsb::encode_png(0, 2, {}), std::invalid_argument);
}

class RenderCommand : public ::testing::Test {
protected:
    lsb::testing::TempDir dir_{"lsb_test_render"};
};

/// The image part of a written PNG: IHDR size, and the pixels (filter bytes dropped).
std::vector<std::uint8_t> pixels_of(const fs::path& p, int res) {
    const std::string file = lsb::testing::read_file(p);
    const std::vector<Chunk> chunks = read_chunks({file.begin(), file.end()});
    EXPECT_GE(chunks.size(), 3u);
    EXPECT_EQ(be32(chunks.at(0).data, 0), std::uint32_t(res));
    EXPECT_EQ(be32(chunks.at(0).data, 4), std::uint32_t(res));
    std::vector<std::uint8_t> packed;
    for (const Chunk& c : chunks)
        if (c.type == "IDAT") packed.insert(packed.end(), c.data.begin(), c.data.end());
    const std::vector<std::uint8_t> raw = inflate_all(packed, std::size_t(res) * (res * 3 + 1));
    std::vector<std::uint8_t> px;
    for (int y = 0; y < res; ++y)
        px.insert(px.end(), raw.begin() + std::ptrdiff_t(y * (res * 3 + 1) + 1),
                  raw.begin() + std::ptrdiff_t((y + 1) * (res * 3 + 1)));
    return px;
}

TEST_F(RenderCommand, ShadedImageShowsTheSceneNotAFlatColour) {
    lsb::RenderOptions o;
    o.scene = "sphereflake:1";
    o.out = (dir_ / "shaded.png").string();
    o.resolution = 48;
    ASSERT_EQ(lsb::run_render(o), 0);
    const std::vector<std::uint8_t> px = pixels_of(o.out, 48);
    ASSERT_EQ(px.size(), 48u * 48u * 3u);
    // The centre pixel sees the sphereflake, a corner sees the background: they differ.
    const std::size_t centre = (24 * 48 + 24) * 3, corner = 0;
    EXPECT_NE(std::vector<std::uint8_t>(px.begin() + centre, px.begin() + centre + 3),
              std::vector<std::uint8_t>(px.begin() + corner, px.begin() + corner + 3));
}

TEST_F(RenderCommand, HeatMapOfPrimitiveTestsIsWritten) {
    lsb::RenderOptions o;
    o.scene = "sphereflake:1";
    o.accel = "bruteforce";
    o.heatmap = "prims";
    o.out = (dir_ / "heat.png").string();
    o.resolution = 16;
    ASSERT_EQ(lsb::run_render(o), 0);
    EXPECT_EQ(pixels_of(o.out, 16).size(), 16u * 16u * 3u);
}

TEST_F(RenderCommand, RefusesACounterTheStructureDoesNotFill) {
    lsb::RenderOptions o;
    o.scene = "sphereflake:1";
    o.accel = "embree";
    o.heatmap = "nodes";
    o.out = (dir_ / "never.png").string();
    o.resolution = 8;
    EXPECT_THROW(lsb::run_render(o), lsb::InputError);
    EXPECT_FALSE(fs::exists(o.out));
    o.heatmap = "colours";
    EXPECT_THROW(lsb::run_render(o), lsb::InputError);
}

}  // namespace
