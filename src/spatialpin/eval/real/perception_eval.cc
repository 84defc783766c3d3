#include "spatialpin/models/registry.h"
#include "spatialpin/eval/real/perception_eval.h"

#include <algorithm>
#include <array>
#include <fstream>
#include <map>
#include <optional>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "spatialpin/eval/real/sunrgbd_import.h"
#include "spatialpin/eval/real/ycbv_import.h"
#include "spatialpin/eval/scene_eval/scene_eval.h"
#include "spatialpin/eval/segmentation_eval/segmentation_eval.h"
#include "spatialpin/image/image_io.h"
#include "spatialpin/models/backends/box_depth_segmenter.h"
#include "spatialpin/scene/object_proposals.h"
#include "spatialpin/scene/perception.h"
#include "spatialpin/scene/reconstruct.h"
#include "spatialpin/util/error.h"

namespace spatialpin::real {
namespace fs = std::filesystem;
namespace {

constexpr double kCm = 100.0;
constexpr int kDrillId = 15;

cv::Rect Grown(const cv::Rect& r, double fraction, const cv::Size& image) {
  const double w = r.width * (1 + fraction), h = r.height * (1 + fraction);
  const cv::Rect g(int(std::lround(r.x + r.width / 2.0 - w / 2)), int(std::lround(r.y + r.height / 2.0 - h / 2)),
                   int(std::lround(w)), int(std::lround(h)));
  return g & cv::Rect(0, 0, image.width, image.height);
}

// The image box of a 3D box's corners (those in front of the camera).
cv::Rect ProjectedBox(const GtBox& b, const PinholeCamera& camera) {
  std::vector<cv::Point2f> pts;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d local((i & 1 ? 0.5 : -0.5) * b.size_m.x(), (i & 2 ? 0.5 : -0.5) * b.size_m.y(),
                                (i & 4 ? 0.5 : -0.5) * b.size_m.z());
    const Eigen::Vector3d p = b.camera_from_box * local;
    if (p.z() <= 0.05) continue;
    const Eigen::Vector2d uv = camera.Project(p);
    pts.emplace_back(float(std::clamp(uv.x(), -1e4, 1e4)), float(std::clamp(uv.y(), -1e4, 1e4)));
  }
  if (pts.empty()) return {};
  return cv::boundingRect(pts) & cv::Rect(0, 0, camera.width, camera.height);
}

struct Ycbv {
  ImportedFrame imported;
  cv::Rect drill_visible;
};

Ycbv LoadYcbv(const fs::path& src) {
  Ycbv y{ImportYcbv(src).at(0), {}};
  const fs::path gt = src / "derived" / "objects_gt.json";
  std::ifstream in(gt);
  if (!in) throw Error(fmt::format("{}: cannot read", gt.string()));
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const auto& o : j.at("objects"))
    if (o.at("obj_id").get<int>() == kDrillId) {
      const auto b = o.at("bbox_visib_xywh_px_from_bop_gt_info");
      y.drill_visible = cv::Rect(b[0].get<int>(), b[1].get<int>(), b[2].get<int>(), b[3].get<int>());
    }
  if (y.drill_visible.area() == 0) throw Error(fmt::format("{}: objects: no power drill (obj_id 15) box", gt.string()));
  return y;
}

enum class BoxKind { kTight, kLoose, kProjected };
const char* KindName(BoxKind k) {
  return k == BoxKind::kTight ? "tight (visible mask's box)" : k == BoxKind::kLoose ? "loose (+15 %)" : "3D-box projection";
}

// Every object's prompt box, the drill included (id 15).
std::map<int, cv::Rect> YcbvBoxes(const Ycbv& y, BoxKind kind) {
  const Frame& f = y.imported.frame;
  std::map<int, cv::Rect> boxes;
  for (const auto& [id, m] : f.masks) {
    const cv::Rect tight = cv::boundingRect(m);
    if (kind == BoxKind::kTight) boxes[id] = tight;
    if (kind == BoxKind::kLoose) boxes[id] = Grown(tight, 0.15, f.rgb.size());
    if (kind == BoxKind::kProjected)
      for (const GtBox& b : y.imported.boxes)
        if (b.id == id) boxes[id] = ProjectedBox(b, *f.camera);
  }
  boxes[kDrillId] = kind == BoxKind::kTight ? y.drill_visible : Grown(y.drill_visible, 0.15, f.rgb.size());
  return boxes;
}

