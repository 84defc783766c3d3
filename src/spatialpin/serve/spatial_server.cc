#include "spatialpin/serve/spatial_server.h"

#include <fmt/format.h>

#include <atomic>
#include <algorithm>
#include <chrono>
#include <functional>
#include <semaphore>
#include <nlohmann/json.hpp>
#include <thread>

#include "spatialpin/serve/api_error.h"
#include "spatialpin/serve/request_frame.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/mesh/glb_writer.h"
#include "spatialpin/plan/plan_task.h"
#include "spatialpin/plan/motion_plan.h"
#include "spatialpin/plan/trajectory.h"
#include "spatialpin/plan/waypoints.h"
#include "spatialpin/reason/geometric_answerer.h"
#include "spatialpin/scene/scene_folder.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/scene/scene_json.h"
#include "spatialpin/util/error.h"
#include "spatialpin/serve/deadline_http_server.h"  // last: httplib, after OpenCV and Eigen

namespace spatialpin::serve {
namespace {

using nlohmann::json;

void Reply(httplib::Response& res, int status, const json& body) {
  res.status = status;
  // Replacing bad UTF-8 (a message quoting a file's bytes) instead of throwing: a reply, never a bare 500.
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
}

// A handler's JSON result or its one error body.
httplib::Server::Handler Guard(std::function<json(const httplib::Request&)> handler) {
  return [handler = std::move(handler)](const httplib::Request& req, httplib::Response& res) {
    try {
      Reply(res, 200, handler(req));
    } catch (const ApiError& e) {
      Reply(res, e.status(), ErrorBody(e.code(), e.what()));
    } catch (const Error& e) {  // a field the JSON readers rejected
      Reply(res, 400, ErrorBody("bad_request", e.what()));
    } catch (const std::exception& e) {
      Reply(res, 500, ErrorBody("internal", e.what()));
    }
  };
}

json ParseBody(const httplib::Request& req) {
  json body;
  try {
    body = json::parse(req.body);
  } catch (const json::exception& e) {
    throw ApiError(400, "malformed_json", fmt::format("the body is not JSON: {}", e.what()));
  }
  if (!body.is_object()) throw ApiError(400, "malformed_json", "the body must be a JSON object");
  return body;
}

std::vector<std::string> Questions(const JsonAt& body) {
  const JsonAt list = body["questions"];
  std::vector<std::string> questions;
  for (size_t i = 0; i < list.ArraySize(); ++i) questions.push_back(list[i].String());
  if (questions.empty()) list.Fail("must hold at least one question");
  return questions;
}

// The status of a response httplib made itself (no route, body too large,
// broken multipart) as its one error body.
std::pair<std::string, std::string> DefaultError(const httplib::Request& req, int status, const ServerOptions& o) {
  switch (status) {
    case 404:
      return {"not_found", fmt::format("no endpoint {} {}", req.method, req.path)};
    case 413:
      return {"too_large", fmt::format("the request is over the server's limit of {} bytes", o.max_request_bytes)};
    case 400:
      return {"malformed_request", "the request could not be read (bad HTTP, multipart or header)"};
    case 408:
      return {"timeout", fmt::format("the request did not arrive within the server's request timeout of {} s",
                                     o.request_timeout_s)};
    default:
      return {"http_" + std::to_string(status), fmt::format("HTTP status {}", status)};
  }
}

// The objects as one GLB file's bytes, placed as scene.glb places them.
std::string GlbBytes(const std::vector<const SceneObject*>& objects) {
  GlbScene glb;
  for (const SceneObject* o : objects)
    glb.Add(fmt::format("obj_{}_{}", o->id, o->name), o->mesh_world, GltfFromWorld());
  const TempFolder dir;
  WriteGlb(dir.path() / "mesh.glb", glb);
  return ReadFileBytes(dir.path() / "mesh.glb");
}

bool HasMesh(const SceneObject& o) { return o.ok && !o.mesh_world.vertices.empty() && !o.mesh_world.faces.empty(); }

constexpr const char* kIdPattern = "([0-9a-f]{32})";

// Connections beyond the request workers: a slow or idle client (slow loris)
// holds a pool thread while its request is read (until the request timeout),
// so /healthz and other clients get these spare threads while the workers compute.
constexpr int kSpareConnectionThreads = 32;

}  // namespace

struct SpatialServer::Impl {
  explicit Impl(ServerOptions o)
      : options(std::move(o)), store(options.max_scenes), workers(std::max(1, options.threads)) {}

