#include "spatialpin/eval/vqa/vqa_runner.h"

#include <chrono>
#include <map>
#include <optional>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/reason/change_answers.h"
#include "spatialpin/reason/geometric_answerer.h"
#include "spatialpin/reason/scene_compare.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/parallel.h"

namespace spatialpin::vqa {
namespace fs = std::filesystem;
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<ObjectName> NamesOf(const std::vector<const Scene*>& scenes) {
  std::vector<ObjectName> names;
  for (const SceneObject& o : scenes.front()->objects) names.push_back({o.id, o.name});
  return names;
}

}  // namespace

std::string AnswerFromGeometry(const BenchQuestion& question, const std::vector<const Scene*>& scenes) {
  if (scenes.size() == 2) {
    const ChangeAnswer a = AnswerChangeQuestion(CompareScenes(*scenes[0], *scenes[1]), question.question);
    return a.answered ? a.text : std::string(kNotTemplateText);
  }
  return AnswerGeometric(*scenes[0], question.question).text;
}

VqaRun RunVqa(const std::vector<BenchQuestion>& questions, const SceneProvider& provider, const Answerer& answerer,
              const VqaRunOptions& options) {
  VqaRun run;
  std::map<fs::path, size_t> scene_index;
  for (const auto& q : questions)
    for (const auto& f : q.frames)
      if (scene_index.emplace(f, run.scenes.size()).second) {
        VqaSceneEntry entry;
        entry.frame = f;
        run.scenes.push_back(entry);
      }

  std::vector<std::optional<Scene>> scenes(run.scenes.size());
  ParallelFor(static_cast<int>(run.scenes.size()), options.jobs, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      VqaSceneEntry& e = run.scenes[i];
      const auto start = std::chrono::steady_clock::now();
      try {
        scenes[i] = provider(e.frame);
        e.ok = true;
        e.objects = static_cast<int>(scenes[i]->objects.size());
      } catch (const Error& err) {
        e.error = err.what();
      }
      e.seconds = SecondsSince(start);
    }
  });

  run.results.resize(questions.size());
  ParallelFor(static_cast<int>(questions.size()), options.jobs, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      VqaResult& r = run.results[i];
      r.question = questions[i];
      std::vector<const Scene*> its_scenes;
      for (const auto& f : r.question.frames) {
        const size_t k = scene_index.at(f);
        if (!scenes[k]) {
          r.error = "no scene for " + f.string() + ": " + run.scenes[k].error;
          break;
        }
        its_scenes.push_back(&*scenes[k]);
      }
      if (r.error.empty()) {
        const auto start = std::chrono::steady_clock::now();
        try {
          r.reply = answerer(r.question, its_scenes);
        } catch (const Error& err) {
          r.error = err.what();
        }
        r.seconds = SecondsSince(start);
      }
      // Unanswered questions are scored on an empty reply: a miss, "no number".
      r.scored = ScoreAnswer(r.question, r.reply, its_scenes.empty() ? std::vector<ObjectName>{} : NamesOf(its_scenes),
                             options.default_length_unit);
    }
  });

  std::vector<QuestionScore> scores;
  for (const auto& r : run.results) scores.push_back(r.scored.score);
  run.summary = Summarise(scores);
  return run;
}

void WriteVqaRun(const VqaRun& run, const fs::path& out_dir, const std::string& title, const nlohmann::json& config) {
  fs::create_directories(out_dir);
  std::string results;
  for (const auto& r : run.results) {
    std::vector<std::string> frames;
    for (const auto& f : r.question.frames) frames.push_back(f.string());
    nlohmann::json j = {{"id", r.question.id},
                        {"category", r.question.category},
                        {"kind", r.question.kind},
                        {"template", r.question.family},
                        {"question", r.question.question},
                        {"frames", frames},
                        {"reply", r.reply},
                        {"parsed", r.scored.parsed},
                        {"seconds", r.seconds}};
    if (r.question.Quantitative()) {
      j["ratio"] = r.scored.score.ratio ? nlohmann::json(*r.scored.score.ratio) : nlohmann::json(nullptr);
    } else {
      j["correct"] = r.scored.score.correct;
    }
    if (!r.error.empty()) j["error"] = r.error;
    results += j.dump() + "\n";
  }
  std::string scenes;
  for (const auto& s : run.scenes) {
    nlohmann::json j = {{"frame", s.frame.string()}, {"ok", s.ok}, {"objects", s.objects}, {"seconds", s.seconds}};
    if (!s.ok) j["error"] = s.error;
    scenes += j.dump() + "\n";
  }
  WriteFileAtomic(out_dir / "results.jsonl", results);
  WriteFileAtomic(out_dir / "scenes.jsonl", scenes);
  WriteJsonFileAtomic(out_dir / "summary.json", {{"config", config}, {"metrics", ToJson(run.summary)}});
  WriteFileAtomic(out_dir / "summary.md", MarkdownTable(run.summary, title));
}

}  // namespace spatialpin::vqa
