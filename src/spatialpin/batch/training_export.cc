#include "spatialpin/scene/frame.h"
#include "spatialpin/batch/training_export.h"

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "spatialpin/eval/vqa/bench_question.h"
#include "spatialpin/synth/synth_dataset.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/models/backends/vlm_image.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"

namespace spatialpin::batch {
namespace {

namespace fs = std::filesystem;

fs::path FrameImage(const fs::path& frame, const std::string& what) {
  const fs::path image = FindFrameImage(frame);
  if (image.empty()) throw Error(fmt::format("{}: its frame {} holds no rgb.png, rgb.jpg or rgb.jpeg", what, frame.string()));
  return fs::absolute(image);
}

std::string ReadTextIfAny(const fs::path& path) { return fs::exists(path) ? ReadFileBytes(path) : ""; }

void CollectBatchFrame(const fs::path& frame_out, std::vector<QaSample>& out) {
  const fs::path result_path = frame_out / "result.json";
  const nlohmann::json result = ReadJsonFile(result_path);
  const fs::path image = FrameImage(JsonAt(result, result_path.string())["frame"].String(), result_path.string());
  const std::string context = ReadTextIfAny(frame_out / "context.txt");
  const fs::path answers = frame_out / "answers.jsonl";
  int n = 0;
  for (const nlohmann::json& a : vqa::ReadJsonLines(answers)) {
    ++n;
    if (a.contains("error") || a.value("type", "") == "not_template") continue;
    const JsonAt at(a, fmt::format("{} entry {}", answers.string(), n));
    out.push_back({fmt::format("{}/{}", frame_out.filename().string(), n - 1), image, at["question"].String(),
                   at["answer"].String(), context});
  }
}

// The ground truth as a short sentence (synth/questions.h's answers).
std::string TruthInWords(const JsonAt& answer, const std::map<int, std::string>& names) {
  const std::string type = answer["type"].String();
  if (type == "yes_no") return answer["value"].Bool() ? "Yes." : "No.";
  if (type == "object") {
    const int id = answer["value"].Int();
    const auto it = names.find(id);
    if (it == names.end()) answer["value"].Fail(fmt::format("object {} is not in objects.json", id));
    return fmt::format("The {}.", it->second);
  }
  if (type == "number") {
    const std::string unit = answer["unit"].String();
    if (unit == "m") return fmt::format("{:.1f} cm.", 100 * answer["value"].Number());
    if (unit == "deg") return fmt::format("{:.0f}°.", answer["value"].Number());
    answer["unit"].Fail("must be \"m\" or \"deg\"");
  }
  answer["type"].Fail("must be yes_no, object or number");
}

void CollectSynthScene(const fs::path& scene_dir, std::vector<QaSample>& out) {
  const fs::path objects_path = scene_dir / "objects.json";
  const nlohmann::json objects = ReadJsonFile(objects_path);
  std::map<int, std::string> names;
  const JsonAt at(objects, objects_path.string());
  for (size_t i = 0; i < at.ArraySize(); ++i) names[at[i]["id"].Int()] = at[i]["name"].String();
  const fs::path image = FrameImage(scene_dir, scene_dir.string());
  const fs::path questions = scene_dir / "questions.jsonl";
  int n = 0;
  for (const nlohmann::json& q : vqa::ReadJsonLines(questions)) {
    const JsonAt qa(q, fmt::format("{} entry {}", questions.string(), ++n));
    out.push_back({qa["id"].String(), image, qa["question"].String(), TruthInWords(qa["answer"], names), ""});
  }
}

}  // namespace

std::vector<QaSample> CollectQaSamples(const fs::path& dir) {
  std::vector<QaSample> samples;
  if (fs::exists(dir / "index.json")) {
    const nlohmann::json index = ReadJsonFile(dir / "index.json");
    const JsonAt at(index, (dir / "index.json").string());
    if (at["schema"].String() != synth::kIndexSchema)
      at["schema"].Fail(fmt::format("expected {} (a `spatialpin synth` output)", synth::kIndexSchema));
    for (size_t i = 0; i < at["scenes"].ArraySize(); ++i)
      CollectSynthScene(dir / at["scenes"][i]["name"].String(), samples);
    return samples;
  }
  if (!fs::is_directory(dir)) throw Error(fmt::format("{}: no such folder", dir.string()));
  std::vector<fs::path> frames;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_directory() && fs::exists(entry.path() / "result.json")) frames.push_back(entry.path());
  if (frames.empty())
    throw Error(fmt::format("{}: neither a `spatialpin batch` output (frame folders with result.json) nor a "
                            "`spatialpin synth` output (index.json)",
                            dir.string()));
  std::sort(frames.begin(), frames.end());
  for (const fs::path& f : frames) CollectBatchFrame(f, samples);
  return samples;
}

TrainingFormat ParseTrainingFormat(const std::string& name) {
  if (name == "openai") return TrainingFormat::kOpenAi;
  if (name == "llava") return TrainingFormat::kLlava;
  throw Error(fmt::format("--format '{}': expected openai or llava", name));
}

nlohmann::json SampleToTrainingRecord(const QaSample& s, const ExportOptions& options) {
  const std::string prompt = s.context.empty() || !options.with_context
                                 ? s.question
                                 : fmt::format("Scene: {}\n\nQuestion: {}", s.context, s.question);
  const std::string image = options.image_root.empty()
                                ? s.image.generic_string()
                                : s.image.lexically_relative(fs::absolute(options.image_root)).generic_string();
  if (options.format == TrainingFormat::kLlava)
    return {{"id", s.id},
            {"image", image},
            {"conversations",
             {{{"from", "human"}, {"value", "<image>\n" + prompt}}, {{"from", "gpt"}, {"value", s.answer}}}}};
  const std::string url =
      options.data_url
          ? ImageDataUrl({s.image.extension() == ".jpg" ? "image/jpeg" : "image/png", ReadFileBytes(s.image)})
          : image;
  const nlohmann::json content = {{{"type", "text"}, {"text", prompt}},
                                  {{"type", "image_url"}, {"image_url", {{"url", url}}}}};
  return {{"messages",
           {{{"role", "user"}, {"content", content}}, {{"role", "assistant"}, {"content", s.answer}}}}};
}

int WriteTrainingSet(const fs::path& dir, const fs::path& out_file, ExportOptions options) {
  if (options.data_url && options.format != TrainingFormat::kOpenAi)
    throw Error("--data-url: only the openai format embeds images; LLaVA reads image files");
  if (options.image_root.empty()) options.image_root = fs::absolute(out_file).parent_path();
  const std::vector<QaSample> samples = CollectQaSamples(dir);
  if (samples.empty()) throw Error(fmt::format("{}: no answered questions to export", dir.string()));
  std::string text;
  if (out_file.extension() == ".json") {
    nlohmann::json all = nlohmann::json::array();
    for (const QaSample& s : samples) all.push_back(SampleToTrainingRecord(s, options));
    text = all.dump(1) + "\n";
  } else {
    for (const QaSample& s : samples) text += SampleToTrainingRecord(s, options).dump() + "\n";
  }
  WriteFileAtomic(out_file, text);
  return static_cast<int>(samples.size());
}

}  // namespace spatialpin::batch