// The frame with boxes for its objects (the drill added) and no masks.
Frame FrameWithBoxes(const Ycbv& y, const std::map<int, cv::Rect>& boxes) {
  Frame f = y.imported.frame;
  f.masks.clear();
  f.amodal_masks.clear();
  f.objects.push_back({kDrillId, "power drill", "", std::nullopt});
  for (FrameObject& o : f.objects) o.box = boxes.at(o.id);
  return f;
}

Scene Lift(Frame& frame, DepthLiftOptions::Completion completion) {
  ReconstructOptions opt;
  opt.use_given_meshes = false;
  opt.lift.completion = completion;
  return ReconstructScene(frame, opt);
}

const char* CompletionName(DepthLiftOptions::Completion c) {
  return c == DepthLiftOptions::Completion::kCentral ? "central symmetry" : "supported";
}

// The object's box centre in camera coordinates.
Eigen::Vector3d CameraCentre(const Scene& s, const SceneObject& o) {
  return s.world_from_camera.Inverse() * o.world_from_object.translation;
}

std::array<double, 3> Sorted(const Eigen::Vector3d& v) {
  std::array<double, 3> a{v.x(), v.y(), v.z()};
  std::sort(a.begin(), a.end(), std::greater<>());
  return a;
}

struct RangeCount {
  int n = 0, in2 = 0, in133 = 0, in111 = 0;
  void Add(std::optional<double> ratio) {
    ++n;
    if (!ratio) return;
    in2 += *ratio >= 0.5 && *ratio <= 2.0;
    in133 += *ratio >= 0.75 && *ratio <= 1.33;
    in111 += *ratio >= 0.9 && *ratio <= 1.11;
  }
  void Add(const RangeCount& o) { n += o.n, in2 += o.in2, in133 += o.in133, in111 += o.in111; }
  std::string Cells() const {
    auto pct = [&](int k) { return n ? fmt::format("{:.1f}", 100.0 * k / n) : std::string("–"); };
    return fmt::format("{} | {} | {} | {}", n, pct(in2), pct(in133), pct(in111));
  }
};

}  // namespace

std::string YcbvMaskTable(const fs::path& src) {
  const Ycbv y = LoadYcbv(src);
  const Frame& f = y.imported.frame;
  // The rendered truth: each amodal mask minus the amodal masks of the
  // objects nearer the camera.
  std::map<int, cv::Mat> rendered;
  for (const auto& [id, amodal] : f.amodal_masks) {
    rendered[id] = amodal.clone();
    for (const GtBox& near : y.imported.boxes)
      for (const GtBox& self : y.imported.boxes)
        if (self.id == id && near.id != id && near.camera_from_box.translation.z() < self.camera_from_box.translation.z())
          rendered[id] &= ~f.amodal_masks.at(near.id);
  }
  std::string out =
      "| segmenter | boxes | cracker box IoU (dataset / rendered) | mustard bottle IoU (dataset / rendered) |\n"
      "|---|---|---:|---:|\n";
  for (const char* seg : {"grabcut (RGB only)", "box-depth", "grabcut", "rgbd"}) {
    const bool rgb_only = std::string(seg) == "grabcut (RGB only)";
    const auto segmenter = MakeSegmenter(rgb_only ? "grabcut" : seg);
    for (BoxKind kind : {BoxKind::kTight, BoxKind::kLoose, BoxKind::kProjected}) {
      const std::map<int, cv::Rect> boxes = YcbvBoxes(y, kind);
      std::vector<cv::Rect> all;
      for (const auto& [id, b] : boxes) all.push_back(b);
      const Plane plane = FitSupportPlane(f.depth_m, *f.camera, all);
      std::string cells;
      for (int id : {2, 5}) {
        SegmentPrompt p{id, "", boxes.at(id), f.depth_m, f.camera, plane, {}};
        if (rgb_only) p.depth_m = cv::Mat(), p.camera.reset(), p.support_plane.reset();
        for (const auto& [other, b] : boxes)
          if (other != id) p.other_boxes.emplace_back(other, b);
        try {
          const cv::Mat m = segmenter->Segment(f.rgb, p);
          cells += fmt::format(" {:.3f} / {:.3f} |", MaskIoU(m, f.masks.at(id)), MaskIoU(m, rendered.at(id)));
        } catch (const Error& e) {
          cells += fmt::format(" failed: {} |", e.what());
        }
      }
      out += fmt::format("| {} | {} |{}\n", seg, KindName(kind), cells);
    }
  }
  return out;
}

