#include "spatialpin/eval/scene_eval/scene_eval.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>

#include "spatialpin/geometry/rigid3_json.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/scene/scene_json.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

namespace fs = std::filesystem;

namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

// The 24 proper rotations that permute and sign the coordinate axes.
const std::vector<Eigen::Matrix3d>& AxisPermutations() {
  static const std::vector<Eigen::Matrix3d> all = [] {
    std::vector<Eigen::Matrix3d> out;
    std::array<int, 3> perm = {0, 1, 2};
    do {
      for (int signs = 0; signs < 8; ++signs) {
        Eigen::Matrix3d p = Eigen::Matrix3d::Zero();
        for (int c = 0; c < 3; ++c) p(perm[c], c) = (signs >> c) & 1 ? -1.0 : 1.0;
        if (p.determinant() > 0) out.push_back(p);
      }
    } while (std::next_permutation(perm.begin(), perm.end()));
    return out;
  }();
  return all;
}

double RotationAngle(const Eigen::Matrix3d& r) {
  return std::acos(std::clamp((r.trace() - 1.0) / 2.0, -1.0, 1.0));
}

Eigen::Vector3d SortedDescending(const Eigen::Vector3d& v) {
  Eigen::Vector3d s = v.cwiseAbs();
  std::sort(s.data(), s.data() + 3, std::greater<double>());
  return s;
}

bool IsRound(const std::string& shape) { return shape == "cylinder" || shape == "cone" || shape == "mug"; }

std::optional<Rigid3> WorldFromCamera(const JsonAt& j) {
  const auto w = j.Find("world_from_camera");
  if (!w) return std::nullopt;
  if (w->value().is_object()) return RigidFromJson((*w)["matrix"]);
  return RigidFromJson(*w);
}

GtObject GtObjectFromJson(const JsonAt& j, const std::optional<Rigid3>& world_from_camera) {
  GtObject o;
  o.id = j["id"].Int();
  if (auto n = j.Find("name")) o.name = n->String();
  if (auto s = j.Find("shape")) o.shape = s->String();
  std::optional<Rigid3> camera_from_object;
  if (auto m = j.Find("camera_from_object")) {
    camera_from_object = RigidFromJson(*m);
  } else if (auto wm = j.Find("world_from_object"); wm && world_from_camera) {
    camera_from_object = world_from_camera->Inverse() * RigidFromJson(*wm);
  }
  if (auto c = j.Find("center_camera")) {
    o.center_camera = c->Vec3();
  } else if (camera_from_object) {
    o.center_camera = camera_from_object->translation;
  } else if (auto cw = j.Find("center_world"); cw && world_from_camera) {
    o.center_camera = world_from_camera->Inverse() * cw->Vec3();
  } else {
    j.Fail("has no position: give center_camera, camera_from_object, or world_from_object/center_world with a "
           "top-level world_from_camera");
  }
  if (camera_from_object) {
    o.camera_from_object_rotation = camera_from_object->RotationMatrix();
  } else if (auto axes = j.Find("axes"); axes && world_from_camera) {
    Eigen::Matrix3d r;
    r << (*axes)["x"].Vec3(), (*axes)["y"].Vec3(), (*axes)["z"].Vec3();
    if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3)
      axes->Fail("must hold three orthonormal unit vectors");
    if (r.determinant() < 0) r.col(2) = -r.col(2);  // lines, not signs, matter
    o.camera_from_object_rotation = world_from_camera->Inverse().RotationMatrix() * r;
  }
  const JsonAt size = j["size_m"];
  o.size_m = size.Vec3();
  if ((o.size_m.array() <= 0).any()) size.Fail("must be three positive extents in metres");
  if (auto t = j.Find("tilt_from_vertical_deg")) o.tilt_deg = t->Number();
  return o;
}

