// The server's JSON request bodies (/v1/ask, /v1/plan) against a real server
// on loopback holding one scene. A 500 is a finding: every refusal must be a
// 4xx naming the problem.
#include <cstdlib>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "fuzz/fuzz_support.h"
#include "spatialpin/pipeline/scene_pipeline.h"
#include "spatialpin/serve/spatial_server.h"
#include "spatialpin/plan/plan_test_scene.h"
#include "spatialpin/scene/scene_json.h"

#include <httplib.h>  // last, as the server's own sources do

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace spatialpin;
  struct Running {
    serve::SpatialServer server;
    int port = 0;
    std::string scene_id;
    std::thread thread;
    Running()
        : server([] {
            // The default pipeline: /v1/scene is not fuzzed here, only the bodies that reach a stored scene.
            static const ScenePipeline pipeline{PipelineOptions{}};
            serve::ServerOptions o;
            o.threads = 2;
            o.pipeline = &pipeline;
            return o;
          }()) {
      scene_id = server.store().Add(std::make_shared<const serve::ServedScene>(serve::ServedScene{testing::TabletopScene(), ""}));
      port = server.Bind("127.0.0.1", 0);
      thread = std::thread([this] { server.Listen(); });
    }
  };
  static Running* running = new Running();  // lives until exit: the fuzzer never returns
  httplib::Client client("127.0.0.1", running->port);
  client.set_read_timeout(30, 0);
  std::string body = fuzz::Text(data, size);
  // A body naming no scene gets the stored scene's id, so requests get past the lookup.
  nlohmann::json j = nlohmann::json::parse(body, nullptr, false);
  if (j.is_object() && !j.contains("scene_id") && !j.contains("scene")) {
    j["scene_id"] = running->scene_id;
    body = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  for (const char* path : {"/v1/ask", "/v1/plan"}) {
    const auto r = client.Post(path, body, "application/json");
    if (r && r->status >= 500) {
      std::fprintf(stderr, "%s answered %d: %s\n", path, r->status, r->body.c_str());
      std::abort();
    }
  }
  return 0;
}
