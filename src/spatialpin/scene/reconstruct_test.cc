#include "spatialpin/models/registry.h"
#include "spatialpin/scene/reconstruct.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/geometry/world_frame.h"
#include "spatialpin/mesh/mesh_io.h"
#include "spatialpin/mesh/primitives.h"
#include "spatialpin/models/backends/reconstructors.h"
#include "spatialpin/scene/test_scenes.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

using testing::Rot;

struct TruthObject {
  int id;
  Primitive shape;
  Rigid3 world_from_object;
};

// A table 0.6 m below a camera pitched 40 degrees down, with a few objects
// resting on it, rendered into a frame folder held in memory.
class SyntheticFrame : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("sp_reconstruct_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    const double pitch = 40.0 * M_PI / 180.0;
    world_from_camera_ = WorldFromCameraForUp({0, -std::cos(pitch), -std::sin(pitch)});
    const double table_z = -0.6;
    auto on_table = [&](const Primitive& p, double yaw_deg, double x, double y) {
      return Rigid3(Rot(yaw_deg, {0, 0, 1}), {x, y, table_z + p.extents.z() / 2});
    };
    objects_.push_back({0, MakeBox(0.14, 0.08, 0.10), {}});
    objects_[0].world_from_object = on_table(objects_[0].shape, 25, -0.10, 0.72);
    objects_.push_back({1, MakeCylinder(0.04, 0.16), {}});
    objects_[1].world_from_object = on_table(objects_[1].shape, 0, 0.12, 0.80);
    objects_.push_back({2, MakeBox(0.05, 0.05, 0.05), {}});
    objects_[2].world_from_object = on_table(objects_[2].shape, 10, 0.02, 0.60);

    table_ = MakeBox(3.0, 3.0, 0.02).mesh;
    const Rigid3 camera_from_world = world_from_camera_.Inverse();
    camera_ = testing::TestCamera();
    std::vector<RenderItem> items;
    RenderItem table;
    table.mesh = &table_;
    table.camera_from_object = Sim3(camera_from_world * Rigid3(Eigen::Quaterniond::Identity(), {0, 1.0, table_z - 0.01}));
    table.id = 100;
    items.push_back(table);
    for (const auto& o : objects_) {
      RenderItem it;
      it.mesh = &o.shape.mesh;
      it.camera_from_object = Sim3(camera_from_world * o.world_from_object);
      it.id = o.id;
      items.push_back(it);
    }
    RenderLayers layers;
    layers.depth = layers.ids = layers.color = true;
    const RenderResult r = Render(items, camera_, layers);

    frame_.dir = dir_;
    frame_.rgb = r.color;
    frame_.depth_m = r.depth;
    frame_.camera = camera_;
    for (size_t i = 0; i < objects_.size(); ++i) {
      const auto& o = objects_[i];
      frame_.objects.push_back({o.id, "object " + std::to_string(o.id), "", std::nullopt});
      frame_.masks[o.id] = r.ids == o.id;
      frame_.amodal_masks[o.id] = RenderMaskOf(items[i + 1]);
      const auto path = dir_ / ("obj_" + std::to_string(o.id) + ".ply");
      WritePly(path, o.shape.mesh);
      frame_.mesh_paths[o.id] = path;
    }
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  cv::Mat RenderMaskOf(const RenderItem& item) {
    cv::Mat m;
    RenderMask(*item.mesh, item.camera_from_object, camera_, m);
    return m;
  }

  std::filesystem::path dir_;
  Rigid3 world_from_camera_;
  PinholeCamera camera_;
  TriangleMesh table_;
  std::vector<TruthObject> objects_;
  Frame frame_;
};

TEST_F(SyntheticFrame, GivenMeshesGiveCentimetreCentresAndSizes) {
  const Scene scene = ReconstructScene(frame_);
  EXPECT_EQ(scene.frame_source, "support-plane");
  EXPECT_TRUE(scene.world_from_camera.Matrix().isApprox(world_from_camera_.Matrix(), 1e-3));
  ASSERT_EQ(scene.objects.size(), objects_.size());
  for (size_t i = 0; i < objects_.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    ASSERT_TRUE(o.ok) << o.failure_reason;
    EXPECT_EQ(o.mesh_source, "given");
    EXPECT_TRUE(o.template_match.used);
    EXPECT_LT((o.Center() - objects_[i].world_from_object.translation).norm(), 0.01) << "object " << o.id;
    // Sizes along the assigned axes: upright objects keep W, D, H in order up to a swap of W and D.
    Eigen::Vector3d truth = objects_[i].shape.extents, got = o.size_m;
    std::sort(truth.data(), truth.data() + 3);
    std::sort(got.data(), got.data() + 3);
    EXPECT_LT(((got - truth).array() / truth.array()).abs().maxCoeff(), 0.03) << "object " << o.id;
    EXPECT_NEAR(o.size_m.z(), objects_[i].shape.extents.z(), 0.03 * objects_[i].shape.extents.z());
    EXPECT_LT(o.tilt_rad * 180.0 / M_PI, 3.0);
  }
}

