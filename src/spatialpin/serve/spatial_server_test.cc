// The server through a real cpp-httplib client on loopback.

#include "spatialpin/serve/spatial_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "spatialpin/batch/batch_test_frames.h"
#include "spatialpin/eval/vqa/bench_question.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/plan/motion_plan.h"
#include "spatialpin/plan/trajectory.h"
#include "spatialpin/plan/waypoints.h"
#include "spatialpin/reason/geometric_answerer.h"
#include "spatialpin/scene/scene_json.h"
#include "spatialpin/util/temp_dir_test.h"

#include <tiny_gltf.h>
#include "spatialpin/models/backends/fake_openai_server_test.h"  // last: httplib

namespace spatialpin::serve {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

// A frame folder's files as /v1/scene parts.
httplib::MultipartFormDataItems PartsOf(const fs::path& frame) {
  httplib::MultipartFormDataItems items = {
      {"image", ReadFileBytes(frame / "rgb.png"), "rgb.png", "image/png"},
      {"depth", ReadFileBytes(frame / "depth.png"), "depth.png", "image/png"},
      {"camera", ReadFileBytes(frame / "camera.json"), "camera.json", "application/json"},
      {"objects", ReadFileBytes(frame / "objects.json"), "objects.json", "application/json"}};
  for (const auto& e : fs::directory_iterator(frame / "masks"))
    items.push_back({e.path().stem().string(), ReadFileBytes(e.path()), e.path().filename().string(), "image/png"});
  return items;
}

class Server : public spatialpin::testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    batch::testing::WriteSmallSynthFrames(dir_ / "synth", 3);
  }
  void TearDown() override {
    if (server_) {
      server_->Stop();
      thread_.join();
    }
    TempDirTest::TearDown();
  }

  void Start(ServerOptions options = {}) {
    if (!options.pipeline) options.pipeline = &batch::testing::FastPipeline();
    server_ = std::make_unique<SpatialServer>(std::move(options));
    port_ = server_->Bind("127.0.0.1", 0);
    thread_ = std::thread([this] { server_->Listen(); });
    while (!server_->IsRunning()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  httplib::Client Client() {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(60, 0);
    return c;
  }
  fs::path Frame(int i) { return dir_ / "synth" / fmt::format("scene_{:04d}", i); }

  // What the library computes for frame i, as `spatialpin scene` would
  // without the synth frame's amodal masks (the API takes none) and, unless
  // `meshes`, without its meshes.
  Scene Expected(int i, bool meshes = false) {
    spatialpin::Frame frame = LoadFrame(Frame(i));
    if (!meshes) frame.mesh_paths.clear();
    frame.amodal_masks.clear();
    return ReconstructScene(frame, batch::testing::FastReconstruct());
  }
  std::string FirstQuestion(int i) { return vqa::ReadJsonLines(Frame(i) / "questions.jsonl")[0]["question"]; }

  // The response's one error body, checked for its shape.
  static json ErrorOf(const httplib::Result& r, int status) {
    if (!r) return {{"transport_error", httplib::to_string(r.error())}};
    EXPECT_EQ(r->status, status) << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
    const json body = json::parse(r->body, nullptr, false);
    EXPECT_TRUE(body.contains("error")) << r->body;
    if (!body.contains("error")) return {};
    EXPECT_TRUE(body["error"]["code"].is_string());
    EXPECT_TRUE(body["error"]["message"].is_string());
    return body["error"];
  }

  std::unique_ptr<SpatialServer> server_;
  std::thread thread_;
  int port_ = 0;
};

TEST_F(Server, HealthzSaysOk) {
  Start();
  auto c = Client();
  const auto r = c.Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  const json j = json::parse(r->body);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["scenes"], 0);
}

// A raw connection to the server that has sent `text` (a request's start
// and nothing more); -1 when it could not connect or send.
int ConnectAndSend(int port, const std::string& text) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd < 0 || ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::send(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
    if (fd >= 0) ::close(fd);
    return -1;
  }
  return fd;
}

