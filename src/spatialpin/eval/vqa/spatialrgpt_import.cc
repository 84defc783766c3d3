#include "spatialpin/eval/vqa/spatialrgpt_import.h"

#include <fstream>
#include <map>
#include <regex>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/eval/vqa/bench_question.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/image/image_io.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"

namespace spatialpin::vqa {
namespace fs = std::filesystem;

cv::Mat DecodeCocoRle(int height, int width, const std::vector<long>& counts, const std::string& what) {
  // Runs fill the mask column by column (COCO's Fortran order), zeros first.
  cv::Mat column_major(width, height, CV_8U, cv::Scalar(0));
  const long total = static_cast<long>(height) * width;
  long at = 0;
  for (size_t i = 0; i < counts.size(); ++i) {
    if (counts[i] < 0 || at + counts[i] > total)
      throw Error(fmt::format("{}: RLE counts run past the {}x{} mask", what, width, height));
    if (i % 2 == 1) std::fill_n(column_major.data + at, counts[i], 255);
    at += counts[i];
  }
  if (at != total) throw Error(fmt::format("{}: RLE counts cover {} of the {}x{} mask's {} pixels", what, at, width, height, total));
  return column_major.t();
}

cv::Mat DecodeCocoRle(int height, int width, const std::string& compressed, const std::string& what) {
  // Each count is a little-endian run of 5-bit groups in characters from '0';
  // bit 0x20 continues, bit 0x10 of the last group is the sign; from the
  // fourth count on, a count is stored as the difference to the one two back.
  std::vector<long> counts;
  size_t p = 0;
  while (p < compressed.size()) {
    long x = 0;
    int k = 0;
    bool more = true;
    while (more) {
      if (p >= compressed.size()) throw Error(fmt::format("{}: RLE string ends inside a count", what));
      const long c = static_cast<long>(compressed[p]) - 48;
      if (c < 0 || c > 63) throw Error(fmt::format("{}: RLE string has an invalid character", what));
      x |= (c & 0x1f) << (5 * k);
      more = (c & 0x20) != 0;
      ++p;
      ++k;
      if (!more && (c & 0x10)) x |= -1L << (5 * k);
    }
    if (counts.size() > 2) x += counts[counts.size() - 2];
    counts.push_back(x);
  }
  return DecodeCocoRle(height, width, counts, what);
}

namespace {

const std::regex& RegionRef() {
  static const std::regex re(R"(\b[Rr]egion\s*\[?\s*(\d+)\s*\]?)");
  return re;
}

// "Region [2]" → "object 2".
std::string RewriteRegions(const std::string& text) { return std::regex_replace(text, RegionRef(), "object $1"); }

std::string ReferenceAnswer(const JsonAt& entry) {
  const JsonAt conv = entry["conversations"];
  for (size_t i = conv.ArraySize(); i-- > 0;) {
    const JsonAt turn = conv[i];
    if (turn["from"].String() == "gpt") return turn["value"].String();
  }
  entry["conversations"].Fail("has no 'gpt' turn with the reference answer");
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

SpatialRgptImport ImportSpatialRgpt(const fs::path& jsonl, const fs::path& image_dir, const fs::path& out_dir) {
  std::ifstream in(jsonl);
  if (!in) throw Error(fmt::format("{}: cannot open the SpatialRGPT-Bench file", jsonl.string()));
  SpatialRgptImport result;
  std::map<std::string, std::string> frame_of;  // image + regions -> frame folder name
  std::string lines;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = fmt::format("{}:{}", jsonl.string(), number);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for a number beyond double
      throw Error(fmt::format("{}: not JSON ({})", where, e.what()));
    }
    const JsonAt entry(j, where);
    const std::string id = j.contains("id") && j["id"].is_string() ? j["id"].get<std::string>()
                                                                     : (j.contains("id") ? j["id"].dump() : std::to_string(number));
    const std::string type = entry["qa_info"]["type"].String();
    const std::string category = entry["qa_info"]["category"].String();
    const std::string reference = ReferenceAnswer(entry);

    BenchQuestion q;
    q.id = "spatialrgpt/" + id;
    q.category = type == "quantitative" ? "IaAD" : "IaOR";
    q.kind = type;
    q.family = category;
    q.question = RewriteRegions(entry["text_q"].String());
    const JsonAt boxes = entry["bbox"];
    std::vector<ObjectName> regions;
    for (size_t k = 0; k < boxes.ArraySize(); ++k) regions.push_back({static_cast<int>(k), ""});
    for (size_t k = 0; k < regions.size(); ++k) q.objects.push_back(static_cast<int>(k));

    GroundTruth& t = q.truth;
    std::string skip;
    if (type == "quantitative") {
      t.type = GroundTruth::Type::kNumber;
      if (auto v = ParseQuantity(reference, Dimension::kLength)) {
        t.value_si = v->value_si;
        t.unit = "m";
      } else {
        skip = fmt::format("no length in the reference answer '{}'", reference);
      }
    } else if (EndsWith(category, "_predicate")) {
      t.type = GroundTruth::Type::kYesNo;
      if (auto yes = ParseYesNo(reference)) t.yes = *yes; else skip = fmt::format("reference answer '{}' is not yes/no", reference);
    } else if (EndsWith(category, "_choice")) {
      t.type = GroundTruth::Type::kObject;
      if (auto obj = ParseObjectChoice(RewriteRegions(reference), regions)) t.object = *obj;
      else skip = fmt::format("reference answer '{}' names no region", reference);
    } else {
      skip = fmt::format("category '{}' has no deterministic answer form", category);
    }
    if (!skip.empty()) {
      result.skipped.push_back(fmt::format("{}: {}", id, skip));
      continue;
    }

    const std::string image_rel = entry["image_info"]["file_path"].String();
    const std::string key = image_rel + "|" + j["bbox"].dump();
    auto [it, inserted] = frame_of.emplace(key, fmt::format("frame_{:05d}", frame_of.size()));
    if (inserted) {
      const fs::path image_path = image_dir / image_rel;
      Frame frame;
      frame.rgb = ReadRgb(image_path);
      for (size_t k = 0; k < boxes.ArraySize(); ++k) {
        const Eigen::VectorXd b = boxes[k].Vector(4);
        FrameObject obj;
        obj.id = static_cast<int>(k);
        obj.name = fmt::format("region {}", k);
        const cv::Rect box(cv::Point(static_cast<int>(b[0]), static_cast<int>(b[1])),
                           cv::Point(static_cast<int>(std::ceil(b[2])), static_cast<int>(std::ceil(b[3]))));
        const cv::Rect clipped = box & cv::Rect(0, 0, frame.rgb.cols, frame.rgb.rows);
        if (clipped.area() == 0) boxes[k].Fail(fmt::format("is outside the {}x{} image", frame.rgb.cols, frame.rgb.rows));
        obj.box = clipped;
        frame.objects.push_back(obj);
      }
      if (auto rle = entry.Find("rle")) {
        for (size_t k = 0; k < rle->ArraySize() && k < boxes.ArraySize(); ++k) {
          const JsonAt r = (*rle)[k];
          const int h = r["size"][0].Int(), w = r["size"][1].Int();
          if (h != frame.rgb.rows || w != frame.rgb.cols)
            r["size"].Fail(fmt::format("is {}x{}, the image {}x{}", w, h, frame.rgb.cols, frame.rgb.rows));
          const std::string what = fmt::format("{}: rle[{}]", where, k);
          if (r["counts"].value().is_string()) {
            frame.masks[static_cast<int>(k)] = DecodeCocoRle(h, w, r["counts"].String(), what);
          } else {
            std::vector<long> counts;
            for (size_t c = 0; c < r["counts"].ArraySize(); ++c) counts.push_back(r["counts"][c].Int());
            frame.masks[static_cast<int>(k)] = DecodeCocoRle(h, w, counts, what);
          }
        }
      }
      WriteFrame(frame, out_dir / it->second);
    }
    lines += ToJson(q, {it->second}).dump() + "\n";
    ++result.questions;
  }
  result.frames = static_cast<int>(frame_of.size());
  WriteFileAtomic(out_dir / "bench.jsonl", lines);
  return result;
}

}  // namespace spatialpin::vqa
