#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace spatialpin {

// Deterministic parsing of free-form answers and replies (no judge model),
// so that the same reply always scores the same: the benchmark scorer
// (eval/vqa), `ask`, and the VLM reply parsers (reply_parsers.h) read numbers
// through these.

enum class Dimension { kLength, kAngle };

// A quantity found in a reply, in SI (metres or radians).
struct ParsedQuantity {
  double value_si = 0;
  std::string unit_text;  // the unit as written ("cm", "feet"), or "" when assumed
};

// The quantity of `dimension` the reply states. Understands digits and number
// words ("about half a meter", "two and a half feet", "twelve inches"),
// mm/cm/m/km, inches/feet/yards (also 5'3" and "5 feet 3 inches"),
// degrees/°/radians, and ranges ("20-30 cm", "between 1 and 2 m": the
// midpoint). A number with no unit is read in `default_unit` ("cm", "m",
// "deg", ...) when given, and otherwise not accepted. Returns nullopt when the
// reply holds no such quantity — the paper's "no number" case.
std::optional<ParsedQuantity> ParseQuantity(std::string_view reply, Dimension dimension,
                                            std::string_view default_unit = "");

// Every quantity of `dimension` written with its unit, in order, as
// ParseQuantity reads them (numbers in words, 5'3", a sign: "-12.5 cm"); a
// range gives its midpoint (kMidpoint, for answers) or both ends in the
// range's unit (kEach, for quoting: "from 57.5 cm to 1.15 m" is two lengths).
// A bare "in" is not inches when a determiner or noun follows ("12 in the corner").
enum class QuantityRanges { kMidpoint, kEach };
std::vector<ParsedQuantity> FindQuantities(std::string_view text, Dimension dimension, QuantityRanges ranges);

// Metres (or radians) per one `unit` ("cm", "inch", "ft", "deg", ...); nullopt
// when the unit is unknown or of the other dimension.
std::optional<double> UnitToSi(std::string_view unit, Dimension dimension);

// Yes or no, with negations: a leading "yes"/"no" decides; otherwise
// "not"/"n't"/"false"/"incorrect" mean no and "correct"/"true"/"indeed" mean
// yes. nullopt when the reply takes no side.
std::optional<bool> ParseYesNo(std::string_view reply);

// A candidate object an answer may name.
struct ObjectName {
  int id = 0;
  std::string name;  // "red mug"; may be empty
};

// The object the reply picks among `candidates`: by index ("object 2",
// "Obj #2", "[2]", "Region 2") or by name (whole words, longest name first),
// the earliest mention winning, so "The mug is left of the box" picks the mug.
// nullopt when none is named or the reply says "neither"/"both".
std::optional<int> ParseObjectChoice(std::string_view reply, const std::vector<ObjectName>& candidates);

// Every object the reply names, in order of first mention; "none" gives an
// empty list. Used for "which objects ..." questions.
std::vector<int> ParseObjectList(std::string_view reply, const std::vector<ObjectName>& candidates);

// A non-negative count: the first integer in digits or words ("three").
std::optional<int> ParseCount(std::string_view reply);

// The first direction word: "left", "right", "front", "behind", "above",
// "below" (synonyms mapped: "in front", "closer", "farther", "on top", "under").
std::optional<std::string> ParseDirection(std::string_view reply);

}  // namespace spatialpin
