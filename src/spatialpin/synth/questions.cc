#include "spatialpin/synth/questions.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "spatialpin/synth/synth_random.h"
#include "spatialpin/util/units.h"

namespace spatialpin::synth {
namespace {

using Phrasings = std::vector<const char*>;

// A pairwise relation "A <rel> B", true when key(A) > key(B).
struct Comparison {
  const char* family;
  const char* category;
  std::function<double(const QaObject&)> key;
  double margin;     // on the key's difference, or its ratio when `ratio`
  bool ratio;
  bool angular;      // only between objects with a meaningful up axis
  bool needs_axes;   // only between objects whose box orientation is known
  Phrasings holds;   // "Is {A} to the left of {B}?"  (true when key(A) > key(B))
  Phrasings reverse; // "Is {A} to the right of {B}?" (true when key(A) < key(B))
  const char* which; // "Which is more to the left, {A} or {B}?" (answer: the larger key)
};

const std::vector<Comparison>& Comparisons() {
  static const std::vector<Comparison> list = {
      {"left_of", "IaOR", [](const QaObject& t) { return -t.center_world.x(); }, kPositionMarginM, false, false, false,
       {"Is {A} to the left of {B}?", "Is {A} on the left side of {B}?", "From the camera's viewpoint, is {A} left of {B}?"},
       {"Is {A} to the right of {B}?", "Is {A} on the right side of {B}?", "From the camera's viewpoint, is {A} right of {B}?"},
       "Which is more to the left, {A} or {B}?"},
      {"behind", "IaOR", [](const QaObject& t) { return t.center_world.y(); }, kPositionMarginM, false, false, false,
       {"Is {A} behind {B}?", "Is {A} further back than {B}?", "Is {A} farther away than {B}?"},
       {"Is {A} in front of {B}?", "Is {A} closer to the front than {B}?", "Is {A} nearer than {B}?"},
       "Which is farther away, {A} or {B}?"},
      {"above", "IaOR", [](const QaObject& t) { return t.center_world.z(); }, kPositionMarginM, false, false, false,
       {"Is {A} above {B}?", "Is {A} higher than {B}?", "Is {A} positioned higher than {B}?"},
       {"Is {A} below {B}?", "Is {A} lower than {B}?", "Is {A} positioned lower than {B}?"},
       "Which is higher, {A} or {B}?"},
      {"bigger", "IaOR", [](const QaObject& t) { return t.volume_m3; }, kVolumeRatioMargin, true, false, false,
       {"Is {A} bigger than {B}?", "Is {A} larger than {B}?", "Does {A} take up more space than {B}?"},
       {"Is {A} smaller than {B}?", "Is {A} less bulky than {B}?", "Does {A} take up less space than {B}?"},
       "Which is bigger, {A} or {B}?"},
      {"taller", "IaOR", [](const QaObject& t) { return t.top_height_m; }, kPositionMarginM, false, false, true,
       {"Is {A} taller than {B}?", "Does {A} reach higher above the table than {B}?"},
       {"Is {A} shorter than {B}?", "Does {A} stay lower above the table than {B}?"},
       "Which is taller, {A} or {B}?"},
      {"wider", "IaOR", [](const QaObject& t) { return t.size_m.x(); }, kPositionMarginM, false, false, true,
       {"Is {A} wider than {B}?", "Is {A} broader than {B}?"},
       {"Is {A} narrower than {B}?", "Is {A} thinner than {B}?"},
       "Which is wider, {A} or {B}?"},
      {"more_tilted", "IaAD", [](const QaObject& t) { return t.tilt_rad * kRadToDeg; }, kAngleMarginDeg, false, true,
       true,
       {"Is {A} more tilted than {B}?", "Is {A} more inclined than {B}?", "Is {A} leaning more than {B}?"},
       {"Is {A} straighter than {B}?", "Is {A} less tilted than {B}?", "Is {A} more upright than {B}?"},
       "Which is more tilted, {A} or {B}?"},
  };
  return list;
}

const Phrasings kDistance = {"How far apart are {A} and {B}?", "What is the distance between {A} and {B}?",
                             "Measure the distance from {A} to {B}.", "How far is {A} from {B}?"};
const Phrasings kAngleBetween = {"What is the relative angle between {A} and {B}?",
                                 "Measure the angle between {A} and {B}.",
                                 "Measure the angular deviation of {A} and {B} along the vertical axis."};
const Phrasings kWidth = {"How wide is {A}?", "Measure the width of {A}.", "What is the width of {A}?"};
const Phrasings kDepth = {"How deep is {A}?", "Measure the depth of {A}.", "What is the depth of {A}?"};
const Phrasings kHeight = {"How tall is {A}?", "Measure the height of {A}.", "What is the height of {A}?"};
const Phrasings kTilted = {"Is {A} tilted?", "Is {A} inclined?", "Is {A} leaning?"};
const Phrasings kUpright = {"Is {A} upright?", "Is {A} standing straight?"};
const Phrasings kTiltAngle = {"What is the inclination angle of {A} along the vertical axis?",
                              "How many degrees is {A} tilted from the vertical?",
                              "Measure the tilt of {A} relative to the vertical."};

class QuestionList {
 public:
  QuestionList(const std::string& scene_name, const std::vector<QaObject>& objects, uint64_t seed)
      : scene_name_(scene_name), objects_(objects), rng_(seed) {}