TEST_F(Server, SlowClientsDoNotKeepHealthzFromAnswering) {
  ServerOptions o;
  o.threads = 2;
  Start(o);
  // Ten slow-loris connections: a request line and one header, then nothing (issue 16: /healthz once waited 60 s).
  std::vector<int> slow;
  for (int i = 0; i < 10; ++i) {
    const int fd = ConnectAndSend(port_, "POST /v1/ask HTTP/1.1\r\nHost: x\r\n");
    ASSERT_GE(fd, 0);
    slow.push_back(fd);
  }
  auto c = Client();
  c.set_read_timeout(5, 0);  // far beyond a free server's reply, far below the 20 s read timeout
  const auto r = c.Get("/healthz");
  ASSERT_TRUE(r) << httplib::to_string(r.error());
  EXPECT_EQ(r->status, 200);
  for (const int fd : slow) ::close(fd);
}

// More slow-loris clients than the server has connection threads, each
// trickling a header byte every 200 ms (so the 20 s read timeout never ends
// them): the request timeout does, and /healthz answers. Without it they
// would hold every thread for as long as they trickle (here until the end).
TEST_F(Server, TricklingClientsAreCutAtTheRequestTimeout) {
  ServerOptions o;
  o.threads = 1;  // 33 connection threads with the spare ones
  o.request_timeout_s = 1;
  Start(o);
  std::vector<int> slow;
  for (int i = 0; i < 40; ++i) {
    const int fd = ConnectAndSend(port_, "POST /v1/ask HTTP/1.1\r\nX-Slow: ");
    ASSERT_GE(fd, 0);
    slow.push_back(fd);
  }
  std::atomic<bool> done{false};
  std::thread trickle([&] {
    for (int round = 0; round < 600 && !done; ++round) {  // 120 s at most
      for (const int fd : slow) ::send(fd, "a", 1, MSG_NOSIGNAL | MSG_DONTWAIT);  // closed ones just fail
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  });
  const auto start = std::chrono::steady_clock::now();
  auto c = Client();
  const auto r = c.Get("/healthz");
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  done = true;
  trickle.join();
  ASSERT_TRUE(r) << httplib::to_string(r.error());
  EXPECT_EQ(r->status, 200);
  EXPECT_LT(waited, 30.0);  // ~1-2 s; a wide margin for a loaded machine, far below the trickle's 120 s
  // Each slow client got a 408 naming the timeout, and its connection closed.
  const timeval wait_at_most{30, 0};  // a server that never closed it fails here instead of hanging
  ::setsockopt(slow[0], SOL_SOCKET, SO_RCVTIMEO, &wait_at_most, sizeof wait_at_most);
  std::string reply;
  char buffer[4096];
  for (ssize_t n; (n = ::recv(slow[0], buffer, sizeof buffer, 0)) > 0;) reply.append(buffer, static_cast<size_t>(n));
  EXPECT_THAT(reply, HasSubstr("HTTP/1.1 408"));
  EXPECT_THAT(reply, HasSubstr("request timeout of 1 s"));
  for (const int fd : slow) ::close(fd);
}

TEST_F(Server, SceneThenAskThenPlanMatchTheLibrary) {
  Start();
  auto c = Client();
  const auto posted = c.Post("/v1/scene", PartsOf(Frame(0)));
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 200) << posted->body;
  const json body = json::parse(posted->body);
  const std::string id = body["scene_id"];
  EXPECT_EQ(id.size(), 32u);
  const Scene expected = Expected(0);
  const json direct = SceneToJson(expected);
  ASSERT_EQ(body["scene"]["objects"].size(), direct["objects"].size());
  for (size_t k = 0; k < direct["objects"].size(); ++k) {
    for (const char* field : {"id", "name", "status"})
      EXPECT_EQ(body["scene"]["objects"][k][field], direct["objects"][k][field]) << field;
    for (const char* field : {"center_m", "size_m"})
      for (size_t d = 0; d < 3; ++d)
        EXPECT_NEAR(body["scene"]["objects"][k][field][d].get<double>(), direct["objects"][k][field][d].get<double>(),
                    1e-12);
  }
  EXPECT_EQ(body["scene"]["schema"], kSceneSchema);
  // The response is scene.json's schema: it reads back.
  EXPECT_EQ(SceneFromJson(body["scene"], "response").objects.size(), expected.objects.size());

  const std::string q = FirstQuestion(0);
  const auto asked = c.Post("/v1/ask", json({{"scene_id", id}, {"questions", {q, "is object 99 above object 0?"}}}).dump(),
                            "application/json");
  ASSERT_TRUE(asked);
  ASSERT_EQ(asked->status, 200) << asked->body;
  const json answers = json::parse(asked->body)["answers"];
  ASSERT_EQ(answers.size(), 2u);
  EXPECT_EQ(answers[0], AnswerToJson(q, AnswerGeometric(expected, q)));
  EXPECT_EQ(answers[1]["question"], "is object 99 above object 0?");

  // An inline scene instead of an id.
  const auto inline_ask =
      c.Post("/v1/ask", json({{"scene", body["scene"]}, {"questions", {q}}}).dump(), "application/json");
  ASSERT_TRUE(inline_ask);
  EXPECT_EQ(inline_ask->status, 200) << inline_ask->body;
  EXPECT_EQ(json::parse(inline_ask->body)["answers"].size(), 1u);

  const SceneObject* mover = nullptr;
  for (const SceneObject& o : expected.objects)
    if (o.ok && !mover) mover = &o;
  ASSERT_NE(mover, nullptr);
  const std::string plan_text = fmt::format("rotate_self: Rotate Obj [{}] around its z axis by 40 degrees", mover->id);
  const auto planned =
      c.Post("/v1/plan", json({{"scene_id", id}, {"plan", plan_text}, {"seed", 3}}).dump(), "application/json");
  ASSERT_TRUE(planned);
  ASSERT_EQ(planned->status, 200) << planned->body;
  const json trajectory = json::parse(planned->body)["trajectory"];
  MotionPlan plan = ParseMotionPlanText(plan_text, "test");
  ValidateMotionPlan(plan, expected, -1, "test");
  TrajectoryOptions topt;
  topt.seed = 3;
  const json local = TrajectoryToJson(PlanTrajectory(expected, mover->id, PlanWaypoints(plan, expected), topt));
  EXPECT_EQ(trajectory["object"], mover->id);
  EXPECT_EQ(trajectory["poses"], local["poses"]);
  EXPECT_EQ(trajectory["waypoints"], local["waypoints"]);
}