ObjectEval Missing(const std::string& scene, const GtObject& g, const std::string& reason) {
  ObjectEval e;
  e.scene = scene;
  e.id = g.id;
  e.name = g.name;
  e.shape = g.shape;
  e.status = "missing";
  e.reason = reason;
  return e;
}

nlohmann::json StatJson(const Stat& s) {
  return {{"count", s.count}, {"median", s.median}, {"p90", s.p90}, {"mean", s.mean}};
}

std::string Opt(const std::optional<double>& v, int width, int decimals) {
  return v ? fmt::format("{:>{}.{}f}", *v, width, decimals) : fmt::format("{:>{}}", "-", width);
}

}  // namespace

// Accepted ground truth (first match wins per quantity):
//   name       "scene", else the file's folder name
//   position   center_camera | camera_from_object translation | world_from_camera^-1 * center_world
//   rotation   camera_from_object | world_from_camera^-1 * world_from_object | world_from_camera^-1 * axes
//   shape      "shape" (box when absent), size "size_m" (required), tilt "tilt_from_vertical_deg"
// "world_from_camera" is a 4x4 or {"matrix": 4x4}.
GtScene GroundTruthFromJson(const nlohmann::json& doc, const std::string& what) {
  const JsonAt j(doc, what);
  if (!doc.is_object()) j.Fail("is not ground truth (expected a JSON object)");
  if (auto s = j.Find("schema"); s && s->value().is_string() && s->String() == kSceneSchema)
    s->Fail("says this is a prediction (spatialpin-scene/1), not ground truth; were --gt and --pred swapped?");
  GtScene gt;
  if (auto n = j.Find("scene")) gt.name = n->String();
  const std::optional<Rigid3> world_from_camera = WorldFromCamera(j);
  const JsonAt objects = j["objects"];
  std::set<int> ids;
  for (std::size_t i = 0; i < objects.ArraySize(); ++i) {
    GtObject o = GtObjectFromJson(objects[i], world_from_camera);
    if (!ids.insert(o.id).second) objects[i]["id"].Fail(fmt::format("repeats object id {}", o.id));
    gt.objects.push_back(std::move(o));
  }
  return gt;
}

GtScene ReadGroundTruth(const fs::path& path) {
  GtScene gt = GroundTruthFromJson(ReadJsonFile(path), path.string());
  if (gt.name.empty()) gt.name = fs::absolute(path).parent_path().filename().string();
  return gt;
}

