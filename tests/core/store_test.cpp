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
  uint32_t main = st.add(0, kNoObject, 1);
  uint32_t s = st.add(0, main, 0);
  uint32_t a = st.add(0, main, 2);
  uint32_t b = st.add(0, main, 2);
  uint32_t a0 = st.add(0, a, 1);
  EXPECT_EQ(st.idText(s), "#0.0");
  EXPECT_EQ(st.idText(a0), "#0.1.0");
  EXPECT_EQ(st.idPath(b), (std::vector<int32_t>{0, 2}));
  EXPECT_EQ(st.children(main), (std::vector<uint32_t>{s, a, b}));
  EXPECT_EQ(st.liveCount, 5u);
  st.remove(a);
  EXPECT_FALSE(st.objects[a].alive);
  EXPECT_EQ(st.objects[a0].parent, main);
  EXPECT_EQ(st.children(main), (std::vector<uint32_t>{s, a0, b}));  // #0.1.0 < #0.2
  EXPECT_EQ(st.idText(a0), "#0.1.0");                               // an id outlives its creator
  EXPECT_EQ(st.liveCount, 4u);
  std::vector<uint32_t> order;
  st.liveInIdOrder(order);
  EXPECT_EQ(order, (std::vector<uint32_t>{main, s, a0, b}));
  EXPECT_EQ(st.objects[b].base, 3u);  // fields in contiguous slots
}

// Ids compare by their paths (7.2) whatever the current parents and creation order are.
TEST(Store, IdOrderAfterMovesAndAcrossDepths) {
  Store st;
  uint32_t main = st.add(0, kNoObject, 0);
  std::vector<uint32_t> all{main};
  // A tree created breadth first (store order is not id order): 3 levels of 3 children.
  for (size_t i = 0; i < all.size() && all.size() < 40; ++i)
    for (int k = 0; k < 3; ++k) all.push_back(st.add(0, all[i], 0));
  uint32_t deep = all.back();
  st.setParent(deep, main);  // moved: keeps its id, sorted among main's children by it
  std::vector<uint32_t> order;
  st.liveInIdOrder(order);
  ASSERT_EQ(order.size(), all.size());
  for (size_t i = 0; i + 1 < order.size(); ++i) {
    EXPECT_TRUE(idLess(st.idPath(order[i]), st.idPath(order[i + 1])))
        << st.idText(order[i]) << " before " << st.idText(order[i + 1]);
    EXPECT_TRUE(st.idLess(order[i], order[i + 1]));
    EXPECT_FALSE(st.idLess(order[i + 1], order[i]));
  }
  const std::vector<uint32_t>& kids = st.children(main);
  for (size_t i = 0; i + 1 < kids.size(); ++i) EXPECT_TRUE(st.idLess(kids[i], kids[i + 1]));
  EXPECT_EQ(kids.size(), 4u);
}