// A served GLB's one mesh: its POSITION accessor's count and bounds.
struct GlbMesh {
  size_t vertices = 0;
  std::vector<double> min, max;
};
std::vector<GlbMesh> ReadGlb(const std::string& bytes) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  EXPECT_TRUE(loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                          static_cast<unsigned>(bytes.size())))
      << err;
  std::vector<GlbMesh> meshes;
  for (const auto& m : model.meshes) {
    const auto& a = model.accessors.at(m.primitives.at(0).attributes.at("POSITION"));
    meshes.push_back({a.count, a.minValues, a.maxValues});
  }
  return meshes;
}

TEST_F(Server, MeshesComeBackAsGlbInTheWorldFrame) {
  Start();
  auto c = Client();
  const auto posted = c.Post("/v1/scene", PartsOf(Frame(0)));
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 200) << posted->body;
  const json body = json::parse(posted->body);
  const std::string id = body["scene_id"];
  const Scene expected = Expected(0);
  int with_mesh = 0;
  for (const SceneObject& o : expected.objects) {
    if (!o.ok) continue;
    ++with_mesh;
    const std::string url = fmt::format("/v1/scene/{}/mesh/{}.glb", id, o.id);
    ASSERT_EQ(body["meshes"][std::to_string(o.id)], url);
    const auto glb = c.Get(url);
    ASSERT_TRUE(glb);
    ASSERT_EQ(glb->status, 200) << glb->body;
    EXPECT_EQ(glb->get_header_value("Content-Type"), "model/gltf-binary");
    const auto meshes = ReadGlb(glb->body);
    ASSERT_EQ(meshes.size(), 1u);
    EXPECT_EQ(meshes[0].vertices, o.mesh_world.vertices.size());
    // The vertices are the world frame's (metres), as the object's box says.
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
    for (const auto& v : o.mesh_world.vertices) {
      lo = lo.cwiseMin(v.cast<double>());
      hi = hi.cwiseMax(v.cast<double>());
    }
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(meshes[0].min.at(d), lo[d], 1e-5);
      EXPECT_NEAR(meshes[0].max.at(d), hi[d], 1e-5);
    }
  }
  ASSERT_GT(with_mesh, 0);
  EXPECT_EQ(body["meshes"].size(), static_cast<size_t>(with_mesh));
  const auto whole = c.Get(body["glb"].get<std::string>());
  ASSERT_TRUE(whole);
  ASSERT_EQ(whole->status, 200);
  EXPECT_EQ(ReadGlb(whole->body).size(), static_cast<size_t>(with_mesh));
  // The scene again by its id; unknown ids and objects are JSON 404s.
  const auto again = c.Get(fmt::format("/v1/scene/{}", id));
  ASSERT_TRUE(again);
  EXPECT_EQ(json::parse(again->body), body);
  EXPECT_EQ(ErrorOf(c.Get(fmt::format("/v1/scene/{}/mesh/99.glb", id)), 404)["code"], "no_mesh");
  EXPECT_EQ(ErrorOf(c.Get(fmt::format("/v1/scene/{:032x}/scene.glb", 7)), 404)["code"], "unknown_scene");
  EXPECT_EQ(ErrorOf(c.Get("/v1/scene/short/scene.glb"), 404)["code"], "not_found");
}