  const char* Pick(const Phrasings& p) { return p[rng_.Int(0, static_cast<int>(p.size()) - 1)]; }
  // The yes/no answer the next yes/no question should have: alternating.
  bool NextYes() { return yes_next_ = !yes_next_; }
  SynthRng& rng() { return rng_; }

  // `indices` into the object list, in the order the phrasing names them.
  void Add(const char* category, const char* family, bool quantitative, const char* phrasing,
           const std::vector<int>& indices, nlohmann::json answer) {
    const auto name = [&](int k) { return "the " + objects_[k].name; };
    const std::string text = fmt::format(fmt::runtime(phrasing), fmt::arg("A", name(indices[0])),
                                         fmt::arg("B", indices.size() > 1 ? name(indices[1]) : std::string()));
    std::vector<int> ids;
    std::string confidence;
    for (int k : indices) {
      ids.push_back(objects_[k].id);
      if (objects_[k].confidence != "exact") confidence = objects_[k].confidence;
    }
    nlohmann::json q = {{"id", fmt::format("{}/{}", scene_name_, out_.size())},
                        {"frames", {scene_name_}},
                        {"category", category},
                        {"kind", quantitative ? "quantitative" : "qualitative"},
                        {"template", family},
                        {"question", text},
                        {"objects", ids},
                        {"answer", std::move(answer)}};
    if (!confidence.empty()) q["confidence"] = confidence;
    out_.push_back(std::move(q));
  }
  std::vector<nlohmann::json> Take() { return std::move(out_); }

