#pragma once

#include <filesystem>
#include <string>

#include "spatialpin/reason/answer.h"
#include "spatialpin/reason/question_parse.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin {

// Answers template questions (question_parse.h) from the reconstructed scene
// alone, no VLM: the paper's "direct 3D information" baseline. Everything is
// read in the scene's world frame (x right, y away from the camera, z up;
// camera at the origin), as `spatialpin synth` computes its ground truth:
//   left_of      A.centre.x < B.centre.x          behind   A.centre.y > B.centre.y
//   above        A.centre.z > B.centre.z          taller   A's highest point above B's
//   bigger       volume of the placed mesh (W×D×H of the box without one)
//   wider/deeper W / D (extent along local x / y)
//   tilt         angle of local z from world up; lean toward x / y: the angle of
//                local z from up in the x–z / y–z plane (positive right / back)
//   is_tilted    tilt > kTiltedDeg; "tilted to the left": tilted, and the
//                lean's horizontal direction within 45° of the left
//   leaning_toward  A tilted and its lean's horizontal direction within 45° of
//                the horizontal direction from A to B
//   distance     between centres; gap: between surfaces (placed meshes, or boxes)
//   angle_between  between the two objects' local axes (z unless asked)
// Answers name objects as "the <name> (object <id>)". Throws
// spatialpin::Error when the question names an object that failed to
// reconstruct (or see ParseQuestion); a question outside the templates gets
// a kNotTemplate answer.
inline constexpr double kTiltedDeg = 15.0;

Answer AnswerGeometric(const Scene& scene, const std::string& question);
Answer AnswerParsed(const Scene& scene, const ParsedQuestion& parsed);

// Distance between the surfaces of two placed meshes: the smallest
// vertex-to-triangle distance either way, 0 when one holds a vertex of the
// other. (The true distance can pass between two edges, so this may exceed
// it by a little for coarse meshes.)
double MeshSurfaceGap(const TriangleMesh& a, const TriangleMesh& b);



}  // namespace spatialpin
