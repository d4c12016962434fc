// UninitializedVector (core/uninitialized.hpp): resize(n) allocates without writing the
// new elements (what lets the workers that fill a stage's arrays touch their pages first),
// while copies, push_back and resize with a value construct as std::vector does.

#include "meshcolors/core/uninitialized.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace meshcolors {
namespace {

TEST(UninitializedVector, ResizeLeavesTheStorageAsItWas) {
    UninitializedVector<uint32_t> v{7, 8, 9, 10};
    const uint32_t* storage = v.data();
    v.resize(1);
    v.resize(4);  // within the capacity: the same storage, the old bytes not overwritten
    ASSERT_EQ(v.data(), storage);
    EXPECT_EQ(v[1], 8u);
    EXPECT_EQ(v[3], 10u);
}

TEST(UninitializedVector, CopiesAndValuesAreConstructed) {
    UninitializedVector<uint32_t> v;
    v.push_back(3);
    v.resize(3, 5u);
    EXPECT_EQ(v[0], 3u);
    EXPECT_EQ(v[1], 5u);
    EXPECT_EQ(v[2], 5u);
    const UninitializedVector<uint32_t> copy = v;
    EXPECT_EQ(copy, v);
    v.assign(2, 4u);
    EXPECT_EQ(v, (UninitializedVector<uint32_t>{4u, 4u}));
}

}  // namespace
}  // namespace meshcolors