std::string YcbvLiftTable(const fs::path& src) {
  const Ycbv y = LoadYcbv(src);
  const GtScene gt = GroundTruthFromJson(GroundTruthJson(y.imported), y.imported.name);
  std::string out =
      "| masks | completion | cracker box centre | cracker box size (sorted) | mustard centre | mustard size (sorted) "
      "| size median |\n|---|---|---:|---:|---:|---:|---:|\n";
  for (int source = 0; source < 3; ++source) {
    for (auto completion : {DepthLiftOptions::Completion::kCentral, DepthLiftOptions::Completion::kSupported}) {
      Frame frame = y.imported.frame;
      std::string masks = "dataset (visible, amodal)";
      if (source > 0) {
        const BoxKind kind = source == 1 ? BoxKind::kTight : BoxKind::kLoose;
        frame = FrameWithBoxes(y, YcbvBoxes(y, kind));
        PerceptionOptions p;
        p.segmenter.spec = "rgbd";
        Perception(p).Apply(frame);
        masks = fmt::format("rgbd, {}", KindName(kind));
      }
      const Scene scene = Lift(frame, completion);
      SceneEvalReport report;
      EvaluateScene(gt, &scene, report);
      Finalize(report);
      std::string cells;
      for (int id : {2, 5}) {
        const auto e = std::find_if(report.objects.begin(), report.objects.end(), [&](const ObjectEval& o) { return o.id == id; });
        if (e == report.objects.end() || e->status != "ok") {
          cells += fmt::format(" failed: {} | – |", e == report.objects.end() ? "missing" : e->reason);
          continue;
        }
        cells += fmt::format(" {:.1f} cm | {:.1f} / {:.1f} / {:.1f} % |", kCm * e->center_err_m, 100 * e->size_rel_err.x(),
                             100 * e->size_rel_err.y(), 100 * e->size_rel_err.z());
      }
      out += fmt::format("| {} | {} |{} {:.1f} % |\n", masks, CompletionName(completion), cells,
                         100 * report.size_rel_err.median);
    }
  }
  return out;
}

std::string YcbvProposalTable(const fs::path& src) {
  const Ycbv y = LoadYcbv(src);
  Frame frame = y.imported.frame;
  frame.objects.clear();
  frame.masks.clear();
  frame.amodal_masks.clear();
  const std::vector<ObjectProposal> proposals = ProposeObjects(frame.rgb, frame.depth_m, *frame.camera);
  AdoptProposals(frame, proposals, {});
  Perception(PerceptionOptions{}).Apply(frame);
  const Scene scene = Lift(frame, DepthLiftOptions::Completion::kSupported);
  std::string out = fmt::format("{} objects found. \n\n| object | nearest found centre | recalled (≤ 3 cm) |\n|---|---:|---|\n",
                                proposals.size());
  int recalled = 0;
  for (const GtBox& g : y.imported.boxes) {
    double best = 1e9;
    for (const SceneObject& o : scene.objects)
      if (o.ok) best = std::min(best, (CameraCentre(scene, o) - g.camera_from_box.translation).norm());
    recalled += best <= 0.03;
    out += fmt::format("| {} | {:.1f} cm | {} |\n", g.name, kCm * best, best <= 0.03 ? "yes" : "no");
  }
  out += fmt::format("\nRecall {}/{}.\n", recalled, y.imported.boxes.size());
  return out;
}

