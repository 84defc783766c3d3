#include "spatialpin/scene/frame.h"
#include "spatialpin/batch/batch_manifest.h"

#include <algorithm>
#include <charconv>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/eval/vqa/bench_question.h"
#include "spatialpin/util/error.h"

namespace spatialpin::batch {
namespace {

namespace fs = std::filesystem;

bool HoldsImage(const fs::path& dir) { return !FindFrameImage(dir).empty(); }

std::vector<BatchItem> ItemsFromFolder(const fs::path& dir) {
  if (HoldsImage(dir))
    throw Error(fmt::format("{}: is a frame folder; give a JSONL manifest or the folder that holds frame folders",
                            dir.string()));
  std::vector<BatchItem> items;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_directory() && HoldsImage(entry.path()))
      items.push_back({entry.path().filename().string(), fs::absolute(entry.path()), {}});
  return items;
}

std::vector<BatchItem> ItemsFromJsonl(const fs::path& file) {
  const fs::path base = fs::absolute(file).parent_path();
  std::vector<BatchItem> items;
  const std::vector<nlohmann::json> records = vqa::ReadJsonLines(file);
  for (size_t i = 0; i < records.size(); ++i) {
    const nlohmann::json& r = records[i];
    const auto fail = [&](const std::string& problem) {
      throw Error(fmt::format("{} entry {}: {}", file.string(), i + 1, problem));
    };
    if (!r.is_object() || !r.contains("frame") || !r["frame"].is_string())
      fail("expected {\"frame\": path, \"questions\": [...]}");
    BatchItem item;
    item.frame = (base / r["frame"].get<std::string>()).lexically_normal();
    if (item.frame.filename().empty()) item.frame = item.frame.parent_path();  // "frame/" -> "frame"
    item.name = item.frame.filename().string();
    if (r.contains("name")) {
      if (!r["name"].is_string() || r["name"].get<std::string>().empty()) fail("\"name\" must be a non-empty string");
      item.name = r["name"].get<std::string>();
    }
    if (item.name.find('/') != std::string::npos || item.name.starts_with('.'))
      fail(fmt::format("name '{}' cannot be an output folder name (no '/', no leading '.')", item.name));
    if (r.contains("questions")) {
      if (!r["questions"].is_array()) fail("\"questions\" must be an array of strings");
      for (const auto& q : r["questions"]) {
        if (!q.is_string()) fail("\"questions\" must be an array of strings");
        item.questions.push_back(q.get<std::string>());
      }
    }
    items.push_back(std::move(item));
  }
  return items;
}

}  // namespace

std::vector<BatchItem> ReadBatchManifest(const fs::path& manifest, const std::vector<std::string>& extra_questions) {
  if (!fs::exists(manifest)) throw Error(fmt::format("{}: no such manifest file or folder", manifest.string()));
  std::vector<BatchItem> items = fs::is_directory(manifest) ? ItemsFromFolder(manifest) : ItemsFromJsonl(manifest);
  if (items.empty()) throw Error(fmt::format("{}: no frames (expected frame folders holding rgb.png or rgb.jpg)",
                                             manifest.string()));
  std::sort(items.begin(), items.end(), [](const BatchItem& a, const BatchItem& b) { return a.name < b.name; });
  for (size_t i = 1; i < items.size(); ++i)
    if (items[i].name == items[i - 1].name)
      throw Error(fmt::format("{}: two frames are named '{}' ({} and {}); give one a \"name\"", manifest.string(),
                              items[i].name, items[i - 1].frame.string(), items[i].frame.string()));
  for (BatchItem& item : items) item.questions.insert(item.questions.end(), extra_questions.begin(), extra_questions.end());
  return items;
}

Shard ParseShard(const std::string& text) {
  Shard s;
  const size_t slash = text.find('/');
  const auto parse = [](std::string_view part, int& value) {
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    return ec == std::errc() && end == part.data() + part.size() && !part.empty();
  };
  const std::string_view all(text);
  if (slash == std::string::npos || !parse(all.substr(0, slash), s.index) || !parse(all.substr(slash + 1), s.count) ||
      s.count < 1 || s.index < 0 || s.index >= s.count)
    throw Error(fmt::format("--shard '{}': expected i/N with 0 <= i < N (e.g. 0/4)", text));
  return s;
}

std::vector<BatchItem> SelectShard(const std::vector<BatchItem>& sorted_items, const Shard& shard) {
  std::vector<BatchItem> out;
  for (size_t i = 0; i < sorted_items.size(); ++i)
    if (static_cast<int>(i % shard.count) == shard.index) out.push_back(sorted_items[i]);
  return out;
}

}  // namespace spatialpin::batch
