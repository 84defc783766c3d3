#include "spatialpin/scene/frame.h"
#include "spatialpin/report/run_report.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/report/html_escape.h"
#include "spatialpin/report/scene_svg.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/reason/context_text.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/scene/scene_json.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace fs = std::filesystem;
namespace {

constexpr const char* kStyle =
    "body{font-family:sans-serif;margin:1.5em auto;max-width:1100px;color:#222}"
    "h1{font-size:1.5em}h2{border-bottom:1px solid #ccc;margin-top:1.6em}"
    "table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:3px 7px;"
    "text-align:left;vertical-align:top;font-size:.9em}th{background:#f0f0f0}"
    "pre{background:#f6f6f6;padding:.7em;overflow-x:auto;font-size:.85em}"
    "figure{display:inline-block;margin:.3em;text-align:center}figcaption{font-size:.8em;color:#555}"
    ".prov{font-size:.8em;color:#666}.err{color:#b00}img{border:1px solid #ddd}"
    ".thumb{max-width:200px}.main{max-width:520px}code{font-size:.85em}";

std::string E(std::string_view s) { return HtmlEscape(s); }

// A string member, "" when absent, null or not a string (reports show what is there).
std::string Str(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

double Num(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : 0.0;
}

std::string Cm(double m) { return FormatFixed(100 * m, 1); }

std::string Vec(const Eigen::Vector3d& v, int decimals) {
  return "[" + FormatFixed(v.x(), decimals) + ", " + FormatFixed(v.y(), decimals) + ", " +
         FormatFixed(v.z(), decimals) + "]";
}

class Report {
 public:
  Report(const fs::path& out, const std::vector<ReportStage>& stages) : out_(out), stages_(stages) {}

  std::string Render() {
    h_ += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"/>"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>"
          "<title>spatialpin run report</title><style>";
    h_ += kStyle;
    h_ += "</style></head><body><h1>spatialpin run report</h1>";
    h_ += "<p class=\"prov\">Run folder: <code>" + E(fs::absolute(out_).string()) +
          "</code>. Lengths in centimetres, angles in degrees; world frame x right, y away from the camera, "
          "z up, camera at the origin.</p>";
    LoadScene();
    Input();
    Segmentation();
    SceneSection();
    Context();
    Answers();
    Plan();
    Tasks();
    Timings();
    Provenance();
    h_ += "</body></html>\n";
    return h_;
  }

 private:
  const ReportStage* Stage(const std::string& name) const {
    for (const ReportStage& s : stages_)
      if (s.name == name) return &s;
    return nullptr;
  }
  std::string Rel(const fs::path& p) const { return p.lexically_relative(out_).generic_string(); }
  nlohmann::json Manifest(const ReportStage& s) const {
    return fs::exists(s.dir / "manifest.json") ? ReadJsonFile(s.dir / "manifest.json") : nlohmann::json::object();
  }
  void Prov(const std::string& stage_name, const std::string& what) {
    const ReportStage* s = Stage(stage_name);
    if (!s) return;
    const nlohmann::json m = Manifest(*s);
    h_ += "<p class=\"prov\">" + E(what) + " from stage <code>" + E(s->dir.filename().string()) + "</code>";
    if (!Str(m, "backend").empty())
      h_ += ", backend <code>" + E(Str(m, "backend")) + "</code>";
    h_ += ".</p>";
  }
  void Image(const fs::path& p, const std::string& caption, const char* cls) {
    if (!fs::exists(p)) return;
    h_ += fmt::format("<figure><img class=\"{}\" src=\"{}\" alt=\"{}\"/><figcaption>{}</figcaption></figure>", cls,
                      E(Rel(p)), E(caption), E(caption));
  }

  void LoadScene() {
    if (const ReportStage* s = Stage("scene"); s && fs::exists(s->dir / "scene.json"))
      scene_ = ReadSceneJson(s->dir / "scene.json");
    if (const ReportStage* s = Stage("plan"); s && fs::exists(s->dir / "trajectory.json"))
      path_ = PathOf(s->dir / "trajectory.json");
  }

  static MapPath PathOf(const fs::path& trajectory_json) {
    const nlohmann::json t = ReadJsonFile(trajectory_json);
    const JsonAt at(t, trajectory_json.string());
    MapPath path;
    path.object = at["object"].Int();
    path.duration_s = at["duration_s"].Number();
    const JsonAt poses = at["poses"];
    for (size_t i = 0; i < poses.ArraySize(); ++i) path.points_m.push_back(poses[i]["position_m"].Vec3());
    return path;
  }

  void Media(const fs::path& dir) {
    if (fs::exists(dir / "video.mp4"))
      h_ += "<p><video controls=\"controls\" width=\"480\" src=\"" + E(Rel(dir / "video.mp4")) +
            "\"></video><br/><a href=\"" + E(Rel(dir / "video.mp4")) +
            "\">video.mp4</a> (MPEG-4 part 2: if the browser does not play it, open it in a media player)</p>";
    if (fs::exists(dir / "animation.glb"))
      h_ += "<p><a href=\"" + E(Rel(dir / "animation.glb")) + "\">animation.glb</a> (glTF, animated)</p>";
  }

  void Input() {
    const ReportStage* s = Stage("input");
    if (!s) return;
    h_ += "<h2>Input</h2>";
    const fs::path frame = s->dir / "frame";
    if (const fs::path image = FindFrameImage(frame); !image.empty()) Image(image, "input image", "main");
    std::vector<fs::path> masks;
    if (fs::is_directory(frame / "masks"))
      for (const auto& e : fs::directory_iterator(frame / "masks")) masks.push_back(e.path());
    std::sort(masks.begin(), masks.end());
    for (const fs::path& m : masks) Image(m, "mask " + m.stem().string(), "thumb");
    if (masks.empty()) h_ += "<p>No masks came with the input (a segmenter makes them).</p>";
    Prov("input", "The frame folder");
  }

  void Segmentation() {
    const ReportStage* s = Stage("scene");
    if (!s || !fs::is_directory(s->dir / "segmentation")) return;
    const fs::path seg = s->dir / "segmentation";
    if (fs::exists(seg / "marks.png")) {
      h_ += "<h2>Objects found without boxes</h2><p>The regions standing on the support plane, numbered as the VLM "
            "is shown them to name them (without a VLM they are object 0, 1, …).</p>";
      Image(seg / "marks.png", "numbered regions", "main");
      Prov("scene", "Objects found without boxes");
    }
    if (!fs::is_directory(seg / "occluded")) return;
    h_ += "<h2>Two-step segmentation</h2><p>Per object: the occluded mask (step 1), the image with the other "
          "objects inpainted away, and the occlusion-free mask (step 2).</p><table><tr><th>object</th>"
          "<th>occluded</th><th>others inpainted</th><th>occlusion-free</th></tr>";
    std::vector<fs::path> objects;
    if (fs::is_directory(seg / "occluded"))
      for (const auto& e : fs::directory_iterator(seg / "occluded")) objects.push_back(e.path().filename());
    std::sort(objects.begin(), objects.end());
    for (const fs::path& name : objects) {
      h_ += "<tr><td>" + E(name.stem().string()) + "</td>";
      for (const char* sub : {"occluded", "inpainted", "occlusion_free"}) {
        h_ += "<td>";
        Image(seg / sub / name, std::string(sub) + " " + name.stem().string(), "thumb");
        h_ += "</td>";
      }
      h_ += "</tr>";
    }
    h_ += "</table>";
    Image(seg / "background.png", "background (every object inpainted)", "thumb");
    Prov("scene", "Masks and inpainting");
  }

  void SceneSection() {
    if (!scene_) return;
    h_ += "<h2>Scene</h2>";
    if (const ReportStage* c = Stage("context")) Image(c->dir / "axes.png", "object axes (x red, y green, z blue)", "main");
    h_ += "<div>" + TopDownSvg(*scene_) + " " + SideViewSvg(*scene_) + "</div>";
    h_ += fmt::format("<p>World frame from <code>{}</code>; scene extent {} × {} × {} cm.</p>",
                      E(scene_->frame_source), Cm(scene_->SceneSize().x()), Cm(scene_->SceneSize().y()),
                      Cm(scene_->SceneSize().z()));
    h_ += "<table><tr><th>id</th><th>name</th><th>centre (cm)</th><th>W × D × H (cm)</th><th>x axis</th>"
          "<th>y axis</th><th>z axis</th><th>tilt (°)</th><th>mesh</th></tr>";
    for (const SceneObject& o : scene_->objects) {
      h_ += fmt::format("<tr><td>{}</td><td>{}</td>", o.id, E(o.name));
      if (!o.ok) {
        h_ += "<td colspan=\"7\" class=\"err\">not reconstructed: " + E(o.failure_reason) + "</td></tr>";
        continue;
      }
      h_ += fmt::format("<td>{}</td><td>{} × {} × {}</td>", Vec(100 * o.Center(), 1), Cm(o.size_m.x()),
                        Cm(o.size_m.y()), Cm(o.size_m.z()));
      for (int i = 0; i < 3; ++i)
        h_ += fmt::format("<td>{} ({})</td>", Vec(o.Axis(i), 3), E(AxisDirectionWord(o.Axis(i))));
      h_ += fmt::format("<td>{}</td><td>{}</td></tr>", FormatFixed(o.tilt_rad * 180 / M_PI, 1), E(o.mesh_source));
    }
    h_ += "</table>";
    Prov("scene", "Centres, sizes, axes and tilts");
  }

  void Context() {
    const ReportStage* s = Stage("context");
    if (!s || !fs::exists(s->dir / "context.txt")) return;
    h_ += "<h2>Spatial context</h2><pre>" + E(ReadFileBytes(s->dir / "context.txt")) + "</pre>";
    if (const ReportStage* sc = Stage("scene"); sc && fs::exists(sc->dir / "vlm_context.txt"))
      h_ += "<p>The VLM's context:</p><pre>" + E(ReadFileBytes(sc->dir / "vlm_context.txt")) + "</pre>";
    Prov("context", "The context text and the axes image");
  }

  void Answers() {
    const ReportStage* s = Stage("answers");
    if (!s || !fs::exists(s->dir / "answers.json")) return;
    const nlohmann::json doc = ReadJsonFile(s->dir / "answers.json");
    const auto& answers = doc.value("answers", nlohmann::json::array());
    bool vlm = false;
    for (const auto& a : answers) vlm = vlm || a.contains("vlm");
    h_ += "<h2>Questions</h2><table><tr><th>question</th><th>geometric answer</th><th>evidence</th>"
          "<th>template</th>";
    if (vlm) h_ += "<th>VLM answer</th>";
    h_ += "</tr>";
    for (const auto& a : answers) {
      const auto& g = a.value("geometric", nlohmann::json::object());
      h_ += "<tr><td>" + E(Str(a, "question")) + "</td>";
      if (g.contains("error")) {
        h_ += "<td colspan=\"3\" class=\"err\">" + E(Str(g, "error")) + "</td>";
      } else {
        h_ += "<td>" + E(Str(g, "answer")) + "</td><td>" + E(Str(g, "evidence")) + "</td><td>" +
              E(Str(g, "template")) + "</td>";
      }
      if (vlm) {
        const auto& v = a.value("vlm", nlohmann::json::object());
        if (v.contains("error"))
          h_ += "<td class=\"err\">" + E(Str(v, "error")) + "</td>";
        else
          h_ += "<td>" + E(Str(v, "answer")) + (Str(v, "reasoning").empty() ? "" : "<br/><span class=\"prov\">" + E(Str(v, "reasoning")) + "</span>") + "</td>";
      }
      h_ += "</tr>";
    }
    h_ += "</table>";
    Prov("answers", "Answers (the geometric answerer reads the scene's numbers; the evidence lists them)");
  }

  void Plan() {
    const ReportStage* s = Stage("plan");
    if (!s || !fs::exists(s->dir / "plan.json")) return;
    const nlohmann::json plan = ReadJsonFile(s->dir / "plan.json");
    h_ += "<h2>Plan and trajectory</h2>";
    h_ += "<p>Task: " + E(Str(plan, "task_name")) +
          fmt::format("; manipulating object {}.</p>", plan.value("manipulating_object", nlohmann::json()).dump());
    h_ += "<ol>";
    const nlohmann::json steps = plan.value("steps", nlohmann::json::array());
    for (const auto& step : steps) h_ += "<li><code>" + E(step.dump()) + "</code></li>";
    h_ += "</ol>";
    if (scene_ && path_) h_ += "<div>" + TopDownSvg(*scene_, path_) + " " + SideViewSvg(*scene_, path_) + "</div>";
    std::vector<fs::path> frames;
    if (fs::is_directory(s->dir / "frames"))
      for (const auto& e : fs::directory_iterator(s->dir / "frames")) frames.push_back(e.path());
    std::sort(frames.begin(), frames.end(), [](const fs::path& a, const fs::path& b) {
      return a.string().size() != b.string().size() ? a.string().size() < b.string().size() : a < b;
    });
    if (!frames.empty()) h_ += "<div>";
    for (const fs::path& f : frames) Image(f, "execution " + f.stem().string(), "thumb");
    if (!frames.empty()) h_ += "</div>";
    Media(s->dir);
    Prov("plan", "The trajectory");
  }

  // The VLM's proposed tasks (tasks.json), each with its status, and for a
  // planned one its path over the top-down map and its video.
  void Tasks() {
    const ReportStage* s = Stage("tasks");
    if (!s || !fs::exists(s->dir / "tasks.json")) return;
    const nlohmann::json tasks = ReadJsonFile(s->dir / "tasks.json");
    h_ += "<h2>Proposed tasks</h2><table><tr><th>task</th><th>object → with</th><th>description</th>"
          "<th>outcome</th></tr>";
    for (const auto& t : tasks.value("tasks", nlohmann::json::array())) {
      const bool planned = Str(t, "status") == "planned";
      const std::string outcome =
          planned ? fmt::format("planned: {} steps, path {} cm, {} s", t.value("steps", 0),
                                FormatFixed(100 * Num(t, "path_length_m"), 1), FormatFixed(Num(t, "duration_s"), 2))
                  : "failed: " + Str(t, "error");
      h_ += "<tr><td>" + E(Str(t, "name")) + "</td><td>" +
            fmt::format("{} → {}", t.value("manipulating_object", -1), t.value("interacting_object", -1)) +
            "</td><td>" + E(Str(t, "description")) + "</td><td>" + E(outcome) + "</td></tr>";
    }
    h_ += "</table>";
    for (const auto& o : tasks.value("objects", nlohmann::json::array()))
      if (o.contains("error"))
        h_ += "<p>Object " + std::to_string(o.value("id", -1)) + ": no tasks: " + E(Str(o, "error")) + "</p>";
    for (const auto& t : tasks.value("tasks", nlohmann::json::array())) {
      const fs::path dir = s->dir / "tasks" / Str(t, "folder");
      if (Str(t, "status") != "planned" || !fs::exists(dir / "trajectory.json")) continue;
      h_ += "<h3>" + E(Str(t, "name")) + "</h3>";
      if (scene_) h_ += "<div>" + TopDownSvg(*scene_, PathOf(dir / "trajectory.json")) + "</div>";
      Media(dir);
    }
    Prov("tasks", "Tasks proposed and motion-planned by the VLM, each trajectory planned by RRT*");
  }

  void Timings() {
    h_ += "<h2>Stage timings</h2><table><tr><th>stage</th><th>ran at (UTC)</th><th>took (s)</th><th>why it ran</th>"
          "</tr>";
    for (const ReportStage& s : stages_) {
      const nlohmann::json m = Manifest(s);
      if (m.empty()) continue;
      h_ += "<tr><td>" + E(s.dir.filename().string()) + "</td><td>" + E(Str(m, "started_utc")) + "</td><td>" +
            FormatFixed(Num(m, "elapsed_s"), 2) + "</td><td>" + E(Str(m, "why_run")) + "</td></tr>";
    }
    h_ += "</table>";
  }

  void Provenance() {
    h_ += "<h2>Provenance</h2><table><tr><th>stage</th><th>backend</th><th>parameters</th><th>inputs (SHA-256)</th>"
          "</tr>";
    for (const ReportStage& s : stages_) {
      const nlohmann::json m = Manifest(s);
      if (m.empty()) continue;
      std::string inputs;
      const nlohmann::json digests = m.value("inputs", nlohmann::json::object());
      for (const auto& [key, digest] : digests.items())
        inputs += "<code>" + E(key) + "</code> " + E(digest.is_string() ? digest.get<std::string>().substr(0, 12) : digest.dump()) + "<br/>";
      h_ += "<tr><td>" + E(s.dir.filename().string()) + "</td><td>" + E(Str(m, "backend")) +
            "</td><td><code>" + E(m.value("parameters", nlohmann::json::object()).dump()) + "</code></td><td>" +
            inputs + "</td></tr>";
    }
    h_ += "</table>";
    if (scene_) {
      h_ += "<p class=\"prov\">Per object: mesh source, template view and score, scale calibration.</p><table>"
            "<tr><th>id</th><th>mesh</th><th>template view</th><th>template score</th><th>scale ratio</th>"
            "<th>placement depth (cm)</th></tr>";
      for (const SceneObject& o : scene_->objects) {
        if (!o.ok) continue;
        h_ += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>", o.id,
                          E(o.mesh_source), o.template_match.used ? std::to_string(o.template_match.view_index) : "—",
                          o.template_match.used ? FormatFixed(o.template_match.score, 4) : "—",
                          FormatFixed(o.scale_ratio, 3), Cm(o.placement_depth_m));
      }
      h_ += "</table>";
    }
  }

  fs::path out_;
  const std::vector<ReportStage>& stages_;
  std::string h_;
  std::optional<Scene> scene_;
  std::optional<MapPath> path_;
};

}  // namespace

std::string RenderRunReport(const fs::path& out, const std::vector<ReportStage>& stages) {
  try {
    return Report(out, stages).Render();
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: a stage file holds something unexpected: {}", out.string(), e.what()));
  }
}

void WriteRunReport(const fs::path& out, const std::vector<ReportStage>& stages) {
  WriteFileAtomic(out / "report.html", RenderRunReport(out, stages));
}

}  // namespace spatialpin
