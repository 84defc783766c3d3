#include "spatialpin/reason/change_question.h"

#include <algorithm>
#include <cctype>
#include <initializer_list>
#include <sstream>

namespace spatialpin {
namespace {

// Lower-case words: letters and digits kept, a possessive "'s" dropped,
// everything else a separator.
std::vector<std::string> QuestionWords(const std::string& text) {
  std::string clean;
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\'' && i + 1 < text.size() && std::tolower(static_cast<unsigned char>(text[i + 1])) == 's' &&
        (i + 2 == text.size() || !std::isalnum(static_cast<unsigned char>(text[i + 2])))) {
      ++i;
      clean += ' ';
    } else {
      clean += std::isalnum(c) ? static_cast<char>(std::tolower(c)) : ' ';
    }
  }
  std::vector<std::string> out;
  std::istringstream in(clean);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string Joined(const std::vector<std::string>& words) {
  std::string s = " ";
  for (const auto& w : words) s += w + " ";
  return s;
}

std::string Padded(const char* phrase) {
  std::string s(1, ' ');
  s.append(phrase).push_back(' ');
  return s;
}

// The question's words with whole-word and whole-phrase look-ups.
class QuestionText {
 public:
  explicit QuestionText(std::vector<std::string> words) : words_(std::move(words)), joined_(Joined(words_)) {}
  const std::vector<std::string>& words() const { return words_; }
  std::string& joined() { return joined_; }
  bool Has(const char* phrase) const { return joined_.find(Padded(phrase)) != std::string::npos; }
  bool Any(std::initializer_list<const char*> phrases) const {
    return std::any_of(phrases.begin(), phrases.end(), [&](const char* p) { return Has(p); });
  }
  bool StartsWith(std::initializer_list<const char*> phrases) const {
    return std::any_of(phrases.begin(), phrases.end(),
                       [&](const char* p) { return joined_.rfind(Padded(p), 0) == 0; });
  }
  // The word before the first "axis" / "axes", or "".
  std::string BeforeAxis() const {
    for (size_t i = 1; i < words_.size(); ++i)
      if (words_[i] == "axis" || words_[i] == "axes") return words_[i - 1];
    return "";
  }

 private:
  std::vector<std::string> words_;
  std::string joined_;
};

// The matched objects named in the question, in the order they appear; each
// found name is blanked so that a shorter name cannot match inside it.
std::vector<const ObjectChange*> Mentioned(const SceneChange& change, QuestionText& q) {
  std::vector<const ObjectChange*> by_length;
  for (const auto& o : change.objects) by_length.push_back(&o);
  std::stable_sort(by_length.begin(), by_length.end(), [](const ObjectChange* x, const ObjectChange* y) {
    return Joined(QuestionWords(x->name)).size() > Joined(QuestionWords(y->name)).size();
  });
  std::vector<std::pair<size_t, const ObjectChange*>> found;
  std::string& text = q.joined();
  for (const ObjectChange* o : by_length) {
    const std::string name = Joined(QuestionWords(o->name));
    if (name.size() <= 2) continue;
    const size_t at = text.find(name);
    if (at == std::string::npos) continue;
    found.push_back({at, o});
    text.replace(at + 1, name.size() - 2, std::string(name.size() - 2, '#'));
  }
  std::sort(found.begin(), found.end());
  std::vector<const ObjectChange*> out;
  for (const auto& f : found) out.push_back(f.second);
  return out;
}

void ReadForm(const QuestionText& q, ChangeQuestion& c) {
  using F = ChangeQuestion::Form;
  const bool which = q.StartsWith({"which", "what object", "what objects", "along which", "in which", "about which",
                                   "around which", "in what", "along what", "what direction", "what axis"});
  if (q.StartsWith({"does", "did", "do", "is", "are", "was", "were", "has", "have", "had", "can", "will"}) ||
      (q.StartsWith({"seen from above"}) && q.Any({"did", "does", "is", "has"}))) {
    c.form = F::kYesNo;
  } else if (q.StartsWith({"how many object", "how many objects", "how many of the objects"})) {
    c.form = F::kCount;
  } else if (which && q.Any({"axis", "axes"})) {
    c.form = F::kAxis;
  } else if (which && q.Any({"object", "objects"}) && !q.Any({"direction", "way"})) {
    c.form = q.Any({"most", "farthest", "furthest"}) ? F::kMost : F::kList;
  } else if (which || q.StartsWith({"where"})) {
    c.form = F::kDirection;
  } else if (q.StartsWith({"how does", "how did", "how has", "how do"})) {
    c.form = F::kDescribe;
  } else {
    c.form = F::kNumber;
  }
}

// A world direction named in the question (for a move or a lean).
void ReadDirection(const QuestionText& q, ChangeQuestion& c) {
  const auto set = [&](int axis, int sign) {
    c.world_axis = axis;
    c.sign = sign;
  };
  const std::string before_axis = q.BeforeAxis();
  if (q.Any({"left", "leftward", "leftwards"})) set(0, -1);
  else if (q.Any({"right", "rightward", "rightwards"})) set(0, +1);
  else if (q.Any({"back", "backward", "backwards", "behind", "farther", "further", "away", "rear"})) set(1, +1);
  else if (q.Any({"front", "forward", "forwards", "closer", "nearer", "toward the camera", "towards the camera"})) set(1, -1);
  else if (q.Any({"up", "upward", "upwards", "higher", "raised"})) set(2, +1);
  else if (q.Any({"down", "downward", "downwards", "lower", "lowered"})) set(2, -1);
  else if (before_axis == "x") set(0, 0);
  else if (before_axis == "y") set(1, 0);
  else if (before_axis == "z") set(2, 0);
}

void ReadWhen(const QuestionText& q, ChangeQuestion& c) {
  const bool change = c.comparison != 0 || q.Any({"change", "changed", "changes", "difference", "compared",
                                                  "relative to the first", "from the first", "between the two images",
                                                  "become", "becomes", "became", "than before", "than in the first"});
  if (change) return;
  if (q.Any({"second image", "second photo", "new", "now", "after", "afterwards", "second picture"}))
    c.when = ChangeQuestion::When::kSecond;
  else if (q.Any({"first image", "first photo", "original", "originally", "before", "first picture"}))
    c.when = ChangeQuestion::When::kFirst;
}

void ReadComparison(const QuestionText& q, ChangeQuestion& c) {
  if (q.Any({"more upright", "straighter", "straighten", "straightened", "less tilted", "less inclined"}))
    c.comparison = -1;
  else if (q.Any({"more", "increase", "increased", "increases", "larger", "bigger", "greater", "grow", "grew",
                  "farther apart", "further apart", "wider", "steeper"}))
    c.comparison = +1;
  else if (q.Any({"less", "decrease", "decreased", "decreases", "smaller", "shrink", "shrank", "closer", "nearer",
                  "upright"}))
    c.comparison = -1;
}

bool TiltWords(const QuestionText& q) {
  return q.Any({"incline", "inclines", "inclined", "inclination", "tilt", "tilted", "tilts", "tilting", "lean",
                "leans", "leaning", "leaned", "upright", "straighter", "ground plane"});
}
bool RotationWords(const QuestionText& q) {
  return q.Any({"rotate", "rotates", "rotated", "rotation", "rotating", "turn", "turns", "turned", "spin", "spun",
                "twist", "twisted", "clockwise", "counterclockwise", "anticlockwise", "orientation", "yaw", "pan",
                "panned"});
}

}  // namespace