  // Reconstruction, answering and planning: at most options.threads at once.
  httplib::Server::Handler Limited(std::function<json(const httplib::Request&)> handler) {
    return Guard([this, handler](const httplib::Request& r) {
      workers.acquire();
      struct Permit {
        std::counting_semaphore<>& s;
        ~Permit() { s.release(); }
      } permit{workers};
      return handler(r);
    });
  }

  json Health() const {
    return {
        {"status", "ok"}, {"scenes", store.Size()}, {"max_scenes", store.Capacity()}, {"version", SPATIALPIN_VERSION}};
  }

  std::shared_ptr<const ServedScene> FindScene(const std::string& id) {
    auto scene = store.Find(id);
    if (!scene)
      throw ApiError(404, "unknown_scene",
                     fmt::format("no scene '{}' (never made here, or dropped: the server keeps the {} most recent)", id,
                                 store.Capacity()));
    return scene;
  }

  json PostScene(const httplib::Request& req) {
    if (!req.is_multipart_form_data())
      throw ApiError(400, "expected_multipart",
                     "POST /v1/scene takes multipart/form-data: image [, depth, camera, objects, masks | obj_<id>, "
                     "mesh_<id>]");
    std::vector<RequestPart> parts;
    for (const auto& [name, file] : req.files) parts.push_back({name, file.content});
    const RequestFrame frame(parts);
    ServedScene served;
    try {
      SceneResult r = options.pipeline->Reconstruct(frame.dir());
      served = {std::move(r.scene), r.conversation ? r.conversation->Context() : "", std::move(r.conversation)};
    } catch (const std::exception& e) {
      throw ApiError(422, "cannot_reconstruct", frame.Explain(e.what()));
    }
    served.scene.frame_dir.clear();  // the request's folder, gone with it
    for (SceneObject& o : served.scene.objects) {
      o.mesh_path.clear();  // the meshes are served as URLs instead
      o.failure_reason = frame.Explain(o.failure_reason);
    }
    auto stored = std::make_shared<const ServedScene>(std::move(served));
    const std::string id = store.Add(stored);
    return SceneBody(id, *stored);
  }

  static json SceneBody(const std::string& id, const ServedScene& served) {
    json body{{"scene_id", id}, {"scene", SceneToJson(served.scene)}};
    if (!served.vlm_context.empty()) body["vlm_context"] = served.vlm_context;
    json meshes = json::object();
    for (const SceneObject& o : served.scene.objects)
      if (HasMesh(o)) meshes[std::to_string(o.id)] = fmt::format("/v1/scene/{}/mesh/{}.glb", id, o.id);
    if (!meshes.empty()) body["glb"] = fmt::format("/v1/scene/{}/scene.glb", id);
    body["meshes"] = std::move(meshes);
    return body;
  }

  void SendGlb(const httplib::Request& req, httplib::Response& res) {
    try {
      const auto served = FindScene(req.matches[1]);
      std::vector<const SceneObject*> objects;
      for (const SceneObject& o : served->scene.objects)
        if (HasMesh(o) && (req.matches.size() < 3 || std::to_string(o.id) == req.matches[2].str()))
          objects.push_back(&o);
      if (objects.empty())
        throw ApiError(404, "no_mesh",
                       req.matches.size() < 3
                           ? fmt::format("scene '{}' has no reconstructed object", req.matches[1].str())
                           : fmt::format("scene '{}' has no reconstructed object {} (see its \"meshes\")",
                                         req.matches[1].str(), req.matches[2].str()));
      res.status = 200;
      res.set_content(GlbBytes(objects), "model/gltf-binary");
    } catch (const ApiError& e) {
      Reply(res, e.status(), ErrorBody(e.code(), e.what()));
    } catch (const std::exception& e) {
      Reply(res, 500, ErrorBody("internal", e.what()));
    }
  }

