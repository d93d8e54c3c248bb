// The object store: id order (7.2), children order, removal with re-parenting (7.6).
#include "core/eval/store.h"

#include <gtest/gtest.h>

using namespace acumen;

TEST(Store, IdOrder) {
  std::vector<std::vector<int32_t>> ids = {{0},       {0, 0}, {0, 1}, {0, 1, 0},
                                           {0, 1, 1}, {0, 2}, {0, 10}};
  for (size_t i = 0; i + 1 < ids.size(); ++i) {
    EXPECT_TRUE(idLess(ids[i], ids[i + 1])) << idToText(ids[i]);
    EXPECT_FALSE(idLess(ids[i + 1], ids[i]));
  }
  EXPECT_EQ(idToText({0, 3, 1}), "#0.3.1");
}

TEST(Store, ChildrenStayInIdOrderAndRemovalReparents) {
  Store st;
  uint32_t main = st.add(0, kNoObject, 1, {0});
  uint32_t a = st.add(0, main, 2, {0, 1});
  uint32_t b = st.add(0, main, 2, {0, 2});
  uint32_t a0 = st.add(0, a, 1, {0, 1, 0});
  EXPECT_EQ(st.objects[main].children, (std::vector<uint32_t>{a, b}));
  EXPECT_EQ(st.liveCount, 4u);
  st.remove(a);
  EXPECT_FALSE(st.objects[a].alive);
  EXPECT_EQ(st.objects[a0].parent, main);
  EXPECT_EQ(st.objects[main].children, (std::vector<uint32_t>{a0, b}));  // #0.1.0 < #0.2
  EXPECT_EQ(st.liveCount, 3u);
  std::vector<uint32_t> order;
  st.liveInIdOrder(order);
  EXPECT_EQ(order, (std::vector<uint32_t>{main, a0, b}));
  EXPECT_EQ(st.objects[b].base, 3u);  // fields in contiguous slots
}