ChangeQuestion ParseChangeQuestion(const SceneChange& change, const std::string& question) {
  using Q = ChangeQuestion;
  Q c;
  QuestionText q(QuestionWords(question));
  c.objects = Mentioned(change, q);
  ReadForm(q, c);
  ReadComparison(q, c);
  ReadWhen(q, c);
  const bool says_actual = q.Any({"actual", "actually", "accounting for", "when accounting"}) &&
                           !q.Any({"not account", "without accounting"});
  c.apparent = !says_actual && q.Any({"appear", "appears", "apparent", "apparently", "perceived", "in the image",
                                      "in the images", "not account", "without accounting", "ignoring",
                                      "relative to the camera"});

  const bool camera = q.Any({"camera", "viewpoint", "photographer", "shot angle", "view point"});
  const bool rotation = RotationWords(q), tilt = TiltWords(q);
  // "the camera (shot) angle" is the camera's, not an object's angle.
  const bool angular = q.Any({"angle", "angular", "angles"}) && !q.Any({"shot angle", "camera angle"});
  if (c.objects.size() >= 2) {
    c.subject = Q::Subject::kPair;
    if (q.Any({"relative movement", "relative motion", "with respect to", "relative to each other"}))
      c.quantity = Q::Quantity::kRelativeMotion;
    else if (angular || tilt)
      c.quantity = Q::Quantity::kAngleBetween;
    else
      c.quantity = Q::Quantity::kDistance;
    return c;
  }
  if (c.objects.empty() && camera && c.form != Q::Form::kCount && c.form != Q::Form::kList && c.form != Q::Form::kMost) {
    c.subject = Q::Subject::kCamera;
    c.apparent = false;
    if (q.Any({"shot angle", "pitch", "pitched", "tilt", "tilted", "look down", "looking down", "elevation"}))
      c.quantity = Q::Quantity::kShotAngle;
    else if (rotation)
      c.quantity = Q::Quantity::kRotation;
    else
      c.quantity = Q::Quantity::kPosition;
    return c;
  }
  if (c.objects.empty() && c.form != Q::Form::kCount && c.form != Q::Form::kList && c.form != Q::Form::kMost) {
    c.why_not = "names no object of both images and is not about the camera";
    return c;
  }
  c.subject = c.objects.empty() ? Q::Subject::kScene : Q::Subject::kObject;
  if (tilt || (angular && !rotation)) {
    c.quantity = Q::Quantity::kTilt;
    ReadDirection(q, c);
    if (c.world_axis == 2) c.world_axis = -1, c.sign = 0;  // "vertical": the inclination itself
    return c;
  }
  if (rotation) {
    c.quantity = Q::Quantity::kRotation;
    if (q.Any({"counterclockwise", "counter clockwise", "anticlockwise", "anti clockwise"})) c.sense = +1;
    else if (q.Has("clockwise")) c.sense = -1;
    const std::string axis = q.BeforeAxis();
    if (axis == "w" || axis == "width") c.own_axis = 0;
    else if (axis == "d" || axis == "depth") c.own_axis = 1;
    else if (axis == "h" || axis == "height" || q.Has("own")) c.own_axis = 2;
    return c;
  }
  c.quantity = Q::Quantity::kPosition;
  if (q.Any({"vertically", "vertical", "height"})) {
    c.component = Q::Component::kVertical;
  } else if (q.Any({"horizontally", "horizontal", "sideways", "along the table"})) {
    c.component = Q::Component::kHorizontal;
  } else if (!q.Any({"total", "overall", "in total"})) {
    ReadDirection(q, c);
    if (c.world_axis >= 0) c.component = Q::Component::kAlongAxis;
  }
  return c;
}

}  // namespace spatialpin