TEST_F(SyntheticFrame, DepthLiftWithoutMeshes) {
  ReconstructOptions opt;
  opt.use_given_meshes = false;
  const Scene scene = ReconstructScene(frame_, opt);
  for (size_t i = 0; i < objects_.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    ASSERT_TRUE(o.ok) << o.failure_reason;
    EXPECT_EQ(o.mesh_source, "depth-lift");
    EXPECT_FALSE(o.template_match.used);
    EXPECT_LT((o.Center() - objects_[i].world_from_object.translation).norm(), 0.03) << "object " << o.id;
    // Resting upright, the hull keeps an upright box: its height is the
    // object's, not a diagonal of a box leaning with the hull's facets.
    EXPECT_LT(o.tilt_rad, 1e-6) << "object " << o.id;
    EXPECT_NEAR(o.size_m.z(), objects_[i].shape.extents.z(), 0.15 * objects_[i].shape.extents.z()) << "object " << o.id;
  }
}

// An occlusion-free mask with thin parts (a bed's posts, a lamp's stem) has
// a long outline but little more area than the visible mask: the hull grows
// by at most the square root of the area ratio, not by the outline ratio.
TEST_F(SyntheticFrame, ThinPartsOfTheSilhouetteDoNotGrowADepthLiftHull) {
  ReconstructOptions opt;
  opt.use_given_meshes = false;
  const Scene plain = ReconstructScene(frame_, opt);
  cv::Mat& silhouette = frame_.amodal_masks[0];
  const cv::Rect b = cv::boundingRect(silhouette);
  for (int k = 1; k <= 2; ++k) {
    const int x = b.x + k * b.width / 3;
    cv::line(silhouette, {x, b.y}, {x, std::max(0, b.y - 30)}, 255, 1);
  }
  const double area_ratio = double(cv::countNonZero(silhouette)) / cv::countNonZero(frame_.masks[0]);
  const Scene scene = ReconstructScene(frame_, opt);
  const SceneObject& o = scene.objects[0];
  ASSERT_TRUE(o.ok) << o.failure_reason;
  EXPECT_LE(o.scale_ratio, std::sqrt(area_ratio) + 1e-9);
  EXPECT_LT(o.scale_ratio, 1.1);
  EXPECT_LT((o.size_m - plain.objects[0].size_m).norm(), 0.1 * plain.objects[0].size_m.norm());
}

// The paper's ablations: no-fine puts each centre on the visible surface
// (nearer the camera than the true centre); no-3d boxes the visible points,
// with no mesh or template search.
TEST_F(SyntheticFrame, AblationsReplacePlacementAndReconstruction) {
  ReconstructOptions no_fine;
  no_fine.raycast_placement = false;
  no_fine.fit.align_depth = no_fine.fit.refine_pose = false;
  no_fine.fit.max_scale_iterations = 0;
  ReconstructOptions no_3d;
  no_3d.object_reconstruction = false;
  const Scene fine = ReconstructScene(frame_, no_fine);
  const Scene points = ReconstructScene(frame_, no_3d);
  const Eigen::Vector3d camera = world_from_camera_.translation;
  for (size_t i = 0; i < objects_.size(); ++i) {
    const Eigen::Vector3d truth = objects_[i].world_from_object.translation;
    const SceneObject& f = fine.objects[i];
    ASSERT_TRUE(f.ok) << f.failure_reason;
    EXPECT_LT((f.Center() - camera).norm(), (truth - camera).norm() - 0.01) << "object " << f.id;
    EXPECT_LT((f.Center() - truth).norm(), 0.10) << "object " << f.id;
    EXPECT_EQ(f.scale_iterations, 0);
    const SceneObject& p = points.objects[i];
    ASSERT_TRUE(p.ok) << p.failure_reason;
    EXPECT_EQ(p.mesh_source, "points");
    EXPECT_TRUE(p.mesh_world.faces.empty());
    EXPECT_FALSE(p.template_match.used);
    EXPECT_LT((p.Center() - truth).norm(), 0.05) << "object " << p.id;
  }
}