  json Ask(const httplib::Request& req) {
    const json body = ParseBody(req);
    const JsonAt at(body, "request");
    if (body.contains("scene_id") == body.contains("scene"))
      throw ApiError(400, "bad_request", "give exactly one of \"scene_id\" and \"scene\" (scene.json's schema)");
    const std::vector<std::string> questions = Questions(at);
    const std::string answerer = body.contains("answerer") ? at["answerer"].String() : "geometric";
    if (answerer != "geometric" && answerer != "vlm")
      throw ApiError(400, "bad_request", fmt::format("request field 'answerer': '{}': expected geometric or vlm", answerer));
    json out = json::object();
    std::shared_ptr<const Scene> scene;
    std::shared_ptr<const VlmPipeline> conversation;
    if (body.contains("scene_id")) {
      out["scene_id"] = at["scene_id"].String();
      const auto served = FindScene(out["scene_id"]);
      scene = std::shared_ptr<const Scene>(served, &served->scene);
      conversation = served->conversation;
    } else {
      scene = std::make_shared<const Scene>(SceneFromJson(body["scene"], "request field 'scene'"));
    }
    if (answerer == "vlm" && !conversation)
      throw ApiError(400, "no_vlm",
                     "answerer 'vlm' asks the conversation of a scene this server made with its VLM (serve --vlm); "
                     "this scene has none");
    json answers = json::array();
    for (const std::string& q : questions) {
      try {
        if (answerer == "vlm") {
          const VlmAnswer a = conversation->Ask(q);
          answers.push_back({{"question", q}, {"answerer", "vlm"}, {"text", a.answer}, {"reasoning", a.reasoning}});
        } else {
          answers.push_back(AnswerToJson(q, AnswerGeometric(*scene, q)));
        }
      } catch (const Error& e) {  // names an object the scene lacks or could not reconstruct; the VLM failed
        answers.push_back({{"question", q}, {"error", {{"code", "unanswerable"}, {"message", e.what()}}}});
      }
    }
    out["answers"] = std::move(answers);
    return out;
  }

  json Plan(const httplib::Request& req) {
    const json body = ParseBody(req);
    const JsonAt at(body, "request");
    const std::string id = at["scene_id"].String();
    const auto served = FindScene(id);
    const Scene* scene = &served->scene;
    MotionPlan plan;
    const json& text = at["plan"].value();
    if (text.is_string())
      plan = ParseMotionPlanText(text.get<std::string>(), "request plan");
    else if (text.is_object())
      plan = MotionPlanFromJson(text, "request plan");
    else
      at["plan"].Fail("must be the plan text (a string) or a motion-plan JSON object");
    const auto object = at.Find("object");
    TrajectoryOptions topt;
    if (const auto seed = at.Find("seed")) topt.seed = static_cast<uint64_t>(seed->Int());
    PlannedTask task;
    try {
      task = PlanTask(std::move(plan), *scene, object ? object->Int() : -1, "request plan", topt);
    } catch (const NoPathError& e) {
      throw ApiError(422, "no_path", e.what());
    }
    return {{"scene_id", id}, {"plan", MotionPlanToJson(task.plan)}, {"trajectory", TrajectoryToJson(task.trajectory)}};
  }