TEST_F(Server, UploadedMeshesAreTheObjectsModels) {
  Start();
  auto c = Client();
  auto parts = PartsOf(Frame(0));
  for (const auto& e : fs::directory_iterator(Frame(0) / "meshes"))
    parts.push_back({"mesh_" + e.path().stem().string().substr(4), ReadFileBytes(e.path()), e.path().filename().string(),
                     "application/octet-stream"});
  const auto posted = c.Post("/v1/scene", parts);
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 200) << posted->body;
  const json got = json::parse(posted->body)["scene"];
  const json direct = SceneToJson(Expected(0, true));
  ASSERT_EQ(got["objects"].size(), direct["objects"].size());
  for (size_t k = 0; k < direct["objects"].size(); ++k) {
    EXPECT_EQ(got["objects"][k]["mesh"]["source"], "given");
    for (size_t d = 0; d < 3; ++d)
      EXPECT_NEAR(got["objects"][k]["center_m"][d].get<double>(), direct["objects"][k]["center_m"][d].get<double>(),
                  1e-12);
  }
  // Not a mesh: 400 naming the part. A mesh that does not parse fails its
  // object alone, the reason naming the part and no server path.
  const int first = direct["objects"][0]["id"];
  const std::string part = fmt::format("mesh_{}", first);
  auto not_mesh = PartsOf(Frame(0));
  not_mesh.push_back({part, "\x01\x02 binary junk", "m.bin", "application/octet-stream"});
  EXPECT_THAT(ErrorOf(c.Post("/v1/scene", not_mesh), 400)["message"].get<std::string>(), HasSubstr("part '" + part + "'"));
  auto broken = PartsOf(Frame(0));
  broken.push_back({part, "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n", "m.ply", "text/plain"});
  const auto unreadable = c.Post("/v1/scene", broken);
  ASSERT_TRUE(unreadable);
  ASSERT_EQ(unreadable->status, 200) << unreadable->body;
  const json object = json::parse(unreadable->body)["scene"]["objects"][0];
  EXPECT_EQ(object["status"], "failed");
  EXPECT_THAT(object["reason"].get<std::string>(), HasSubstr("part '" + part + "'"));
  EXPECT_THAT(unreadable->body, ::testing::Not(HasSubstr("spatialpin-serve-")));
}