 private:
  const std::string& scene_name_;
  const std::vector<QaObject>& objects_;
  SynthRng rng_;
  bool yes_next_ = false;
  std::vector<nlohmann::json> out_;
};

nlohmann::json YesNo(bool v) { return {{"type", "yes_no"}, {"value", v}}; }
nlohmann::json Number(double v, const char* unit) { return {{"type", "number"}, {"value", v}, {"unit", unit}}; }

bool ClearMargin(const Comparison& c, double a, double b) {
  if (c.ratio) return a > 0 && b > 0 && std::max(a, b) / std::min(a, b) > c.margin;
  return std::abs(a - b) > c.margin;
}

}  // namespace

std::vector<QaObject> QaObjects(const SynthScene& scene, const std::vector<ObjectTruth>& truth) {
  std::vector<QaObject> out;
  for (size_t k = 0; k < truth.size(); ++k) {
    const ObjectTruth& t = truth[k];
    const SynthObject& o = scene.objects[k];
    out.push_back({.id = t.id,
                   .name = o.name,
                   .center_world = t.center_world,
                   .axes_world = t.axes_world,
                   .size_m = t.size_m,
                   .tilt_rad = t.tilt_rad,
                   .volume_m3 = t.volume_m3,
                   .top_height_m = t.top_height_m,
                   .has_up_axis = o.shape != Shape::kSphere && o.placement != Placement::kLying});
  }
  return out;
}

std::vector<nlohmann::json> GenerateQuestions(const std::string& scene_name, const std::vector<QaObject>& objects,
                                              uint64_t seed) {
  QuestionList q(scene_name, objects, seed);
  const auto has_up_axis = [&](int k) { return objects[k].has_up_axis && objects[k].axes_known; };
  const int n = static_cast<int>(objects.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (const Comparison& c : Comparisons()) {
        if (c.angular && !(has_up_axis(i) && has_up_axis(j))) continue;
        if (c.needs_axes && !(objects[i].axes_known && objects[j].axes_known)) continue;
        const double ki = c.key(objects[i]), kj = c.key(objects[j]);
        if (!ClearMargin(c, ki, kj)) continue;
        if (q.rng().Chance(0.2)) {
          const bool flip = q.rng().Chance(0.5);
          q.Add(c.category, c.family, false, c.which, flip ? std::vector{j, i} : std::vector{i, j},
                {{"type", "object"}, {"value", ki > kj ? objects[i].id : objects[j].id}});
          continue;
        }
        // Pick the phrasing at random, then the order that gives the wanted answer.
        const bool want = q.NextYes();
        const bool reverse = q.rng().Chance(0.5);
        const bool i_first = (ki > kj) == (want != reverse);
        const std::vector<int> ids = i_first ? std::vector{i, j} : std::vector{j, i};
        q.Add(c.category, c.family, false, q.Pick(reverse ? c.reverse : c.holds), ids, YesNo(want));
      }
      q.Add("IaOR", "distance", true, q.Pick(kDistance), {i, j},
            Number((objects[i].center_world - objects[j].center_world).norm(), "m"));
      if (has_up_axis(i) && has_up_axis(j)) {
        const double cosine = std::clamp(objects[i].axes_world.col(2).dot(objects[j].axes_world.col(2)), -1.0, 1.0);
        const double angle_deg = std::acos(cosine) * kRadToDeg;
        if (angle_deg > kTiltedAboveDeg)
          q.Add("IaAD", "angle_between", true, q.Pick(kAngleBetween), {i, j}, Number(angle_deg, "deg"));
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!objects[i].axes_known) continue;
    q.Add("IaOR", "width_of", true, q.Pick(kWidth), {i}, Number(objects[i].size_m.x(), "m"));
    q.Add("IaOR", "depth_of", true, q.Pick(kDepth), {i}, Number(objects[i].size_m.y(), "m"));
    q.Add("IaOR", "height_of", true, q.Pick(kHeight), {i}, Number(objects[i].size_m.z(), "m"));
    if (!has_up_axis(i)) continue;
    const double tilt_deg = objects[i].tilt_rad * kRadToDeg;
    if (tilt_deg < kUprightBelowDeg || tilt_deg > kTiltedAboveDeg) {
      const bool want = q.NextYes(), tilted = tilt_deg > kTiltedDeg;
      q.Add("IaAD", "is_tilted", false, q.Pick(want == tilted ? kTilted : kUpright), {i}, YesNo(want));
    }
    if (tilt_deg > kTiltedAboveDeg) q.Add("IaAD", "tilt_angle", true, q.Pick(kTiltAngle), {i}, Number(tilt_deg, "deg"));
  }
  return q.Take();
}

}  // namespace spatialpin::synth