  void Routes() {
    http.Get("/healthz", Guard([this](const httplib::Request&) { return Health(); }));
    http.Post("/v1/scene", Limited([this](const httplib::Request& r) { return PostScene(r); }));
    http.Get(fmt::format("/v1/scene/{}", kIdPattern),
             Guard([this](const httplib::Request& r) { return SceneBody(r.matches[1], *FindScene(r.matches[1])); }));
    const auto glb = [this](const httplib::Request& req, httplib::Response& res) { SendGlb(req, res); };
    http.Get(fmt::format("/v1/scene/{}/scene\\.glb", kIdPattern), glb);
    http.Get(fmt::format("/v1/scene/{}/mesh/(\\d{{1,9}})\\.glb", kIdPattern), glb);
    http.Post("/v1/ask", Limited([this](const httplib::Request& r) { return Ask(r); }));
    http.Post("/v1/plan", Limited([this](const httplib::Request& r) { return Plan(r); }));
    const auto wrong_method = [](const char* allowed) {
      return [allowed](const httplib::Request& req, httplib::Response& res) {
        res.set_header("Allow", allowed);
        Reply(res, 405, ErrorBody("method_not_allowed", fmt::format("{} {}: use {}", req.method, req.path, allowed)));
      };
    };
    for (const char* path : {"/healthz"}) {
      http.Post(path, wrong_method("GET"));
      http.Put(path, wrong_method("GET"));
      http.Patch(path, wrong_method("GET"));
      http.Delete(path, wrong_method("GET"));
    }
    for (const char* path : {"/v1/scene", "/v1/ask", "/v1/plan"}) {
      http.Get(path, wrong_method("POST"));
      http.Put(path, wrong_method("POST"));
      http.Patch(path, wrong_method("POST"));
      http.Delete(path, wrong_method("POST"));
    }
    http.set_error_handler([this](const httplib::Request& req, httplib::Response& res) {
      if (!res.body.empty()) return;
      if (res.status == 400 && DeadlineHttpServer::RequestTimedOut()) res.status = 408;  // httplib says 400
      // TRACE, OPTIONS, DELETE /v1/scene/ID, ...: no route takes them, whatever the path.
      if (!req.method.empty() && req.method != "GET" && req.method != "POST" && req.method != "HEAD" &&
          (res.status == 400 || res.status == 404)) {
        res.set_header("Allow", "GET, POST");
        Reply(res, 405, ErrorBody("method_not_allowed", fmt::format("{} is not served: use GET or POST", req.method)));
        return;
      }
      const auto [code, message] = DefaultError(req, res.status, options);
      Reply(res, res.status, ErrorBody(code, message));
    });
    if (options.access_log)
      http.set_logger([this](const httplib::Request& req, const httplib::Response& res) {
        options.access_log(fmt::format("{} {} {}", req.method, req.path, res.status));
      });
  }

  ServerOptions options;
  SceneStore store;
  std::counting_semaphore<> workers;
  DeadlineHttpServer http;
  std::atomic<bool> stop_requested{false}, listen_started{false}, listen_done{false};
};

SpatialServer::SpatialServer(ServerOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  const ServerOptions& o = impl_->options;
  if (o.threads < 1) throw Error(fmt::format("serve: --threads {} must be at least 1", o.threads));
  if (!(o.request_timeout_s >= 0.001 && o.request_timeout_s <= 86400))  // also NaN
    throw Error(fmt::format("serve: --request-timeout {} must be between 0.001 and 86400 seconds", o.request_timeout_s));
  if (!o.pipeline) throw Error("serve: no scene pipeline given");
  impl_->http.set_payload_max_length(o.max_request_bytes);
  impl_->http.set_read_timeout(o.read_timeout_s, 0);
  impl_->http.set_write_timeout(o.write_timeout_s, 0);
  impl_->http.set_request_timeout(std::chrono::milliseconds(static_cast<int64_t>(o.request_timeout_s * 1000)));
  const int threads = o.threads;
  impl_->http.new_task_queue = [threads] { return new httplib::ThreadPool(threads + kSpareConnectionThreads); };
  impl_->Routes();
}

SpatialServer::~SpatialServer() { Stop(); }

int SpatialServer::Bind(const std::string& host, int port) {
  const int bound = port == 0 ? impl_->http.bind_to_any_port(host) : (impl_->http.bind_to_port(host, port) ? port : -1);
  if (bound < 0)
    throw Error(fmt::format("serve: cannot listen on {}:{} (in use, or not an address of this machine)", host, port));
  return bound;
}

void SpatialServer::Listen() {
  impl_->listen_started = true;
  if (!impl_->stop_requested) impl_->http.listen_after_bind();
  impl_->listen_done = true;
}

void SpatialServer::Stop() {
  // httplib's stop() does nothing before its loop runs: a Stop racing a
  // starting Listen waits for the loop (seq_cst flags: one side sees the other).
  impl_->stop_requested = true;
  while (impl_->listen_started && !impl_->listen_done && !impl_->http.is_running())
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  impl_->http.stop();
}

bool SpatialServer::IsRunning() const { return impl_->http.is_running(); }

SceneStore& SpatialServer::store() { return impl_->store; }

}  // namespace spatialpin::serve
