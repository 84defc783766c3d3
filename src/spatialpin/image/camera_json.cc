#include "spatialpin/util/json_file.h"
#include "spatialpin/image/camera_json.h"

#include <cmath>
#include <numbers>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

using nlohmann::json;

double Degrees(double rad) { return rad * 180.0 / std::numbers::pi; }
double Radians(double deg) { return deg * std::numbers::pi / 180.0; }

// Larger images than this are no camera we can hold in memory (and would wrap an int).
constexpr long long kMaxImageSide = 1 << 16;

int PositiveInt(const json& j, const char* key, const std::string& file) {
  if (!j.contains(key)) throw Error(fmt::format("{}: missing \"{}\"", file, key));
  const json& v = j.at(key);
  if (!v.is_number_integer() || (v.is_number_unsigned() ? v.get<unsigned long long>() > kMaxImageSide
                                                        : v.get<long long>() <= 0 || v.get<long long>() > kMaxImageSide))
    throw Error(fmt::format("{}: \"{}\" must be an integer from 1 to {}, got {}", file, key, kMaxImageSide, v.dump()));
  return v.get<int>();
}

// A number in [min, max] (min > 0): a camera's values far outside the
// physical range would make every object fail later with a less clear message.
double PositiveNumber(const json& v, const char* key, const std::string& file, double min, double max) {
  if (!v.is_number() || !(v.get<double>() >= min) || !(v.get<double>() <= max))
    throw Error(fmt::format("{}: \"{}\" must be a number from {} to {}, got {}", file, key, min, max, v.dump()));
  return v.get<double>();
}

Eigen::Matrix3d ParseK(const json& v, const std::string& file) {
  const auto bad = [&](const std::string& why) {
    return Error(fmt::format("{}: \"K\" {}; expected [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]", file, why));
  };
  if (!v.is_array() || v.size() != 3) throw bad("is not a 3x3 nested array");
  Eigen::Matrix3d k;
  for (int r = 0; r < 3; ++r) {
    if (!v[r].is_array() || v[r].size() != 3) throw bad("is not a 3x3 nested array");
    for (int c = 0; c < 3; ++c) {
      if (!v[r][c].is_number()) throw bad(fmt::format("has a non-number at row {} column {}", r, c));
      k(r, c) = v[r][c].get<double>();
    }
  }
  if (k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0 || k(2, 2) != 1) throw bad("is not upper triangular with K[2][2] = 1");
  // Our pinhole model has no skew; a tiny calibration residue is harmless.
  if (std::abs(k(0, 1)) > 1e-3 * std::abs(k(0, 0))) throw bad(fmt::format("has skew {}, which is not supported", k(0, 1)));
  return k;
}

}  // namespace

CameraFile ReadCameraJson(const std::filesystem::path& path) {
  const std::string file = path.string();
  const json j = ReadJsonFile(path);
  if (!j.is_object()) throw Error(fmt::format("{}: must hold a JSON object", file));
  const int width = PositiveInt(j, "width", file);
  const int height = PositiveInt(j, "height", file);

  CameraFile out;
  const bool has_k = j.contains("K"), has_fov = j.contains("fov_v_deg");
  if (!has_k && !has_fov) throw Error(fmt::format("{}: needs \"K\" or \"fov_v_deg\"", file));
  if (has_fov) {
    const double fov_deg = PositiveNumber(j.at("fov_v_deg"), "fov_v_deg", file, 0.1, 179.9);
    out.camera = PinholeCamera::FromVerticalFov(Radians(fov_deg), width, height);
  }
  if (has_k) {
    const PinholeCamera from_k = PinholeCamera::FromK(ParseK(j.at("K"), file), width, height);
    from_k.Validate(file);
    if (has_fov) {
      const double fov_deg = j.at("fov_v_deg").get<double>();
      if (std::abs(Degrees(from_k.VerticalFov()) - fov_deg) > 0.1)
        throw Error(fmt::format("{}: \"K\" and \"fov_v_deg\" disagree: K gives a vertical field of view of {:.3f} deg, fov_v_deg is {}", file,
                                Degrees(from_k.VerticalFov()), fov_deg));
    }
    out.camera = from_k;
  }
  out.camera.Validate(file);
  if (j.contains("depth_scale_m")) out.depth_scale_m = PositiveNumber(j.at("depth_scale_m"), "depth_scale_m", file, 1e-9, 10);
  return out;
}

void WriteCameraJson(const std::filesystem::path& path, const CameraFile& file) {
  const PinholeCamera& c = file.camera;
  c.Validate(path.string());
  json j;
  j["K"] = {{c.fx, 0.0, c.cx}, {0.0, c.fy, c.cy}, {0.0, 0.0, 1.0}};
  j["fov_v_deg"] = Degrees(c.VerticalFov());
  j["width"] = c.width;
  j["height"] = c.height;
  if (file.depth_scale_m) j["depth_scale_m"] = *file.depth_scale_m;
  WriteFileAtomic(path, j.dump(2) + "\n");
}

}  // namespace spatialpin
