// PodVector (core/pod_vector.h): elements survive every growth, new elements
// are value-initialized, and copies and moves are independent.
#include <gtest/gtest.h>

#include <cstdint>
#include <utility>

#include "core/pod_vector.h"

namespace nmc::detail {
namespace {

struct Item {
  std::uint32_t a = 0xffffffffu;  // a default member initializer that resize() must apply
  std::uint16_t b = 7;
};

TEST(PodVector, KeepsElementsAcrossGrowth) {
  PodVector<std::uint32_t> v;
  EXPECT_TRUE(v.empty());
  // 2^20 pushes: about 16 reallocations, the last ones of blocks that glibc maps.
  for (std::uint32_t i = 0; i < (1u << 20); ++i) v.push_back(i * 2654435761u);
  ASSERT_EQ(v.size(), std::size_t{1} << 20);
  EXPECT_GE(v.capacity(), v.size());
  for (std::uint32_t i = 0; i < (1u << 20); ++i) ASSERT_EQ(v[i], i * 2654435761u) << i;
  v.resize(1000);
  v.shrink_to_fit();
  EXPECT_EQ(v.capacity(), 1000u);
  for (std::uint32_t i = 0; i < 1000; ++i) ASSERT_EQ(v[i], i * 2654435761u) << i;
  v.clear();
  v.shrink_to_fit();
  EXPECT_EQ(v.capacity(), 0u);
  EXPECT_EQ(v.data(), nullptr);
}

TEST(PodVector, ResizeValueInitializesAndAssignFills) {
  PodVector<Item> v;
  v.resize(3);
  for (const Item& item : v) {
    EXPECT_EQ(item.a, 0xffffffffu);
    EXPECT_EQ(item.b, 7);
  }
  v.resize(5, Item{1, 2});
  EXPECT_EQ(v[2].a, 0xffffffffu);
  EXPECT_EQ(v[4].a, 1u);
  EXPECT_EQ(v[4].b, 2);
  v.assign(2, Item{9, 9});
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[1].a, 9u);
  const std::uint32_t values[] = {4, 5, 6};
  PodVector<std::uint32_t> w;
  w.assign(std::begin(values), std::end(values));
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0] + w[1] + w[2], 15u);
}

TEST(PodVector, CopiesAndMovesAreIndependent) {
  PodVector<std::uint32_t> a;
  for (std::uint32_t i = 0; i < 100; ++i) a.push_back(i);
  PodVector<std::uint32_t> b = a;
  b[0] = 1000;
  EXPECT_EQ(a[0], 0u);
  EXPECT_EQ(b.size(), 100u);
  PodVector<std::uint32_t> c = std::move(a);
  EXPECT_EQ(c.size(), 100u);
  EXPECT_EQ(c[99], 99u);
  EXPECT_TRUE(a.empty());  // NOLINT(bugprone-use-after-move): a moved-from PodVector is empty
  a = c;
  EXPECT_EQ(a[50], 50u);
  a = std::move(b);
  EXPECT_EQ(a[0], 1000u);
}

}  // namespace
}  // namespace nmc::detail
