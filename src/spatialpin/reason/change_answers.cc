#include "spatialpin/reason/change_answers.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "spatialpin/geometry/heading.h"
#include "spatialpin/reason/change_question.h"
#include "spatialpin/util/units.h"

namespace spatialpin {
namespace {

constexpr double kDistanceChangeM = 0.01;  // smaller changes of a pair's distance count as "unchanged"


// One decimal, and two significant digits below 1: a 0.22-degree change is not "0.2" (10 % off) or "0.0".
std::string Figure(double v) {
  const double a = std::abs(v);
  const int decimals = a >= 1 || a == 0 ? 1 : std::min(4, 1 - static_cast<int>(std::floor(std::log10(a))));
  return fmt::format("{:.{}f}", v, decimals);
}
std::string CmFigure(double m) { return Figure(m * 100) + " cm"; }
std::string DegFigure(double rad) { return Figure(rad * kRadToDeg) + " deg"; }
std::string VecCm(const Eigen::Vector3d& v) {
  return fmt::format("(x {:+.1f}, y {:+.1f}, z {:+.1f}) cm", v.x() * 100, v.y() * 100, v.z() * 100);
}
std::string Turn(double yaw) { return yaw > 0 ? "counter-clockwise" : "clockwise"; }

ChangeAnswer YesNo(bool v, std::string evidence) {
  ChangeAnswer a;
  a.answered = true;
  a.type = "yes_no";
  a.yes = v;
  a.text = v ? "yes" : "no";
  a.evidence = std::move(evidence);
  return a;
}

ChangeAnswer Number(double v, const char* unit, std::string evidence) {
  ChangeAnswer a;
  a.answered = true;
  a.type = "number";
  a.number = v;
  a.unit = unit;
  a.text = std::string(unit) == "m" ? CmFigure(v) : DegFigure(v);
  a.evidence = std::move(evidence);
  return a;
}

ChangeAnswer Text(std::string text, std::string evidence) {
  ChangeAnswer a;
  a.answered = true;
  a.type = "text";
  a.text = std::move(text);
  a.evidence = std::move(evidence);
  return a;
}

ChangeAnswer NotAnswered(std::string why) {
  ChangeAnswer a;
  a.type = "none";
  a.text = "not a change template question: needs a VLM";
  a.evidence = std::move(why);
  return a;
}

std::string Describe(const std::string& name) { return "the " + NormalizeObjectName(name); }

// The direction words of a translation (world A: x right, y away, z up),
// strongest first, for components above `min_m`.
std::string Directions(const Eigen::Vector3d& t, double min_m) {
  std::vector<std::pair<double, std::string>> parts;
  if (std::abs(t.x()) > min_m) parts.push_back({std::abs(t.x()), t.x() > 0 ? "right" : "left"});
  if (std::abs(t.y()) > min_m) parts.push_back({std::abs(t.y()), t.y() > 0 ? "farther away" : "closer"});
  if (std::abs(t.z()) > min_m) parts.push_back({std::abs(t.z()), t.z() > 0 ? "up" : "down"});
  std::sort(parts.rbegin(), parts.rend());
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : " and ") + p.second;
  return out.empty() ? "nowhere (it stayed in place)" : out;
}

using Q = ChangeQuestion;
constexpr double kMinMoveM = 0.02;
constexpr double kMinTurnRad = 5 / kRadToDeg;
constexpr double kMinTiltRad = 5 / kRadToDeg;
constexpr double kMinShotAngleRad = 3 / kRadToDeg;
const char* const kAxisLetters[] = {"W", "D", "H"};

// A signed change asked as yes/no or as a number: with a wanted sign only
// the part in that sense counts (a move to the left is 0 cm to the right).
ChangeAnswer Signed(const Q& q, double change, double threshold, const char* unit, std::string evidence) {
  if (q.form == Q::Form::kYesNo) {
    if (q.comparison > 0 || q.sign > 0) return YesNo(change > threshold, std::move(evidence));
    if (q.comparison < 0 || q.sign < 0) return YesNo(change < -threshold, std::move(evidence));
    return YesNo(std::abs(change) > threshold, std::move(evidence));
  }
  const int wanted = q.sign != 0 ? q.sign : q.comparison;
  if (wanted != 0 && q.quantity != Q::Quantity::kDistance && q.quantity != Q::Quantity::kAngleBetween)
    return Number(std::max(0.0, wanted * change), unit, std::move(evidence));
  return Number(std::abs(change), unit, std::move(evidence));
}

ChangeAnswer Value(const Q& q, double value, double threshold, const char* unit, std::string evidence) {
  if (q.form == Q::Form::kYesNo) return YesNo(value > threshold, std::move(evidence));
  return Number(value, unit, std::move(evidence));
}

ChangeAnswer ObjectPosition(const ObjectChange& o, const Q& q) {
  const Eigen::Vector3d t = q.apparent ? o.apparent_translation_m : o.translation_m;
  const std::string evidence = fmt::format("{} moved {} {}{}", Describe(o.name), CmFigure(t.norm()), VecCm(t),
                                           q.apparent ? " as the images show it (camera change kept)" : "");
  switch (q.form) {
    case Q::Form::kDirection:
      return Text(Directions(t, kMinMoveM), evidence);
    case Q::Form::kDescribe:
      return Text(fmt::format("{}, {} in all", Directions(t, kMinMoveM), CmFigure(t.norm())), evidence);
    case Q::Form::kAxis: {
      int axis = 0;
      t.cwiseAbs().maxCoeff(&axis);
      return Text(std::string("along ") + "xyz"[axis], evidence);
    }
    default:
      break;
  }
  switch (q.component) {
    case Q::Component::kVertical:
      return Value(q, std::abs(t.z()), kMinMoveM, "m", evidence);
    case Q::Component::kHorizontal:
      return Value(q, t.head<2>().norm(), kMinMoveM, "m", evidence);
    case Q::Component::kAlongAxis:
      return Signed(q, t(q.world_axis), kMinMoveM, "m", evidence);
    case Q::Component::kTotal:
      break;
  }
  return Value(q, t.norm(), kMinMoveM, "m", evidence);
}

double OwnTurn(const ObjectChange& o, int axis, bool apparent) {
  if (axis == 2 || axis < 0) return std::abs(apparent ? o.apparent_yaw_rad : o.yaw_rad);
  return TurnAboutOwnAxis(o.axes_a, o.axes_b, axis);
}

ChangeAnswer ObjectRotation(const ObjectChange& o, const Q& q) {
  const double yaw = q.apparent ? o.apparent_yaw_rad : o.yaw_rad;
  const std::string evidence = fmt::format(
      "{} turned {} {} about the vertical (seen from above; known modulo {:.0f} deg by its box), {} about its own W "
      "axis, {} about its own D axis",
      Describe(o.name), DegFigure(std::abs(yaw)), Turn(yaw), o.yaw_period_rad * kRadToDeg, DegFigure(OwnTurn(o, 0, false)),
      DegFigure(OwnTurn(o, 1, false)));
  if (q.form == Q::Form::kDirection)
    return Text(std::abs(yaw) > kMinTurnRad ? Turn(yaw) : "it did not rotate", evidence);
  if (q.form == Q::Form::kAxis) {
    int best = 2;
    for (int k = 0; k < 3; ++k)
      if (OwnTurn(o, k, q.apparent) > OwnTurn(o, best, q.apparent)) best = k;
    return Text(OwnTurn(o, best, q.apparent) > kMinTurnRad ? kAxisLetters[best] : "none: it did not rotate", evidence);
  }
  if (q.sense != 0) {  // about the vertical, in one sense
    if (q.form == Q::Form::kYesNo) return YesNo(q.sense * yaw > kMinTurnRad, evidence);
    return Number(std::max(0.0, q.sense * yaw), "rad", evidence);
  }
  return Value(q, OwnTurn(o, q.own_axis, q.apparent), kMinTurnRad, "rad", evidence);
}

ChangeAnswer ObjectTilt(const ObjectChange& o, const Q& q) {
  std::string evidence = fmt::format("{} was inclined {} from the vertical, then {} (change {:+.1f} deg)",
                                     Describe(o.name), DegFigure(o.tilt_a_rad), DegFigure(o.tilt_b_rad), o.TiltChange() * kRadToDeg);
  if (q.world_axis >= 0 && q.world_axis < 2) {
    const double a = LeanAlong(o.axes_a.col(2), q.world_axis), b = LeanAlong(o.axes_b.col(2), q.world_axis);
    evidence += fmt::format("; leaning {} {} towards {}, then {}", q.world_axis == 0 ? "left-right" : "front-back",
                            DegFigure(a), q.world_axis == 0 ? "the right" : "the back", DegFigure(b));
    if (q.when == Q::When::kFirst) return Number(std::abs(a), "rad", evidence);
    if (q.when == Q::When::kSecond) return Number(std::abs(b), "rad", evidence);
    Q signed_q = q;
    if (signed_q.sign == 0) signed_q.sign = q.comparison;
    return Signed(signed_q, b - a, kMinTiltRad, "rad", evidence);
  }
  if (q.when == Q::When::kFirst) return Value(q, o.tilt_a_rad, kMinTiltRad, "rad", evidence);
  if (q.when == Q::When::kSecond) return Value(q, o.tilt_b_rad, kMinTiltRad, "rad", evidence);
  return Signed(q, o.TiltChange(), kMinTiltRad, "rad", evidence);
}

// Yes/no, numbers and texts about one object.
ChangeAnswer AboutObject(const ObjectChange& o, const Q& q) {
  switch (q.quantity) {
    case Q::Quantity::kRotation:
      return ObjectRotation(o, q);
    case Q::Quantity::kTilt:
      return ObjectTilt(o, q);
    default:
      return ObjectPosition(o, q);
  }
}

double AngleBetweenUp(const Eigen::Matrix3d& x, const Eigen::Matrix3d& y) {
  return std::acos(std::clamp(x.col(2).dot(y.col(2)), -1.0, 1.0));
}

ChangeAnswer AboutPair(const SceneChange& change, const ObjectChange& x, const ObjectChange& y, const Q& q) {
  if (q.quantity == Q::Quantity::kRelativeMotion) {
    const Eigen::Vector3d t = x.translation_m - y.translation_m;
    const std::string evidence = fmt::format("{} moved {}, {} moved {}: {} relative to it", Describe(x.name),
                                             VecCm(x.translation_m), Describe(y.name), VecCm(y.translation_m), VecCm(t));
    if (q.form == Q::Form::kDirection || q.form == Q::Form::kDescribe)
      return Text(fmt::format("{}, {} in all", Directions(t, kMinMoveM), CmFigure(t.norm())), evidence);
    return Value(q, t.norm(), kMinMoveM, "m", evidence);
  }
  if (q.quantity == Q::Quantity::kAngleBetween) {
    const double a = AngleBetweenUp(x.axes_a, y.axes_a), b = AngleBetweenUp(x.axes_b, y.axes_b);
    const std::string evidence = fmt::format("the H axes of {} and {} were {} apart, then {}", Describe(x.name),
                                             Describe(y.name), DegFigure(a), DegFigure(b));
    if (q.when == Q::When::kFirst) return Number(a, "rad", evidence);
    if (q.when == Q::When::kSecond) return Number(b, "rad", evidence);
    return Signed(q, b - a, kMinTiltRad, "rad", evidence);
  }
  const PairChange* p = nullptr;
  for (const auto& pc : change.pairs)
    if ((pc.id_a1 == x.id_a && pc.id_a2 == y.id_a) || (pc.id_a1 == y.id_a && pc.id_a2 == x.id_a)) p = &pc;
  if (!p) return NotAnswered("no distance between these two objects");
  const std::string evidence = fmt::format("the distance between {} and {} went from {} to {} ({:+.1f} cm)",
                                           Describe(x.name), Describe(y.name), CmFigure(p->distance_a_m),
                                           CmFigure(p->distance_b_m), (p->distance_b_m - p->distance_a_m) * 100);
  if (q.when == Q::When::kFirst) return Number(p->distance_a_m, "m", evidence);
  if (q.when == Q::When::kSecond) return Number(p->distance_b_m, "m", evidence);
  return Signed(q, p->distance_b_m - p->distance_a_m, kDistanceChangeM, "m", evidence);
}

// Counts, lists and "which moved the most" over every object of both images:
// the question's predicate asked of each object in turn.
ChangeAnswer AboutScene(const SceneChange& change, const Q& q) {
  if (change.objects.empty()) return NotAnswered("no object is in both images");
  if (q.form == Q::Form::kMost) {
    const auto key = [&](const ObjectChange& o) {
      return q.quantity == Q::Quantity::kRotation ? std::abs(o.yaw_rad)
             : q.quantity == Q::Quantity::kTilt   ? std::abs(o.TiltChange())
                                                  : o.Distance();
    };
    const auto most = std::max_element(change.objects.begin(), change.objects.end(),
                                       [&](const ObjectChange& x, const ObjectChange& y) { return key(x) < key(y); });
    ChangeAnswer a;
    a.answered = true;
    a.type = "object";
    a.object_id = most->id_a;
    a.text = Describe(most->name);
    for (const auto& o : change.objects)
      a.evidence += fmt::format("{}{}: {}", a.evidence.empty() ? "" : "; ", Describe(o.name), AboutObject(o, q).evidence);
    return a;
  }
  Q each = q;
  each.form = Q::Form::kYesNo;
  ChangeAnswer a;
  a.answered = true;
  std::vector<std::string> names;
  for (const auto& o : change.objects) {
    const ChangeAnswer one = AboutObject(o, each);
    a.evidence += (a.evidence.empty() ? "" : "; ") + one.evidence;
    if (one.yes && *one.yes) {
      a.object_ids.push_back(o.id_a);
      names.push_back(Describe(o.name));
    }
  }
  if (q.form == Q::Form::kCount) {
    a.type = "count";
    a.count = static_cast<int>(a.object_ids.size());
    a.text = std::to_string(*a.count);
    return a;
  }
  a.type = "objects";
  a.text = names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "));
  return a;
}

ChangeAnswer AboutCamera(const SceneChange& change, const Q& q) {
  const CameraChange& c = change.camera;
  const std::string evidence = fmt::format(
      "camera moved {} {} ({}), turned {} {}, shot angle {} -> {} below the horizon, total rotation {} "
      "(alignment: {}, {} static objects)",
      CmFigure(c.translation_m.norm()), VecCm(c.translation_m), Directions(c.translation_m, 0.02), DegFigure(std::abs(c.yaw_rad)),
      Turn(c.yaw_rad), DegFigure(c.pitch_a_rad), DegFigure(c.pitch_b_rad), DegFigure(c.rotation_rad), c.source, c.static_objects);
  const double pitch = c.pitch_b_rad - c.pitch_a_rad;
  if (q.form == Q::Form::kAxis) {
    // The camera's own axes: pitch turns about W (image right), roll about D
    // (the optical axis), a pan about H.
    const double turns[] = {std::abs(pitch), std::abs(c.roll_change_rad), std::abs(c.yaw_rad)};
    const int best = static_cast<int>(std::max_element(turns, turns + 3) - turns);
    return Text(turns[best] > kMinShotAngleRad ? kAxisLetters[best] : "none: the shot angle did not change", evidence);
  }
  if (q.quantity == Q::Quantity::kShotAngle) {
    if (q.form == Q::Form::kYesNo && q.comparison != 0) return YesNo(q.comparison * pitch > kMinShotAngleRad, evidence);
    return Value(q, std::abs(pitch), kMinShotAngleRad, "rad", evidence);
  }
  if (q.quantity == Q::Quantity::kRotation) {
    if (q.form == Q::Form::kDirection) return Text(Turn(c.yaw_rad), evidence);
    if (q.sense != 0) {
      if (q.form == Q::Form::kYesNo) return YesNo(q.sense * c.yaw_rad > kMinShotAngleRad, evidence);
      return Number(std::max(0.0, q.sense * c.yaw_rad), "rad", evidence);
    }
    if (q.form == Q::Form::kYesNo) return YesNo(c.rotation_rad > kMinShotAngleRad, evidence);
    return Number(std::abs(c.yaw_rad), "rad", evidence);
  }
  if (q.form == Q::Form::kDirection || q.form == Q::Form::kDescribe)
    return Text(Directions(c.translation_m, 0.02), evidence);
  if (q.form == Q::Form::kYesNo) return YesNo(c.moved, evidence);
  return Number(c.translation_m.norm(), "m", evidence);
}

}  // namespace