Stat Summarize(std::vector<double> v) {
  Stat s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto quantile = [&](double q) {
    const double pos = q * (v.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (pos - lo) * (v[hi] - v[lo]);
  };
  s.median = quantile(0.5);
  s.p90 = quantile(0.9);
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / v.size();
  return s;
}

std::optional<double> AxisErrorDeg(const Eigen::Matrix3d& gt, const Eigen::Matrix3d& pred, const std::string& shape) {
  if (shape == "sphere") return std::nullopt;
  if (IsRound(shape)) {
    double cos_best = 0;  // the predicted axis line closest to the symmetry axis
    for (int k = 0; k < 3; ++k) cos_best = std::max(cos_best, std::abs(gt.col(2).dot(pred.col(k))));
    return std::acos(std::min(cos_best, 1.0)) * kDegPerRad;
  }
  double best = M_PI;
  for (const Eigen::Matrix3d& p : AxisPermutations()) best = std::min(best, RotationAngle(gt.transpose() * pred * p));
  return best * kDegPerRad;
}

void EvaluateScene(const GtScene& gt, const Scene* pred, SceneEvalReport& report) {
  report.scenes.push_back(gt.name);
  if (!pred) report.scenes_without_prediction.push_back(gt.name);
  const Rigid3 camera_from_world = pred ? pred->world_from_camera.Inverse() : Rigid3();
  for (const GtObject& g : gt.objects) {
    const SceneObject* p = pred ? pred->Find(g.id) : nullptr;
    if (!p) {
      report.objects.push_back(Missing(gt.name, g, pred ? "no object with this id in the prediction"
                                                        : "the scene has no prediction"));
      continue;
    }
    ObjectEval e;
    e.scene = gt.name;
    e.id = g.id;
    e.name = g.name.empty() ? p->name : g.name;
    e.shape = g.shape;
    if (!p->ok) {
      e.status = "failed";
      e.reason = p->failure_reason;
      report.objects.push_back(e);
      continue;
    }
    e.status = "ok";
    const Rigid3 camera_from_object = camera_from_world * p->world_from_object;
    e.center_err_m = (camera_from_object.translation - g.center_camera).norm();
    const Eigen::Vector3d ps = SortedDescending(p->size_m), gs = SortedDescending(g.size_m);
    e.size_rel_err = (ps - gs).cwiseAbs().cwiseQuotient(gs);
    e.size_rel_err_mean = e.size_rel_err.mean();
    if (g.camera_from_object_rotation)
      e.axis_err_deg = AxisErrorDeg(*g.camera_from_object_rotation, camera_from_object.RotationMatrix(), g.shape);
    if (g.tilt_deg && g.shape != "sphere") e.tilt_err_deg = std::abs(p->tilt_rad * kDegPerRad - *g.tilt_deg);
    report.objects.push_back(e);
  }
  if (pred) {
    for (const SceneObject& o : pred->objects) {
      const bool known = std::any_of(gt.objects.begin(), gt.objects.end(), [&](const GtObject& g) { return g.id == o.id; });
      if (!known) ++report.extra;
    }
  }
}

void Finalize(SceneEvalReport& r) {
  r.gt_objects = static_cast<int>(r.objects.size());
  r.ok = r.failed = r.missing = 0;
  std::vector<double> centre, size, axis, tilt;
  for (const ObjectEval& e : r.objects) {
    if (e.status == "failed") ++r.failed;
    if (e.status == "missing") ++r.missing;
    if (e.status != "ok") continue;
    ++r.ok;
    centre.push_back(e.center_err_m);
    for (int k = 0; k < 3; ++k) size.push_back(e.size_rel_err[k]);
    if (e.axis_err_deg) axis.push_back(*e.axis_err_deg);
    if (e.tilt_err_deg) tilt.push_back(*e.tilt_err_deg);
  }
  r.center_err_m = Summarize(centre);
  r.size_rel_err = Summarize(size);
  r.axis_err_deg = Summarize(axis);
  r.tilt_err_deg = Summarize(tilt);
}

SceneEvalReport EvaluateScenePairs(const std::vector<std::pair<fs::path, fs::path>>& pairs) {
  SceneEvalReport report;
  for (const auto& [gt_path, pred_path] : pairs) {
    const GtScene gt = ReadGroundTruth(gt_path);
    if (fs::exists(pred_path)) {
      const Scene pred = ReadSceneJson(pred_path);
      EvaluateScene(gt, &pred, report);
    } else {
      EvaluateScene(gt, nullptr, report);
    }
  }
  Finalize(report);
  return report;
}

std::vector<std::pair<fs::path, fs::path>> PairSceneDirs(const fs::path& gt_dir, const fs::path& pred_dir) {
  if (!fs::is_directory(gt_dir)) throw Error(fmt::format("{}: not a folder", gt_dir.string()));
  if (!fs::is_directory(pred_dir)) throw Error(fmt::format("{}: not a folder", pred_dir.string()));
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(gt_dir))
    if (entry.is_directory() && fs::exists(entry.path() / "gt.json")) names.push_back(entry.path().filename().string());
  if (names.empty()) throw Error(fmt::format("{}: no scene folder with a gt.json", gt_dir.string()));
  std::sort(names.begin(), names.end());
  std::vector<std::pair<fs::path, fs::path>> pairs;
  for (const std::string& n : names) pairs.emplace_back(gt_dir / n / "gt.json", pred_dir / n / "scene.json");
  return pairs;
}

