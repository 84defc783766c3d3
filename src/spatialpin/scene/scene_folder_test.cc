#include "spatialpin/scene/scene_folder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/mesh/primitives.h"
#include "spatialpin/scene/test_scenes.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;
using SceneFolderTest = testing::TempDirTest;

Scene BoxScene(int objects) {
  Scene scene;
  scene.camera = testing::TestCamera();
  for (int id = 0; id < objects; ++id) {
    SceneObject o;
    o.id = id;
    o.name = "box";
    o.ok = true;
    o.size_m = Eigen::Vector3d(0.1, 0.1, 0.1);
    o.mesh_world = MakeBox(0.1, 0.1, 0.1).mesh;
    scene.objects.push_back(o);
  }
  return scene;
}

// Issue 16: a stale meshes/obj_7.ply stayed beside a new scene.
TEST_F(SceneFolderTest, ASceneOverAnOlderOneRemovesOnlyTheOlderOnesMeshes) {
  Scene older = BoxScene(4);
  WriteSceneFolder(older, dir_);
  ASSERT_TRUE(fs::exists(dir_ / "meshes" / "obj_3.ply"));
  for (const char* users : {"notes.txt", "obj_7.ply.bak", "obj_mine.ply"})
    WriteFileAtomic(dir_ / "meshes" / users, "the user's");

  Scene newer = BoxScene(1);
  WriteSceneFolder(newer, dir_);
  EXPECT_TRUE(fs::exists(dir_ / "meshes" / "obj_0.ply"));
  for (const char* gone : {"obj_1.ply", "obj_2.ply", "obj_3.ply"}) EXPECT_FALSE(fs::exists(dir_ / "meshes" / gone)) << gone;
  for (const char* users : {"notes.txt", "obj_7.ply.bak", "obj_mine.ply"})  // not named as ours
    EXPECT_EQ(ReadFileBytes(dir_ / "meshes" / users), "the user's") << users;
  EXPECT_TRUE(fs::exists(dir_ / "scene.glb"));

  Scene empty = BoxScene(0);
  WriteSceneFolder(empty, dir_);
  EXPECT_FALSE(fs::exists(dir_ / "meshes" / "obj_0.ply"));
  EXPECT_FALSE(fs::exists(dir_ / "scene.glb"));  // no mesh left: no stale glb either
  EXPECT_EQ(ReadSceneFolder(dir_).objects.size(), 0u);
}

}  // namespace
}  // namespace spatialpin