ChangeAnswer AnswerChangeQuestion(const SceneChange& change, const std::string& question) {
  const Q q = ParseChangeQuestion(change, question);
  if (!q.why_not.empty()) {
    std::string known;
    for (const auto& o : change.objects) known += (known.empty() ? "" : ", ") + Describe(o.name);
    return NotAnswered("the question " + q.why_not + " (known: " + known + ")");
  }
  switch (q.subject) {
    case Q::Subject::kCamera:
      return AboutCamera(change, q);
    case Q::Subject::kPair:
      return AboutPair(change, *q.objects[0], *q.objects[1], q);
    case Q::Subject::kScene:
      return AboutScene(change, q);
    case Q::Subject::kObject:
      break;
  }
  return AboutObject(*q.objects[0], q);
}

nlohmann::json ChangeAnswerToJson(const ChangeAnswer& a) {
  nlohmann::json j = {{"answered", a.answered}, {"type", a.type}, {"answer", a.text}, {"evidence", a.evidence}};
  if (a.yes) j["value"] = *a.yes;
  if (a.object_id) j["value"] = *a.object_id;
  if (a.type == "objects") j["value"] = a.object_ids;
  if (a.count) j["value"] = *a.count;
  if (a.number) {
    j["value"] = *a.number;
    j["unit"] = a.unit;
    j["value_display"] = a.unit == "m" ? *a.number * 100 : *a.number * kRadToDeg;
    j["unit_display"] = a.unit == "m" ? "cm" : "deg";
  }
  return j;
}

}  // namespace spatialpin
