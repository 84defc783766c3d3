#pragma once

#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

#include "spatialpin/plan/trajectory.h"
#include "spatialpin/scene/scene.h"
#include "spatialpin/scene/scene_folder.h"

namespace spatialpin {

// The moving object's visible mask in that frame (masks/obj_<id>.png), or an empty Mat when it has none.
cv::Mat FrameObjectMask(const SceneFolder& folder, int id);

// The input image without the moving object, so the video does not show it
// twice: its pixels — `mask` when given (the segmenter's), else its mesh's
// silhouette at the start pose — dilated by a few pixels and filled by
// Telea's inpainting (cv::inpaint). Empty `rgb` gives an empty Mat.
cv::Mat InpaintMovingObject(const Scene& scene, const cv::Mat& rgb, int object_id, const cv::Mat& mask = cv::Mat());

// animation.glb: every ok object's placed mesh, in glTF's y-up frame, and the
// moving object's node keyed by the trajectory's poses.
void WriteTrajectoryGlb(const Scene& scene, const Trajectory& trajectory, const std::filesystem::path& path);

// The execution seen from the input camera: per trajectory sample, the
// moving object drawn (flat-shaded by the rasterizer, in its reconstructed
// colours when the mesh has them) at its pose over the input image with the
// object inpainted away (InpaintMovingObject with `mask`), hidden where
// another object's render is nearer the camera. Written as an MP4 (OpenCV
// VideoWriter, codec mp4v) when the writer opens, else as PNG frames in
// `<stem>_frames/`. Returns the path written.
std::filesystem::path WriteTrajectoryVideo(const Scene& scene, const cv::Mat& rgb, const Trajectory& trajectory,
                                           const std::filesystem::path& mp4_path, const cv::Mat& mask = cv::Mat());

// One frame of that video at sample `index`, drawn over `background` as it is
// (the video passes the inpainted image).
cv::Mat RenderTrajectoryFrame(const Scene& scene, const cv::Mat& background, const Trajectory& trajectory, size_t index);

// Writes trajectory.json, animation.glb and (when `video`) video.mp4 or
// video_frames/ (with the frame's mask of the object when it has one) into
// out_dir; returns the video path ("" without video).
std::filesystem::path WriteTrajectoryOutputs(const SceneFolder& folder, const Trajectory& trajectory,
                                             const std::filesystem::path& out_dir, bool video);

}  // namespace spatialpin