TEST_F(Server, EveryBadRequestGetsOneJsonError) {
  ServerOptions options;
  options.max_request_bytes = 64 * 1024;
  Start(options);
  auto c = Client();
  const auto post_json = [&](const std::string& path, const std::string& body) {
    return c.Post(path.c_str(), body, "application/json");
  };
  EXPECT_EQ(ErrorOf(post_json("/v1/ask", "{\"scene_id\": "), 400)["code"], "malformed_json");
  EXPECT_EQ(ErrorOf(post_json("/v1/ask", "[1, 2]"), 400)["code"], "malformed_json");
  // Not UTF-8 (issue 16: a bare 500, the error quoting the bad byte could not be written as JSON).
  EXPECT_EQ(ErrorOf(post_json("/v1/ask", "{\"questions\": [\"How far\xff?\"]}"), 400)["code"], "malformed_json");
  EXPECT_EQ(ErrorOf(post_json("/v1/ask", "{\"questions\": [\"q\"]}"), 400)["code"], "bad_request");
  EXPECT_THAT(ErrorOf(post_json("/v1/ask", "{\"scene_id\": \"x\", \"questions\": []}"), 400)["message"].dump(),
              HasSubstr("at least one question"));
  const json unknown = ErrorOf(post_json("/v1/ask", "{\"scene_id\": \"feedbeef\", \"questions\": [\"q\"]}"), 404);
  EXPECT_EQ(unknown["code"], "unknown_scene");
  EXPECT_THAT(unknown["message"].get<std::string>(), HasSubstr("feedbeef"));
  EXPECT_EQ(ErrorOf(post_json("/v1/plan", "{\"scene_id\": \"feedbeef\", \"plan\": \"x\"}"), 404)["code"], "unknown_scene");
  EXPECT_EQ(ErrorOf(post_json("/v1/ask", "{\"scene\": {\"objects\": 3}, \"questions\": [\"q\"]}"), 400)["code"],
            "bad_request");

  // /v1/scene: not multipart, no image, corrupt image, sizes that disagree, unknown part, no depth.
  EXPECT_EQ(ErrorOf(post_json("/v1/scene", "{}"), 400)["code"], "expected_multipart");
  auto parts = PartsOf(Frame(0));
  const auto without = [&](const std::string& name) {
    auto p = parts;
    p.erase(std::remove_if(p.begin(), p.end(), [&](const auto& x) { return x.name == name; }), p.end());
    return p;
  };
  EXPECT_EQ(ErrorOf(c.Post("/v1/scene", without("image")), 400)["code"], "missing_part");
  auto corrupt = parts;
  corrupt[0].content = std::string("\x89PNG\r\n\x1a\n", 8) + "garbage";
  const json bad_image = ErrorOf(c.Post("/v1/scene", corrupt), 400);
  EXPECT_EQ(bad_image["code"], "bad_frame");
  EXPECT_THAT(bad_image["message"].get<std::string>(), HasSubstr("part 'image'"));
  EXPECT_THAT(bad_image["message"].get<std::string>(), ::testing::Not(HasSubstr("spatialpin-serve-")));
  auto wrong_size = parts;
  wrong_size[1].content = ReadFileBytes(Frame(0) / "masks" / fs::directory_iterator(Frame(0) / "masks")->path().filename());
  const json bad_depth = ErrorOf(c.Post("/v1/scene", wrong_size), 400);
  EXPECT_THAT(bad_depth["message"].get<std::string>(), HasSubstr("part 'depth'"));
  auto extra = parts;
  extra.push_back({"thermal", "x", "t.png", "image/png"});
  EXPECT_THAT(ErrorOf(c.Post("/v1/scene", extra), 400)["message"].get<std::string>(), HasSubstr("part 'thermal'"));
  auto twice = parts;
  twice.push_back(parts[0]);
  EXPECT_THAT(ErrorOf(c.Post("/v1/scene", twice), 400)["message"].get<std::string>(), HasSubstr("given twice"));
  EXPECT_EQ(ErrorOf(c.Post("/v1/scene", without("depth")), 422)["code"], "cannot_reconstruct");
  EXPECT_EQ(ErrorOf(c.Post("/v1/scene", "--xyz\r\nnot a part", "multipart/form-data; boundary=xyz"), 400)["code"],
            "malformed_request");

  // Over the size limit, as JSON and as multipart.
  const std::string big(100 * 1024, ' ');
  const json too_large = ErrorOf(post_json("/v1/ask", "{\"pad\": \"" + big + "\"}"), 413);
  EXPECT_EQ(too_large["code"], "too_large");
  EXPECT_THAT(too_large["message"].get<std::string>(), HasSubstr("65536"));
  auto huge = parts;
  huge[0].content += big;
  EXPECT_EQ(ErrorOf(c.Post("/v1/scene", huge), 413)["code"], "too_large");

  // Wrong method, unknown path.
  const auto get_ask = c.Get("/v1/ask");
  EXPECT_EQ(ErrorOf(get_ask, 405)["code"], "method_not_allowed");
  EXPECT_EQ(get_ask->get_header_value("Allow"), "POST");
  EXPECT_EQ(ErrorOf(post_json("/healthz", "{}"), 405)["code"], "method_not_allowed");
  EXPECT_EQ(ErrorOf(c.Get("/v2/everything"), 404)["code"], "not_found");
  // Methods no route serves (issue 16: once 400 or 404).
  EXPECT_EQ(ErrorOf(c.Delete("/v1/scene/0123456789abcdef"), 405)["code"], "method_not_allowed");
  EXPECT_EQ(ErrorOf(c.Options("/v1/ask"), 405)["code"], "method_not_allowed");
  EXPECT_EQ(ErrorOf(c.send([] {
                      httplib::Request r;
                      r.method = "TRACE";
                      r.path = "/healthz";
                      return r;
                    }()),
                    405)["code"],
            "method_not_allowed");

  // And it is still serving.
  const auto health = c.Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

TEST_F(Server, APlanItCannotUseIsA400) {
  Start();
  auto c = Client();
  const auto posted = c.Post("/v1/scene", PartsOf(Frame(0)));
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 200);
  const std::string id = json::parse(posted->body)["scene_id"];
  const auto post_plan = [&](const json& plan) {
    return c.Post("/v1/plan", json({{"scene_id", id}, {"plan", plan}}).dump(), "application/json");
  };
  EXPECT_THAT(ErrorOf(post_plan("rotate_self: Rotate Obj [1] around its [z] axis"), 400)["message"].get<std::string>(),
              HasSubstr("request plan line 1"));
  EXPECT_EQ(ErrorOf(post_plan("rotate_self(77, z, 10)"), 400)["code"], "bad_request");
  EXPECT_EQ(ErrorOf(post_plan(42), 400)["code"], "bad_request");
}

