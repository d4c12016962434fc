// Wrap modes: the coordinate and texel maps every texture reader shares.

#include "meshcolors/core/wrap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace meshcolors {
namespace {

TEST(WrapTest, NamesRoundTrip) {
    for (WrapMode m : {WrapMode::repeat, WrapMode::clamp, WrapMode::mirror})
        EXPECT_EQ(parse_wrap_mode(to_string(m)), m);
    EXPECT_FALSE(parse_wrap_mode("black").has_value());
    EXPECT_FALSE(parse_wrap_mode("").has_value());
}

TEST(WrapTest, CoordinatesInsideTheSquareAreKept) {
    for (WrapMode m : {WrapMode::repeat, WrapMode::clamp, WrapMode::mirror})
        for (double x : {0.0, 0.125, 0.5, 0.75, 0.999}) EXPECT_EQ(wrap_coordinate(x, m), x);
}

TEST(WrapTest, RepeatTilesClampHoldsMirrorReflects) {
    // Every x and x + k for integers k: repeat reads the same, mirror reads x or 1 - x.
    for (double x = 0.0; x < 1.0; x += 1.0 / 16.0)
        for (int k = -3; k <= 3; ++k) {
            const double y = x + k;
            EXPECT_DOUBLE_EQ(wrap_coordinate(y, WrapMode::repeat), x) << y;
            EXPECT_DOUBLE_EQ(wrap_coordinate(y, WrapMode::mirror), k % 2 == 0 ? x : 1.0 - x)
                << y;
            EXPECT_DOUBLE_EQ(wrap_coordinate(y, WrapMode::clamp), k < 0 ? 0.0 : k > 0 ? 1.0 : x)
                << y;
        }
    EXPECT_EQ(wrap_coordinate(1.0, WrapMode::repeat), 0.0);
    EXPECT_EQ(wrap_coordinate(1.0, WrapMode::clamp), 1.0);
    EXPECT_EQ(wrap_coordinate(1.0, WrapMode::mirror), 1.0);
    EXPECT_EQ(wrap_coordinate(std::numeric_limits<double>::quiet_NaN(), WrapMode::clamp), 0.0);
    EXPECT_EQ(wrap_coordinate(std::numeric_limits<double>::infinity(), WrapMode::repeat), 0.0);
}

TEST(WrapTest, TexelsFollowTheCoordinates) {
    // Texel i covers [i, i + 1) / n: the texel of a wrapped texel centre is the texel whose
    // centre the wrapped coordinate names, for every mode.
    const uint32_t n = 5;
    for (WrapMode m : {WrapMode::repeat, WrapMode::clamp, WrapMode::mirror})
        for (int64_t i = -17; i <= 17; ++i) {
            const double centre = (double(i) + 0.5) / n;
            const double w = wrap_coordinate(centre, m);
            const uint32_t expected = uint32_t(std::min<double>(std::floor(w * n), n - 1));
            EXPECT_EQ(wrap_texel(i, n, m), expected) << to_string(m) << " " << i;
        }
    EXPECT_EQ(wrap_texel(-1, 1, WrapMode::mirror), 0u);
    EXPECT_EQ(wrap_texel(7, 1, WrapMode::repeat), 0u);
}

}  // namespace
}  // namespace meshcolors
