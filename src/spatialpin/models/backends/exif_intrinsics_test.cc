#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "spatialpin/models/registry.h"
#include "spatialpin/models/backends/exif_intrinsics.h"
#include "spatialpin/models/backends/exif_focal.h"
#include "spatialpin/models/intrinsics_estimator.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

struct Tag {
  uint16_t tag, type;
  std::vector<uint32_t> values;  // RATIONAL: numerator, denominator pairs
};

// Writes an APP1 Exif segment by the TIFF 6.0 layout: header, IFD0 with the
// Exif IFD pointer, the Exif IFD, then out-of-line values.
class ExifWriter {
 public:
  explicit ExifWriter(bool little) : little_(little) {}
  std::string App1(const std::vector<Tag>& exif_tags) {
    tiff_ = little_ ? "II" : "MM";
    Put(42, 2);
    Put(8, 4);
    const uint32_t exif_ifd = 8 + 2 + 12 + 4;
    uint32_t data = exif_ifd + 2 + 12 * uint32_t(exif_tags.size()) + 4;
    Put(1, 2);  // IFD0: one entry
    Entry({0x8769, 4, {exif_ifd}}, &data);
    Put(0, 4);
    std::string out_of_line;
    Put(uint32_t(exif_tags.size()), 2);
    for (const Tag& t : exif_tags) {
      if (t.type == 5) {
        const size_t mark = tiff_.size();
        Put(t.tag, 2); Put(5, 2); Put(uint32_t(t.values.size() / 2), 4); Put(data, 4);
        std::string main = tiff_.substr(0, mark + 12);
        tiff_ = out_of_line;
        for (uint32_t v : t.values) Put(v, 4);
        out_of_line = tiff_;
        tiff_ = main;
        data += uint32_t(t.values.size() * 4);
      } else {
        Entry(t, &data);
      }
    }
    Put(0, 4);
    tiff_ += out_of_line;
    const std::string body = std::string("Exif\0\0", 6) + tiff_;
    const size_t len = body.size() + 2;
    return std::string("\xFF\xE1", 2) + char(len >> 8) + char(len & 0xFF) + body;
  }

 private:
  void Put(uint32_t v, int n) {
    for (int i = 0; i < n; ++i) tiff_ += char((v >> (8 * (little_ ? i : n - 1 - i))) & 0xFF);
  }
  void Entry(const Tag& t, uint32_t*) {  // inline SHORT or LONG, one value
    Put(t.tag, 2); Put(t.type, 2); Put(1, 4);
    if (t.type == 3) { Put(t.values[0], 2); Put(0, 2); } else { Put(t.values[0], 4); }
  }
  bool little_;
  std::string tiff_;
};

// An OpenCV-encoded JPEG with `app1` spliced in after SOI.
std::string Jpeg(int w, int h, const std::string& app1) {
  std::vector<uchar> buf;
  cv::imencode(".jpg", cv::Mat(h, w, CV_8UC3, cv::Scalar(90, 120, 150)), buf);
  std::string j(buf.begin(), buf.end());
  return j.substr(0, 2) + app1 + j.substr(2);
}

std::filesystem::path WriteTemp(const std::string& name, const std::string& bytes) {
  const auto p = std::filesystem::temp_directory_path() / ("sp_models_exif_" + name);
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

class ExifOrder : public ::testing::TestWithParam<bool> {};

TEST_P(ExifOrder, ReadsFocalTagsInEitherByteOrder) {
  const std::string app1 = ExifWriter(GetParam()).App1({{0x920A, 5, {47, 10}}, {0xA405, 3, {28}},
                                                        {0xA20E, 5, {4000, 1}}, {0xA210, 3, {4}}});
  const ExifFocal f = ReadExifFocal(Jpeg(32, 24, app1), "x.jpg");
  ASSERT_TRUE(f.focal_length_mm && f.focal_35mm && f.focal_plane_x_res && f.focal_plane_unit_mm);
  EXPECT_DOUBLE_EQ(*f.focal_length_mm, 4.7);
  EXPECT_DOUBLE_EQ(*f.focal_35mm, 28);
  EXPECT_DOUBLE_EQ(*f.focal_plane_x_res, 4000);
  EXPECT_DOUBLE_EQ(*f.focal_plane_unit_mm, 1);
}

INSTANTIATE_TEST_SUITE_P(Both, ExifOrder, ::testing::Values(true, false));

TEST(ExifIntrinsics, Focal35mmGivesTheFilmEquivalentFov) {
  // 36x24 film at 24 mm: vertical FOV 2 atan(12 / 24); a 3:2 image keeps it.
  const auto path = WriteTemp("35.jpg", Jpeg(60, 40, ExifWriter(false).App1({{0xA405, 3, {24}}})));
  IntrinsicsInput in{cv::imread(path.string()), path, std::nullopt};
  const PinholeCamera cam = MakeIntrinsicsEstimator("exif")->Estimate(in);
  EXPECT_NEAR(cam.VerticalFov(), 2 * std::atan(12.0 / 24.0), 1e-9);
}

TEST(ExifIntrinsics, FocalLengthWithSensorWidth) {
  const auto path = WriteTemp("f.jpg", Jpeg(64, 48, ExifWriter(true).App1({{0x920A, 5, {8, 1}}})));
  IntrinsicsInput in{cv::imread(path.string()), path, std::nullopt};
  // 8 mm on a 6.4 mm wide sensor over 64 px: f = 80 px.
  EXPECT_NEAR(MakeIntrinsicsEstimator("exif:6.4")->Estimate(in).fy, 80, 1e-9);
  try {
    MakeIntrinsicsEstimator("exif")->Estimate(in);
    ADD_FAILURE() << "no sensor size, yet accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("SENSOR_WIDTH_MM"), std::string::npos) << e.what();
  }
}

TEST(ExifIntrinsics, FocalPlaneResolutionRescaledToTheImage) {
  ExifFocal f;
  f.focal_length_mm = 4;
  f.focal_plane_x_res = 250;  // px per mm at the recorded 4000 px width
  f.focal_plane_unit_mm = 1;
  f.pixel_x_dimension = 4000;
  EXPECT_NEAR(ExifFocalPixels(f, 400, 300, std::nullopt, "x"), 4 * 250 * 0.1, 1e-9);
}

TEST(ExifIntrinsics, MissingOrBrokenExifIsAClearError) {
  const auto plain = WriteTemp("plain.jpg", Jpeg(16, 16, ""));
  IntrinsicsInput in{cv::imread(plain.string()), plain, std::nullopt};
  const auto est = MakeIntrinsicsEstimator("exif");
  EXPECT_THROW(est->Estimate(in), Error);
  std::string app1 = ExifWriter(true).App1({{0x920A, 5, {8, 1}}});
  app1[10] = 'X';  // break the byte-order mark (TIFF starts after FF E1, length, "Exif\0\0")
  EXPECT_THROW(ReadExifFocal(Jpeg(16, 16, app1), "x"), Error);
  std::string cut = ExifWriter(true).App1({{0x920A, 5, {8, 1}}});
  cut.resize(30);  // truncated segment
  EXPECT_THROW(ReadExifFocal(std::string("\xFF\xD8", 2) + cut, "x"), Error);
  EXPECT_THROW(ReadExifFocal("not a jpeg", "x"), Error);
}

}  // namespace
}  // namespace spatialpin
