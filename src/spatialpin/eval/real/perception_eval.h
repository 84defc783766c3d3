#pragma once

#include <filesystem>
#include <string>

namespace spatialpin::real {

// The README's "Real RGB-D perception" tables, each from the shared real
// frames' source folders (../shared/data/real/...), as Markdown.
//
// YcbvMaskTable: mask IoU against the dataset's visible masks (cracker box,
//   mustard bottle) for the box-depth, grabcut and rgbd segmenters, prompted
//   with every annotated object's box at once (the power drill's from its
//   dataset visible box) as tight boxes (the visible masks' own), loose boxes
//   (those grown 15 % in width and height about their centre) and the
//   projections of the 3D ground-truth boxes (the drill: its loose box).
std::string YcbvMaskTable(const std::filesystem::path& ycbv_src);

// YcbvLiftTable: centre and size error of depth-lift (both completions) from
//   the dataset's masks and from the rgbd segmenter's on tight and loose boxes
//   (two-step segmentation, as `spatialpin scene` runs it).
std::string YcbvLiftTable(const std::filesystem::path& ycbv_src);

// ProposalTable: objects found without boxes (ProposeObjects), depth-lifted;
//   a ground-truth object is recalled when a found object's centre is within
//   3 cm of its centre. `src` is the YCB-V or the SUN RGB-D source folder.
std::string YcbvProposalTable(const std::filesystem::path& ycbv_src);

// SunrgbdTable: per-object sorted sizes and pairwise centre distances against
//   the annotated 3D boxes, as the fraction within the paper's three ranges
//   ([0.5, 2], [0.75, 1.33], [0.9, 1.11] of the truth), with depth-lift, from
//   the annotated boxes' projections (rgbd segmenter) and from proposals
//   (each annotated box matched to the nearest unmatched found object whose
//   centre lies in it); a failed or unmatched object's figures count as out
//   of range. Then a row per annotated object. With `masks_out`, each frame's
//   masks are written there as numbered marks (FRAME_boxes.png,
//   FRAME_proposals.png).
std::string SunrgbdTable(const std::filesystem::path& sunrgbd_src, const std::filesystem::path& masks_out = {});

}  // namespace spatialpin::real
