// Texture filters: the one name set that `render --filter` and every renderer share.

#include "meshcolors/core/texture_filter.hpp"

#include <gtest/gtest.h>

#include <string>

namespace meshcolors {
namespace {

TEST(TextureFilterTest, NamesRoundTrip) {
    for (TextureFilter f :
         {TextureFilter::nearest, TextureFilter::bilinear, TextureFilter::trilinear})
        EXPECT_EQ(parse_texture_filter(to_string(f)), f);
    EXPECT_EQ(std::string(to_string(TextureFilter::trilinear)), "trilinear");
    EXPECT_FALSE(parse_texture_filter("linear").has_value());  // core Filter's name, not this
    EXPECT_FALSE(parse_texture_filter("Bilinear").has_value());
    EXPECT_FALSE(parse_texture_filter("").has_value());
}

// Trilinear (and the gl backend's anisotropic, which is trilinear with more samples) reads
// the coarser levels; nearest and bilinear read level 0 alone. The renderers' behaviour
// behind it is tested where they are (rt RenderTest.WithoutTheMipChain..., the gl and CLI
// render tests with level 0 placed alone).
TEST(TextureFilterTest, OnlyTrilinearReadsMipLevels) {
    EXPECT_FALSE(reads_mip_levels(TextureFilter::nearest));
    EXPECT_FALSE(reads_mip_levels(TextureFilter::bilinear));
    EXPECT_TRUE(reads_mip_levels(TextureFilter::trilinear));
}

}  // namespace
}  // namespace meshcolors