nlohmann::json ReportToJson(const SceneEvalReport& r) {
  nlohmann::json objects = nlohmann::json::array();
  for (const ObjectEval& e : r.objects) {
    nlohmann::json o = {{"scene", e.scene}, {"id", e.id}, {"name", e.name}, {"shape", e.shape}, {"status", e.status}};
    if (!e.reason.empty()) o["reason"] = e.reason;
    if (e.status == "ok") {
      o["center_err_m"] = e.center_err_m;
      o["size_rel_err_sorted"] = {e.size_rel_err[0], e.size_rel_err[1], e.size_rel_err[2]};
      o["size_rel_err_mean"] = e.size_rel_err_mean;
      o["axis_err_deg"] = e.axis_err_deg ? nlohmann::json(*e.axis_err_deg) : nlohmann::json(nullptr);
      o["tilt_err_deg"] = e.tilt_err_deg ? nlohmann::json(*e.tilt_err_deg) : nlohmann::json(nullptr);
    }
    objects.push_back(o);
  }
  return {{"schema", "spatialpin-scene-eval/1"},
          {"scenes", r.scenes},
          {"scenes_without_prediction", r.scenes_without_prediction},
          {"counts",
           {{"gt_objects", r.gt_objects}, {"ok", r.ok}, {"failed", r.failed}, {"missing", r.missing}, {"extra", r.extra}}},
          {"summary",
           {{"center_err_m", StatJson(r.center_err_m)},
            {"size_rel_err", StatJson(r.size_rel_err)},
            {"axis_err_deg", StatJson(r.axis_err_deg)},
            {"tilt_err_deg", StatJson(r.tilt_err_deg)}}},
          {"objects", objects}};
}

std::string ReportToText(const SceneEvalReport& r) {
  std::string t = fmt::format("{:<14} {:>4}  {:<18} {:<9} {:<8} {:>9}  {:>20}  {:>8}  {:>8}\n", "scene", "id", "name",
                              "shape", "status", "centre cm", "size err % (sorted)", "axis deg", "tilt deg");
  for (const ObjectEval& e : r.objects) {
    t += fmt::format("{:<14} {:>4}  {:<18} {:<9} {:<8} ", e.scene, e.id, e.name.substr(0, 18), e.shape, e.status);
    if (e.status != "ok") {
      t += e.reason + "\n";
      continue;
    }
    t += fmt::format("{:>9.2f}  {:>20}  {}  {}\n", 100 * e.center_err_m,
                     fmt::format("{:.1f} / {:.1f} / {:.1f}", 100 * e.size_rel_err[0], 100 * e.size_rel_err[1],
                                 100 * e.size_rel_err[2]),
                     Opt(e.axis_err_deg, 8, 2), Opt(e.tilt_err_deg, 8, 2));
  }
  t += fmt::format("\n{} GT objects in {} scene(s): {} ok, {} failed, {} missing; {} extra predicted\n", r.gt_objects,
                   r.scenes.size(), r.ok, r.failed, r.missing, r.extra);
  if (!r.scenes_without_prediction.empty()) {
    t += "scenes without a prediction:";
    for (const std::string& s : r.scenes_without_prediction) t += " " + s;
    t += "\n";
  }
  t += fmt::format("{:<22} {:>8} {:>8} {:>8} {:>5}\n", "pooled over ok objects", "median", "p90", "mean", "n");
  auto row = [&](const char* label, const Stat& s, double scale) {
    t += fmt::format("{:<22} {:>8.2f} {:>8.2f} {:>8.2f} {:>5}\n", label, scale * s.median, scale * s.p90,
                     scale * s.mean, s.count);
  };
  row("centre error (cm)", r.center_err_m, 100);
  row("size error (%)", r.size_rel_err, 100);
  row("axis error (deg)", r.axis_err_deg, 1);
  row("tilt error (deg)", r.tilt_err_deg, 1);
  return t;
}

}  // namespace spatialpin