// Issue 16: a 50 KB plan line crashed the server (std::regex recursion), a
// 1,000 km goal pinned a worker for ever, a 100 KB question answered 500
// bad_alloc. Each is now a clear answer, and the server goes on serving.
TEST_F(Server, HostileBodiesGetClearErrorsAndTheServerGoesOn) {
  Start();
  auto c = Client();
  const auto posted = c.Post("/v1/scene", PartsOf(Frame(0)));
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 200);
  const json scene = json::parse(posted->body);
  const std::string id = scene["scene_id"];
  std::vector<int> ok_ids;
  for (const json& o : scene["scene"]["objects"])
    if (o["status"] == "ok") ok_ids.push_back(o["id"]);
  ASSERT_GE(ok_ids.size(), 2u);
  const auto post_plan = [&](const std::string& plan) {
    return c.Post("/v1/plan", json({{"scene_id", id}, {"plan", plan}}).dump(), "application/json");
  };
  EXPECT_THAT(ErrorOf(post_plan(fmt::format("rotate_self({}, z, {})", ok_ids[0], std::string(50000, '5'))), 400)["message"]
                  .get<std::string>(),
              HasSubstr("request plan: the plan line 1 is 500"));
  EXPECT_THAT(ErrorOf(post_plan(fmt::format("translate_tar_obj({}, {}, [100000000, 0, 0])", ok_ids[0], ok_ids[1])), 422)
                  ["message"].get<std::string>(),
              HasSubstr("outside the scene's bounds"));
  std::string question = "How far apart are";
  while (question.size() < 100000) question += " the";
  const auto asked = c.Post("/v1/ask", json({{"scene_id", id}, {"questions", {question}}}).dump(), "application/json");
  ASSERT_TRUE(asked);
  ASSERT_EQ(asked->status, 200) << asked->body.substr(0, 300);
  const std::string message = json::parse(asked->body)["answers"][0]["error"]["message"];
  EXPECT_THAT(message, HasSubstr("bytes long (limit 2000)"));
  EXPECT_LT(message.size(), 1000u);
  const auto health = c.Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