std::string SunrgbdTable(const fs::path& src, const fs::path& masks_out) {
  std::vector<ImportedFrame> frames = ImportSunrgbd(src);
  if (!masks_out.empty()) fs::create_directories(masks_out);
  std::string out =
      "| boxes | frames | objects | objects found | sizes n | in [0.5, 2] % | in [0.75, 1.33] % | in [0.9, 1.11] % | "
      "distances n | in [0.5, 2] % | in [0.75, 1.33] % | in [0.9, 1.11] % | all in [0.75, 1.33] % |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  std::string per_object =
      "\n| boxes | frame | object | true size (sorted) | measured size (sorted) | centre error |\n"
      "|---|---|---|---:|---:|---:|\n";
  for (int from_proposals = 0; from_proposals < 2; ++from_proposals) {
    RangeCount sizes, distances;
    int objects = 0, found = 0;
    for (ImportedFrame& f : frames) {
      Frame frame = f.frame;
      frame.masks.clear();
      frame.amodal_masks.clear();
      if (from_proposals) {
        AdoptProposals(frame, ProposeObjects(frame.rgb, frame.depth_m, *frame.camera), {});
      } else {
        for (FrameObject& o : frame.objects)
          for (const GtBox& g : f.boxes)
            if (g.id == o.id) o.box = ProjectedBox(g, *frame.camera);
      }
      Perception(PerceptionOptions{}).Apply(frame);  // rgbd: depth and boxes, no masks
      if (!masks_out.empty()) {
        for (const bool occlusion_free : {false, true}) {
          std::vector<cv::Mat> masks;
          for (const auto& [id, m] : occlusion_free ? frame.amodal_masks : frame.masks) masks.push_back(m);
          WriteRgb(masks_out / fmt::format("{}_{}{}.png", f.name, from_proposals ? "proposals" : "boxes",
                                           occlusion_free ? "_occlusion_free" : ""),
                   DrawNumberedMarks(frame.rgb, masks));
        }
      }
      const Scene scene = Lift(frame, DepthLiftOptions::Completion::kSupported);
      // Each annotated box's object: its own id, or the nearest unused found
      // object whose centre lies in the box.
      std::vector<const SceneObject*> match(f.boxes.size(), nullptr);
      std::vector<bool> used(scene.objects.size(), false);
      for (std::size_t k = 0; k < f.boxes.size(); ++k) {
        const GtBox& g = f.boxes[k];
        double best = 1e9;
        for (std::size_t i = 0; i < scene.objects.size(); ++i) {
          const SceneObject& o = scene.objects[i];
          if (!o.ok || used[i]) continue;
          if (!from_proposals) {
            if (o.id == g.id) match[k] = &o, best = 0;
            continue;
          }
          const Eigen::Vector3d local = g.camera_from_box.Inverse() * CameraCentre(scene, o);
          if ((local.cwiseAbs().array() > 0.5 * g.size_m.array()).any()) continue;
          const double d = local.norm();
          if (d < best) best = d, match[k] = &o;
        }
        if (match[k]) used[match[k] - scene.objects.data()] = true;
      }
      for (std::size_t k = 0; k < f.boxes.size(); ++k) {
        ++objects;
        found += match[k] != nullptr;
        const auto gt = Sorted(f.boxes[k].size_m);
        const auto pred = match[k] ? Sorted(match[k]->size_m) : std::array<double, 3>{};
        per_object += fmt::format(
            "| {} | {} | {} | {:.2f} × {:.2f} × {:.2f} m | {} | {} |\n", from_proposals ? "proposals" : "3D-box projections",
            f.name, f.boxes[k].name, gt[0], gt[1], gt[2],
            match[k] ? fmt::format("{:.2f} × {:.2f} × {:.2f} m", pred[0], pred[1], pred[2]) : std::string("not found"),
            match[k] ? fmt::format("{:.0f} cm", kCm * (CameraCentre(scene, *match[k]) - f.boxes[k].camera_from_box.translation).norm())
                     : std::string("–"));
        for (int a = 0; a < 3; ++a)
          sizes.Add(match[k] ? std::optional<double>(pred[a] / gt[a]) : std::nullopt);
        for (std::size_t l = k + 1; l < f.boxes.size(); ++l) {
          const double truth = (f.boxes[k].camera_from_box.translation - f.boxes[l].camera_from_box.translation).norm();
          if (!match[k] || !match[l]) {
            distances.Add(std::nullopt);
            continue;
          }
          distances.Add((CameraCentre(scene, *match[k]) - CameraCentre(scene, *match[l])).norm() / truth);
        }
      }
    }
    RangeCount all = sizes;
    all.Add(distances);
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {:.1f} |\n",
                       from_proposals ? "proposals (no boxes)" : "3D-box projections, rgbd", frames.size(), objects,
                       found, sizes.Cells(), distances.Cells(), all.n ? 100.0 * all.in133 / all.n : 0.0);
  }
  return out + per_object;
}

}  // namespace spatialpin::real
