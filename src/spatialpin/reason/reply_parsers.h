#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "spatialpin/geometry/world_frame.h"

namespace spatialpin {

// Parsers for the VLM's replies to each prompting stage. They accept what
// real models write besides the asked-for format: markdown (bold, bullets,
// headings, code fences, tables), "Obj"/"Object"/numbered-list variants, and
// prose before and after. When a reply cannot be parsed they throw
// spatialpin::Error "VLM stage '<stage>': <problem>; reply: \"<raw reply,
// truncated>\"".

// One object of the objects-understanding stage.
struct VlmObject {
  int index = 0;         // as the model numbered it (the prompt asks from 0)
  std::string name;      // "coffee mug"; never empty
  std::string color;     // may be empty when the model left it out
  std::string texture;
  std::string location;  // words: "lower left, in front of the laptop"
  // The model's own words when it described the object in free text instead
  // of fields ("Red mug; glossy; at the bottom left"), else empty.
  std::string description;
};

// Accepted forms, one object each (any mix of them in one reply):
//   Object 0: name=mug; color=red; texture=glossy ceramic; location=lower left
//   - **Obj 1** - Name: plate, Colour: white, Texture: matte, Location: centre
//   **Object 2: Laptop**  followed by  "- Color: silver" lines
//   Object 3: a book of color blue, texture paper at location top right   (the paper's format)
//   1. name=...; color=...                                                (list number = index)
//   1. **Object 0:** Red ceramic mug; glossy; bottom left     (free text: name before the first
//                                                              dash/colon/semicolon, all in description)
//   | 0 | mug | red | glossy | lower left |   (under a header row naming the columns)
//   a JSON array of {"index", "name", "color", "texture", "location"} (optionally under "objects")
// Throws when no object is found, an object has no name, or an index repeats.
std::vector<VlmObject> ParseObjectsReply(std::string_view reply);

// The perspective-canonicalization stage.
struct CanonicalizeReply {
  ShotAngle angle = ShotAngle::kHorizontal;
  std::string visual_reasoning;          // the "Visual cues" line, "" when absent
  std::string spatial_reasoning;         // the "Spatial data" line, "" when absent
  std::string conclusion;                // the conclusion text the angle was read from
  std::vector<double> quoted_lengths_m;  // lengths the spatial reasoning quotes, in metres
};

// The angle comes from the "Conclusion:" (or "Final answer:", "Shot angle:")
// line, or without one from the last line naming an angle. The paper's words
// are horizontal, top-down and bottom-up; when none of them is there,
// synonyms count: overhead / bird's-eye (top-down), low angle / worm's-eye /
// from below (bottom-up), eye level / level / frontal / side view / oblique /
// angled (horizontal: the paper picks horizontal unless severely angled).
// A negated mention ("not top-down", "rather than bottom-up") does not count.
// Throws when no angle is concluded or the conclusion names two.
CanonicalizeReply ParseCanonicalizeReply(std::string_view reply);

// The context paragraph: the reply without markdown and without a leading
// "Context:"/"Summary:" label. Throws when it is empty or a refusal
// ("I'm sorry", "I can't", ... at its start).
std::string ParseContextReply(std::string_view reply);

// A spatial question's reply.
struct VlmAnswer {
  std::string answer;     // the "Answer:" text, or the whole reply when it has no such label
  std::string reasoning;  // the "Reasoning:" text, "" when absent
  std::string reply;      // the raw reply
};
// Throws when the reply is empty or a refusal.
VlmAnswer ParseAnswerReply(std::string_view reply);

// Every length written with a unit in `text`, in metres, in order (both ends
// of a range): FindQuantities (answer_parse.h), so the VLM's quoted lengths
// and the benchmark's answers are read alike.
std::vector<double> FindLengthsM(std::string_view text);

}  // namespace spatialpin