TEST_F(Server, TheStoreKeepsTheMostRecentScenes) {
  ServerOptions options;
  options.max_scenes = 1;
  Start(options);
  auto c = Client();
  const auto a = c.Post("/v1/scene", PartsOf(Frame(0)));
  const auto b = c.Post("/v1/scene", PartsOf(Frame(1)));
  ASSERT_TRUE(a && b);
  const auto ask = [&](const httplib::Result& posted) {
    return c.Post("/v1/ask", json({{"scene_id", json::parse(posted->body)["scene_id"]}, {"questions", {"q"}}}).dump(),
                  "application/json");
  };
  EXPECT_EQ(ErrorOf(ask(a), 404)["code"], "unknown_scene");
  const auto kept = ask(b);
  ASSERT_TRUE(kept);
  EXPECT_EQ(kept->status, 200);
}

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * (v.size() - 1))];
}

// Concurrent clients, each posting its own frame and asking about it: every
// answer must be its own scene's (no cross-talk). The latencies are printed
// (the README quotes them), not asserted.
TEST_F(Server, TheVlmAnswererAsksTheConversationOfTheScene) {
  const int n = static_cast<int>(json::parse(ReadFileBytes(Frame(0) / "objects.json")).size());
  std::string objects;
  for (int i = 0; i < n; ++i)
    objects += fmt::format("Object {}: name=thing {}; color=red; texture=matte; location=centre\n", i, i);
  spatialpin::testing::FakeOpenAiServer vlm(
      {{200, spatialpin::testing::CompletionBody(objects)},
       {200, spatialpin::testing::CompletionBody("Visual cues: a table.\nConclusion: horizontal")},
       {200, spatialpin::testing::CompletionBody("Things stand on a table.")},
       {200, spatialpin::testing::CompletionBody("Reasoning: from the numbers.\nAnswer: 9 cm")}});
  PipelineOptions po;
  po.reconstruct = batch::testing::FastReconstruct();
  po.vlm = VlmOptions{.base_url = vlm.BaseUrl(), .model = "test-model"};
  const ScenePipeline pipeline(po);
  ServerOptions options;
  options.pipeline = &pipeline;
  Start(options);
  auto c = Client();
  const auto posted = c.Post("/v1/scene", PartsOf(Frame(0)));
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 200) << posted->body;
  const json body = json::parse(posted->body);
  EXPECT_EQ(body["vlm_context"], "Things stand on a table.");
  const std::string question = FirstQuestion(0);
  const json ask = {{"scene_id", body["scene_id"]}, {"questions", {question}}, {"answerer", "vlm"}};
  const auto asked = c.Post("/v1/ask", ask.dump(), "application/json");
  ASSERT_TRUE(asked);
  ASSERT_EQ(asked->status, 200) << asked->body;
  const json answer = json::parse(asked->body)["answers"][0];
  EXPECT_EQ(answer["answerer"], "vlm");
  EXPECT_EQ(answer["text"], "9 cm");
  EXPECT_EQ(answer["reasoning"], "from the numbers.");
  ASSERT_EQ(vlm.received().size(), 4u);
  EXPECT_THAT(vlm.received()[3].body["messages"].back()["content"].dump(),
              HasSubstr("Question about this scene: " + question));
  // A scene given inline has no conversation; an unknown answerer is refused.
  const json inline_scene = {{"scene", body["scene"]}, {"questions", {question}}, {"answerer", "vlm"}};
  EXPECT_EQ(ErrorOf(c.Post("/v1/ask", inline_scene.dump(), "application/json"), 400)["code"], "no_vlm");
  const json oracle = {{"scene_id", body["scene_id"]}, {"questions", {question}}, {"answerer", "oracle"}};
  EXPECT_THAT(ErrorOf(c.Post("/v1/ask", oracle.dump(), "application/json"), 400)["message"].get<std::string>(),
              HasSubstr("expected geometric or vlm"));
}

