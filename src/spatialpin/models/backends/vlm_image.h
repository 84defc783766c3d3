#pragma once

#include <string>
#include <string_view>

#include <opencv2/core.hpp>

#include "spatialpin/models/vlm.h"

namespace spatialpin {

enum class VlmImageFormat { kPng, kJpeg };

// Encodes an 8-bit BGR, BGRA or grey image for a VLM message, first shrunk
// (area interpolation, aspect kept) so that its longer side is at most
// `max_side` pixels; 0 keeps the size. Throws spatialpin::Error on an empty
// or non-8-bit image.
VlmImage EncodeVlmImage(const cv::Mat& image, int max_side = 0, VlmImageFormat format = VlmImageFormat::kPng,
                        int jpeg_quality = 90);

// An encoded image whose longer side exceeds `max_side` decoded, shrunk and
// re-encoded in its own format; otherwise (or with max_side 0) unchanged.
// `what` names the image in errors (undecodable bytes).
VlmImage ShrinkVlmImage(const VlmImage& image, int max_side, const std::string& what);

// Standard base64 (RFC 4648, padded).
std::string Base64Encode(std::string_view bytes);

// "data:<mime>;base64,<bytes>", the form Chat Completions image parts take.
std::string ImageDataUrl(const VlmImage& image);

}  // namespace spatialpin
