// Color storage: u8 rounding and clamping, exact half-float conversion.

#include "meshcolors/core/color_buffer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/half.hpp"

namespace meshcolors {
namespace {

// Colors are zeroed in huge pages where the system gives them (advise_huge_pages): with
// transparent huge pages on ("always" or "madvise"), most of a 64 MB buffer is backed by
// them. Where they are off ("never") or smaps cannot be read, there is nothing to check.
TEST(ColorBuffer, LargeBuffersAreInHugePages) {
    if (!testing::huge_pages_on()) GTEST_SKIP() << "transparent huge pages are off or unknown here";
    ColorBuffer colors(uint64_t(64) << 20, 1, ColorType::u8);
    EXPECT_EQ(colors.data()[12345], 0);
    const long kb = testing::huge_page_kb(colors.data(), colors.size_bytes());
    if (kb < 0) GTEST_SKIP() << "no AnonHugePages line in /proc/self/smaps";
    EXPECT_GE(kb, 32 * 1024) << "of the 64 MB buffer's 65,536 kB";
}

TEST(Half, EveryHalfRoundTrips) {
    for (uint32_t h = 0; h < 65536; ++h) {
        const float f = half_to_float(uint16_t(h));
        if (std::isnan(f)) {
            EXPECT_TRUE(std::isnan(half_to_float(float_to_half(f))));
            continue;
        }
        ASSERT_EQ(float_to_half(f), uint16_t(h)) << h;
    }
}

TEST(Half, RoundsToNearestEven) {
    EXPECT_EQ(half_to_float(float_to_half(1.0f + 1.0f / 2048.0f)), 1.0f);           // tie -> even
    EXPECT_EQ(half_to_float(float_to_half(1.0f + 3.0f / 2048.0f)), 1.0f + 2.0f / 1024.0f);
    EXPECT_EQ(half_to_float(float_to_half(65504.0f)), 65504.0f);
    EXPECT_TRUE(std::isinf(half_to_float(float_to_half(65520.0f))));
    EXPECT_EQ(half_to_float(float_to_half(1e-8f)), 0.0f);
    EXPECT_EQ(half_to_float(float_to_half(std::ldexp(1.0f, -24))), std::ldexp(1.0f, -24));
    EXPECT_EQ(half_to_float(float_to_half(-2.5f)), -2.5f);
}

TEST(ColorBuffer, U8RoundsAndClamps) {
    ColorBuffer b(4, 1, ColorType::u8);
    b.set(0, 0, 0.5f);
    b.set(1, 0, -1.0f);
    b.set(2, 0, 7.0f);
    b.set(3, 0, std::nanf(""));
    EXPECT_EQ(b.data()[0], 128);
    EXPECT_EQ(b.data()[1], 0);
    EXPECT_EQ(b.data()[2], 255);
    EXPECT_EQ(b.data()[3], 0);
    for (int v = 0; v < 256; ++v) {
        b.set(0, 0, float(v) / 255.0f);
        ASSERT_EQ(b.data()[0], v);
        ASSERT_EQ(b.get(0, 0), float(v) / 255.0f);
    }
}

TEST(ColorBuffer, TypesAndChannels) {
    for (ColorType t : {ColorType::u8, ColorType::f16, ColorType::f32}) {
        ColorBuffer b(3, 5, t);
        EXPECT_EQ(b.size_bytes(), 15 * bytes_per_channel(t));
        const float in[5] = {0.0f, 0.25f, 0.5f, 0.75f, 1.0f};
        b.set_color(2, in);
        float out[5];
        b.get_color(2, out);
        for (int c = 0; c < 5; ++c) EXPECT_NEAR(out[c], in[c], 1.0f / 255.0f);
    }
    EXPECT_THROW(ColorBuffer(1, 0, ColorType::u8), Error);
    EXPECT_THROW(ColorBuffer(1, kMaxChannels + 1, ColorType::u8), Error);
}

}  // namespace
}  // namespace meshcolors
