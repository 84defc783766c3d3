#pragma once

#include <filesystem>
#include <vector>

#include "spatialpin/eval/real/real_frame.h"

namespace spatialpin::real {

// The YCB-Video sample in ../shared/data/real/ycbv-scene50-im629 (layout in
// its README.txt) as the frame "ycbv_000629":
//   rgb/000629.png, depth/000629.png (units of 0.1 mm: depth_scale_m 1e-4),
//   K from derived/objects_gt.json;
//   object 2 "cracker box": masks (visible, amodal) from derived/, the BOP
//     mesh (mm) as its given mesh; GT = the dataset pose with the mesh's
//     bounding box (its centre and extents in the model frame) — exact;
//   object 5 "mustard bottle": masks from derived/, the eleramp mesh (metres,
//     not in the YCB-V model frame: the pipeline finds its pose anyway); GT =
//     the derived ICP box — "derived", keep it out of strict thresholds;
//   the power drill has no mask and only a model-origin position, so it is
//   left out (the pipeline could only report it failed).
// Gravity is not in the dataset: up = the normal of a RANSAC plane fitted to
// the depth outside the object masks (the chessboard table), recorded as
// derived. Views 1130 and 1874 have neither depth nor masks, so they are not
// imported (the pipeline needs metric depth).
// Throws spatialpin::Error naming the file for a missing or malformed input.
std::vector<ImportedFrame> ImportYcbv(const std::filesystem::path& src_dir);

}  // namespace spatialpin::real
