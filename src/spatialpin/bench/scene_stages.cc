#include <cmath>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <opencv2/core.hpp>

#include "spatialpin/bench/scratch_dir.h"
#include "spatialpin/bench/stages.h"
#include "spatialpin/synth/synth_dataset.h"
#include "spatialpin/mesh/primitives.h"
#include "spatialpin/render/rasterizer.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/scene/reconstruct.h"
#include "spatialpin/scene/template_pose.h"
#include "spatialpin/util/error.h"

namespace spatialpin::bench {
namespace {

// The synth mug (asymmetric, so every view is scored in earnest) seen tilted
// off-centre in a 640x480 image; its silhouette is rendered once in setup.
struct TemplatePoseInput {
  Primitive mug = MakeMug(0.04, 0.10);
  PinholeCamera camera = PinholeCamera::FromVerticalFov(55.0 * M_PI / 180.0, 640, 480);
  cv::Mat mask;
  TemplatePoseOptions options;
  double score_sum = 0;  // keeps the work observable
};

BenchSetup TemplatePoseStage(const std::string& name, int threads) {
  return [name, threads] {
    auto in = std::make_shared<TemplatePoseInput>();
    const Eigen::Quaterniond rotation = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 0.3, -0.2).normalized()) *
                                        Eigen::Quaterniond(Eigen::AngleAxisd(-0.6, Eigen::Vector3d::UnitZ()));
    RenderMask(in->mug.mesh, Sim3(1.0, rotation, Eigen::Vector3d(0.05, 0.03, 0.45)), in->camera, in->mask);
    if (cv::countNonZero(in->mask) < 1000) throw Error("bench " + name + ": the mug's silhouette is too small");
    in->options.icosphere_level = 3;  // 642 views
    in->options.template_px = 128;
    in->options.threads = threads;
    return [in] { in->score_sum += EstimateTemplatePose(in->mug.mesh, in->mask, in->camera, in->options).match.score; };
  };
}

// A fixed 5-object synth scene written to a scratch folder and loaded once;
// ReconstructScene reads the given meshes from that folder on every call.
struct ReconstructInput {
  std::unique_ptr<ScratchDir> dir;
  Frame frame;
  int ok_objects = 0;
};

BenchSetup ReconstructStage(const std::string& name) {
  return [name] {
    auto in = std::make_shared<ReconstructInput>();
    in->dir = std::make_unique<ScratchDir>(name);
    synth::SynthOptions options;  // 640x480, exact depth and masks
    options.min_objects = options.max_objects = 5;
    constexpr uint64_t kSeed = 11;
    const synth::GeneratedScene scene = synth::GenerateScene(kSeed, 0, options);
    synth::WriteGeneratedFrame(scene, in->dir->path() / scene.scene.name, options, kSeed);
    in->frame = LoadFrame(in->dir->path() / scene.scene.name);
    if (in->frame.objects.size() != 5)
      throw Error(fmt::format("bench {}: the scene has {} objects, not 5", name, in->frame.objects.size()));
    return [in] {
      const Scene scene = ReconstructScene(in->frame);
      for (const auto& o : scene.objects) in->ok_objects += o.ok;
    };
  };
}

}  // namespace

void RegisterSceneBenchStages(BenchRegistry& registry) {
  const int faces = static_cast<int>(MakeMug(0.04, 0.10).mesh.faces.size());
  registry.Register("scene.template_pose_642_views",
                    fmt::format("EstimateTemplatePose of the synth mug ({} faces) from a 640x480 mask, 642 views at "
                                "128 px, one core",
                                faces),
                    TemplatePoseStage("scene.template_pose_642_views", 1));
  registry.Register("scene.template_pose_642_views_2_threads", "the same on 2 threads",
                    TemplatePoseStage("scene.template_pose_642_views_2_threads", 2));
  registry.Register("scene.reconstruct_5_objects",
                    "ReconstructScene of a fixed 640x480 synth scene with 5 objects and given meshes, default threads",
                    ReconstructStage("scene.reconstruct_5_objects"));
}

}  // namespace spatialpin::bench
