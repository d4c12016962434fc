// Images through OpenImageIO: float EXR and 8/16-bit PNG round trips, atomic writes, and
// errors that name the file and leave nothing behind.

#include "meshcolors/io/image.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "test_data.hpp"

namespace meshcolors::io {
namespace {

namespace fs = std::filesystem;

/// A small image whose every sample differs, with values outside [0, 1] when `hdr`.
Image test_image(uint32_t width, uint32_t height, uint32_t channels, bool hdr) {
    Image image;
    image.width = width;
    image.height = height;
    image.channels = channels;
    image.pixels.resize(size_t(width) * height * channels);
    for (uint32_t y = 0; y < height; ++y) {
        for (uint32_t x = 0; x < width; ++x) {
            for (uint32_t c = 0; c < channels; ++c) {
                const float t = float(x * 7 + y * 13 + c * 3) / float(width * 7 + height * 13 + 9);
                image.at(x, y, c) = hdr ? (t - 0.25f) * 9.5f + 1e-3f * float(c) : t;
            }
        }
    }
    return image;
}

size_t files_in(const std::string& dir) {
    size_t n = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        (void)entry;
        ++n;
    }
    return n;
}

void expect_close(const Image& a, const Image& b, float tolerance) {
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    ASSERT_EQ(a.channels, b.channels);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    float worst = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i)
        worst = std::max(worst, std::fabs(a.pixels[i] - b.pixels[i]));
    EXPECT_LE(worst, tolerance);
}

TEST(Image, FloatExrRoundTripsExactly) {
    const std::string dir = testing::scratch_dir("Image.Exr");
    const Image image = test_image(7, 5, 3, true);
    write_image(dir + "/hdr.exr", image, PixelFormat::f32);
    const Image back = read_image(dir + "/hdr.exr");
    EXPECT_EQ(back.width, 7u);
    EXPECT_EQ(back.height, 5u);
    EXPECT_EQ(back.channels, 3u);
    EXPECT_EQ(back.pixels, image.pixels);  // float EXR is lossless
    EXPECT_EQ(files_in(dir), 1u);
}

TEST(Image, HalfExrRoundTripsToHalfPrecision) {
    const std::string dir = testing::scratch_dir("Image.HalfExr");
    const Image image = test_image(6, 4, 1, true);
    write_image(dir + "/half.exr", image, PixelFormat::f16);
    const Image back = read_image(dir + "/half.exr");
    expect_close(image, back, 4e-3f);  // |values| < 8: half has 11 bits of mantissa
    EXPECT_NE(back.pixels, image.pixels);
}

TEST(Image, EightBitPngRoundTripsToTheNearestLevel) {
    const std::string dir = testing::scratch_dir("Image.Png8");
    const Image image = test_image(9, 6, 4, false);
    write_image(dir + "/ldr.png", image);  // u8 by default
    const Image back = read_image(dir + "/ldr.png");
    expect_close(image, back, 0.5f / 255.0f + 1e-6f);
    for (const float v : back.pixels) EXPECT_FLOAT_EQ(v * 255.0f, std::round(v * 255.0f));
    EXPECT_FLOAT_EQ(back.at(8, 5, 3), std::round(image.at(8, 5, 3) * 255.0f) / 255.0f);
}

// encode_image: the bytes write_image would write, in memory (for the .glb of the exchange
// layer): the same file, read back to the same pixels; errors as write_image's.
TEST(Image, EncodedPngIsTheFileWriteImageWrites) {
    const std::string dir = testing::scratch_dir("Image.EncodePng");
    const Image image = test_image(9, 6, 3, false);
    const std::vector<uint8_t> bytes = encode_image(".png", image);
    ASSERT_GT(bytes.size(), 8u);
    EXPECT_EQ(std::string(bytes.begin() + 1, bytes.begin() + 4), "PNG");
    {
        std::FILE* f = std::fopen((dir + "/mem.png").c_str(), "wb");
        ASSERT_NE(f, nullptr);
        EXPECT_EQ(std::fwrite(bytes.data(), 1, bytes.size(), f), bytes.size());
        std::fclose(f);
    }
    write_image(dir + "/file.png", image);
    expect_close(read_image(dir + "/mem.png"), read_image(dir + "/file.png"), 0.0f);
    EXPECT_THROW(encode_image(".png", image, PixelFormat::f32), meshcolors::Error);
    EXPECT_THROW(encode_image(".nosuchformat", image), meshcolors::Error);
    Image empty;
    EXPECT_THROW(encode_image(".png", empty), meshcolors::Error);
}

