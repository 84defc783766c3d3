#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "spatialpin/pipeline/scene_pipeline.h"
#include "spatialpin/serve/scene_store.h"

namespace spatialpin::serve {

struct ServerOptions {
  size_t max_request_bytes = 32u << 20;  // larger bodies get 413
  int read_timeout_s = 20;               // per socket read / write
  int write_timeout_s = 20;
  // A request must arrive whole within this of its first byte, and its reply
  // be taken within this of the reply's first byte (a client trickling bytes
  // cannot hold a connection thread longer); computing is not counted.
  double request_timeout_s = 60;
  int threads = 8;         // requests served at once
  size_t max_scenes = 64;  // the scene store's capacity (least recently used dropped)
  // Turns a request's frame (its parts, written out) into its scene, with
  // every scene option, the config file, ablations and the VLM stages.
  // Required; shared by every request thread; what it throws becomes a 422.
  const ScenePipeline* pipeline = nullptr;
  // One line per request ("POST /v1/ask 200"), from the serving thread; null: none.
  std::function<void(const std::string&)> access_log;
};

// The JSON REST API over cpp-httplib:
//   GET  /healthz    {"status": "ok", "scenes", "max_scenes", "version"}
//   POST /v1/scene   multipart (request_frame.h's parts)
//                    -> {"scene_id", "scene": scene.json's schema, "vlm_context"?: text,
//                        "glb": URL of the whole scene, "meshes": {"<object id>": URL}}
//   GET  /v1/scene/ID                  the same body again
//   GET  /v1/scene/ID/scene.glb        every reconstructed object (model/gltf-binary)
//   GET  /v1/scene/ID/mesh/OBJ.glb     one object's placed mesh
//        GLB vertices are the scene's world frame (metres, z up); the root
//        node turns it y-up for glTF viewers, as scene.glb does.
//   POST /v1/ask     {"scene_id" | "scene": scene.json, "questions": [..]}
//                    -> {"scene_id"?, "answers": [AnswerToJson | {"question", "error": {"code", "message"}}]}
//   POST /v1/plan    {"scene_id", "plan": text | motion-plan JSON, "object"?, "seed"?}
//                    -> {"scene_id", "plan": motion-plan JSON, "trajectory": trajectory JSON}
// Every refusal is one JSON body {"error": {"code", "message"}}: 400 bad
// JSON, multipart or parts; 404 unknown path or scene id; 405 wrong method;
// 413 body over the limit; 422 a frame or plan that cannot be reconstructed
// or planned; 500 an internal error. Requests share nothing but the store.
// Throws spatialpin::Error for threads < 1, a request timeout outside
// [0.001, 86400] s, or no pipeline.
class SpatialServer {
 public:
  explicit SpatialServer(ServerOptions options = {});
  ~SpatialServer();
  SpatialServer(const SpatialServer&) = delete;
  SpatialServer& operator=(const SpatialServer&) = delete;

  // Binds `host`:`port` (0: one the OS picks) and returns the port. Throws
  // spatialpin::Error when it cannot.
  int Bind(const std::string& host, int port);
  // Serves until Stop(); returns after the requests in flight finished.
  void Listen();
  // Safe from any thread (not from a signal handler), also before Listen.
  void Stop();
  bool IsRunning() const;

  SceneStore& store();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace spatialpin::serve