TEST_F(Server, ConcurrentClientsGetTheirOwnAnswers) {
  ServerOptions options;
  options.threads = 8;
  Start(options);
  constexpr int kClients = 8, kAsks = 25;
  std::vector<json> expected(3), expected_inline(3), scene_json(3);
  std::vector<std::string> questions(3);
  for (int i = 0; i < 3; ++i) {
    questions[i] = FirstQuestion(i);
    const Scene scene = Expected(i);
    scene_json[i] = SceneToJson(scene);
    expected[i] = AnswerToJson(questions[i], AnswerGeometric(scene, questions[i]));
    // scene.json carries no meshes: volumes and gaps come from the boxes.
    expected_inline[i] = AnswerToJson(questions[i], AnswerGeometric(SceneFromJson(scene_json[i], "t"), questions[i]));
  }
  std::vector<std::vector<double>> ask_ms(kClients), scene_ms(kClients);
  std::atomic<int> wrong{0}, failed{0};
  std::vector<std::thread> clients;
  for (int k = 0; k < kClients; ++k)
    clients.emplace_back([&, k] {
      auto c = Client();
      const int frame = k % 3;
      std::string id;
      if (k < 4) {  // half the clients post their scene ...
        const auto t0 = std::chrono::steady_clock::now();
        const auto posted = c.Post("/v1/scene", PartsOf(Frame(frame)));
        scene_ms[k].push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        if (!posted || posted->status != 200) {
          ++failed;
          return;
        }
        const json body = json::parse(posted->body);
        id = body["scene_id"];
        const auto glb = c.Get(body["glb"].get<std::string>());
        if (!glb || glb->status != 200 || !glb->body.starts_with("glTF")) ++failed;
      }
      for (int n = 0; n < kAsks; ++n) {
        // ... the others send it inline, as scene.json.
        const json request = id.empty() ? json({{"scene", scene_json[frame]}, {"questions", {questions[frame]}}})
                                        : json({{"scene_id", id}, {"questions", {questions[frame]}}});
        const auto t0 = std::chrono::steady_clock::now();
        const auto r = c.Post("/v1/ask", request.dump(), "application/json");
        ask_ms[k].push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        if (!r || r->status != 200) {
          ++failed;
          continue;
        }
        const json answer = json::parse(r->body)["answers"][0];
        if (answer != (id.empty() ? expected_inline[frame] : expected[frame])) ++wrong;
      }
    });
  for (auto& t : clients) t.join();
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(wrong, 0);
  std::vector<double> asks, scenes;
  for (int k = 0; k < kClients; ++k) {
    asks.insert(asks.end(), ask_ms[k].begin(), ask_ms[k].end());
    scenes.insert(scenes.end(), scene_ms[k].begin(), scene_ms[k].end());
  }
  ASSERT_EQ(asks.size(), static_cast<size_t>(kClients * kAsks));
  std::printf("[ load ] %zu /v1/ask from %d clients: p50 %.1f ms, p90 %.1f ms; %zu /v1/scene: p50 %.0f ms, max %.0f ms\n",
              asks.size(), kClients, Percentile(asks, 0.5), Percentile(asks, 0.9), scenes.size(),
              Percentile(scenes, 0.5), Percentile(scenes, 1.0));
  auto c = Client();
  const auto health = c.Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  EXPECT_EQ(json::parse(health->body)["scenes"], 4);
}

}  // namespace
}  // namespace spatialpin::serve