TEST(Image, SixteenBitPngRoundTrips) {
    const std::string dir = testing::scratch_dir("Image.Png16");
    const Image image = test_image(5, 3, 3, false);
    write_image(dir + "/ldr16.PNG", image, PixelFormat::u16);
    expect_close(image, read_image(dir + "/ldr16.PNG"), 0.5f / 65535.0f + 1e-7f);
}

TEST(Image, OverwriteIsAtomicAndLeavesNoTemporaryFile) {
    const std::string dir = testing::scratch_dir("Image.Overwrite");
    write_image(dir + "/a.png", test_image(4, 4, 1, false));
    Image black = test_image(4, 4, 1, false);
    for (float& v : black.pixels) v = 0;
    write_image(dir + "/a.png", black);
    EXPECT_EQ(read_image(dir + "/a.png").pixels, black.pixels);
    EXPECT_EQ(files_in(dir), 1u);
}

TEST(Image, WritingIntoAMissingDirectoryIsAnIoErrorAndLeavesNoFile) {
    const std::string dir = testing::scratch_dir("Image.MissingDir");
    try {
        write_image(dir + "/missing/a.exr", test_image(2, 2, 3, true), PixelFormat::f32);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::io);
        EXPECT_NE(std::string(e.what()).find("missing/a.exr"), std::string::npos) << e.what();
    }
    EXPECT_EQ(files_in(dir), 0u);
}

TEST(Image, FormatsThatCannotHoldThePixelsAreUnsupported) {
    const std::string dir = testing::scratch_dir("Image.Unsupported");
    for (const char* name : {"/float.png", "/unknown.xyz", "/noextension"}) {
        try {
            write_image(dir + name, test_image(2, 2, 3, false), PixelFormat::f32);
            ADD_FAILURE() << name;
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::unsupported) << e.what();
            EXPECT_NE(std::string(e.what()).find(dir + name), std::string::npos) << e.what();
        }
    }
    EXPECT_EQ(files_in(dir), 0u);
}

TEST(Image, InconsistentImagesAreInvalidArguments) {
    const std::string dir = testing::scratch_dir("Image.Invalid");
    Image image = test_image(3, 3, 3, false);
    image.pixels.pop_back();
    try {
        write_image(dir + "/short.png", image);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_argument);
    }
    EXPECT_THROW(write_image(dir + "/empty.png", Image{}), Error);
    EXPECT_EQ(files_in(dir), 0u);
}

TEST(Image, ReadingMissingOrCorruptFilesIsAnIoErrorNamingTheFile) {
    const std::string dir = testing::scratch_dir("Image.ReadErrors");
    for (const char* name : {"/nothing.png", "/nothing.exr"}) {
        try {
            (void)read_image(dir + name);
            ADD_FAILURE() << name;
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::io);
            EXPECT_NE(std::string(e.what()).find(dir + name), std::string::npos) << e.what();
        }
    }
    const std::string png = dir + "/garbage.png";
    FILE* f = std::fopen(png.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs("\x89PNG\r\n\x1a\n this is not really a png", f);
    std::fclose(f);
    EXPECT_THROW((void)read_image(png), Error);
}

TEST(Image, ReadsTheBundledCowTexture) {
    const Image texture = read_image(testing::data_path("spot/cow_texture.png"));
    EXPECT_EQ(texture.width, 1024u);
    EXPECT_EQ(texture.height, 1024u);
    EXPECT_GE(texture.channels, 3u);
    float lo = 1, hi = 0;
    for (const float v : texture.pixels) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    EXPECT_GE(lo, 0.0f);
    EXPECT_LE(hi, 1.0f);
    EXPECT_LT(lo, hi);
}

}  // namespace
}  // namespace meshcolors::io
