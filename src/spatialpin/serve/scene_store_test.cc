#include "spatialpin/serve/scene_store.h"

#include <atomic>
#include <set>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/util/expect_error_test.h"

namespace spatialpin::serve {
namespace {

std::shared_ptr<const ServedScene> Named(const std::string& frame) {
  auto s = std::make_shared<ServedScene>();
  s->scene.frame_dir = frame;
  return s;
}

TEST(SceneStore, DropsTheLeastRecentlyUsedBeyondItsCapacity) {
  SceneStore store(2);
  const std::string a = store.Add(Named("a")), b = store.Add(Named("b"));
  EXPECT_EQ(store.Find(a)->scene.frame_dir, "a");  // a is now the most recent
  const std::string c = store.Add(Named("c"));
  EXPECT_EQ(store.Size(), 2u);
  EXPECT_EQ(store.Find(b), nullptr);
  EXPECT_EQ(store.Find(a)->scene.frame_dir, "a");
  EXPECT_EQ(store.Find(c)->scene.frame_dir, "c");
  EXPECT_EQ(store.Find("0123"), nullptr);
}

TEST(SceneStore, IdsAreLongRandomAndDistinct) {
  SceneStore store(1000);
  std::set<std::string> ids;
  for (int i = 0; i < 1000; ++i) {
    const std::string id = store.Add(Named("x"));
    EXPECT_EQ(id.size(), 32u);
    EXPECT_EQ(id.find_first_not_of("0123456789abcdef"), std::string::npos);
    ids.insert(id);
  }
  EXPECT_EQ(ids.size(), 1000u);
}

TEST(SceneStore, ConcurrentClientsFindTheirOwnScenes) {
  SceneStore store(4096);  // room for all: any drop would be a bug
  std::vector<std::thread> threads;
  std::atomic<int> wrong{0};
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < 200; ++k) {
        const std::string mine = std::to_string(t) + "/" + std::to_string(k);
        const std::string id = store.Add(Named(mine));
        const auto found = store.Find(id);
        if (!found || found->scene.frame_dir != mine) ++wrong;
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(store.Size(), 1600u);
}

TEST(SceneStore, NeedsRoomForOneScene) {
  EXPECT_THAT(testing::ErrorOf([] { SceneStore store(0); }), ::testing::HasSubstr("at least 1"));
}

}  // namespace
}  // namespace spatialpin::serve