TEST_F(SyntheticFrame, AnObjectPerceptionFoundNoMaskForFailsWithItsReason) {
  frame_.mask_errors[1] = "detector: nothing matches 'a green cylinder'";
  const Scene scene = ReconstructScene(frame_);
  EXPECT_FALSE(scene.objects[1].ok);
  EXPECT_NE(scene.objects[1].failure_reason.find("nothing matches 'a green cylinder'"), std::string::npos);
  EXPECT_TRUE(scene.objects[0].ok);
  EXPECT_TRUE(scene.objects[2].ok);
}

TEST_F(SyntheticFrame, AFailingObjectDoesNotStopTheOthers) {
  frame_.amodal_masks[1] = cv::Mat::zeros(camera_.height, camera_.width, CV_8U);
  frame_.mesh_paths[2] = dir_ / "missing.ply";
  const Scene scene = ReconstructScene(frame_);
  EXPECT_TRUE(scene.objects[0].ok);
  EXPECT_FALSE(scene.objects[1].ok);
  EXPECT_NE(scene.objects[1].failure_reason.find("empty"), std::string::npos);
  EXPECT_FALSE(scene.objects[2].ok);
  EXPECT_NE(scene.objects[2].failure_reason.find("missing.ply"), std::string::npos);
}

TEST_F(SyntheticFrame, NoDepthNamesWhatWouldProvideIt) {
  frame_.depth_m = cv::Mat();
  try {
    ReconstructScene(frame_);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--depth"), std::string::npos);
  }
}

}  // namespace
}  // namespace spatialpin

namespace spatialpin {
namespace {

// A reconstructor that sees what ReconstructScene hands it and answers with
// the true shape in a frame and scale of its own, as an image-to-3D service.
class RecordingReconstructor : public Reconstructor {
 public:
  explicit RecordingReconstructor(std::map<int, TriangleMesh> meshes) : meshes_(std::move(meshes)) {}
  std::string Name() const override { return "recording"; }
  Reconstruction Reconstruct(const ReconstructionInput& in) const override {
    seen_[in.object_id] = in;
    TriangleMesh m = meshes_.at(in.object_id);
    m.Transform(Sim3(3.0, Eigen::Quaterniond::Identity(), Eigen::Vector3d(5, 5, 5)));  // any scale, anywhere
    return {m, false, "http"};
  }
  mutable std::map<int, ReconstructionInput> seen_;

 private:
  std::map<int, TriangleMesh> meshes_;
};

TEST_F(SyntheticFrame, ReconstructorMeshesArePosedAndScaledLikeGivenOnes) {
  std::map<int, TriangleMesh> meshes;
  for (const auto& o : objects_) meshes[o.id] = o.shape.mesh;
  const RecordingReconstructor rec(meshes);
  ReconstructOptions opt;
  opt.reconstructor = &rec;
  opt.object_images[1] = cv::Mat(frame_.rgb.size(), CV_8UC3, cv::Scalar(1, 2, 3));
  const Scene scene = ReconstructScene(frame_, opt);
  for (size_t i = 0; i < objects_.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    ASSERT_TRUE(o.ok) << o.failure_reason;
    EXPECT_EQ(o.mesh_source, "http");
    EXPECT_LT((o.Center() - objects_[i].world_from_object.translation).norm(), 0.03) << "object " << o.id;
    const ReconstructionInput& in = rec.seen_.at(o.id);
    EXPECT_EQ(cv::countNonZero(in.mask != frame_.amodal_masks.at(o.id)), 0);
    EXPECT_EQ(cv::countNonZero(in.visible_mask != frame_.masks.at(o.id)), 0);
    EXPECT_TRUE(in.support_plane_camera.has_value());
    EXPECT_EQ(in.mesh_path, frame_.mesh_paths.at(o.id));
  }
  EXPECT_EQ(rec.seen_.at(1).bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(1, 2, 3));  // the two-step image when given
  EXPECT_EQ(rec.seen_.at(0).bgr.data, frame_.rgb.data);
}

TEST_F(SyntheticFrame, ReconstructorSpecs) {
  ReconstructOptions opt;
  const auto lift = MakeReconstructor("depth-lift");
  opt.reconstructor = lift.get();
  EXPECT_EQ(ReconstructScene(frame_, opt).objects[0].mesh_source, "depth-lift");
  const auto file = MakeReconstructor("file");
  opt.reconstructor = file.get();
  frame_.mesh_paths.erase(2);
  const Scene scene = ReconstructScene(frame_, opt);
  EXPECT_EQ(scene.objects[0].mesh_source, "given");
  EXPECT_FALSE(scene.objects[2].ok);
  EXPECT_NE(scene.objects[2].failure_reason.find("no mesh file"), std::string::npos) << scene.objects[2].failure_reason;
  for (const char* bad : {"magic", "http:ftp://x", "file:x"}) EXPECT_THROW(MakeReconstructor(bad), Error) << bad;
}

}  // namespace
}  // namespace spatialpin
