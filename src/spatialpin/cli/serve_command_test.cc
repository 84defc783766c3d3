// `spatialpin serve` as a process: it prints where it listens, serves, and
// stops cleanly on SIGTERM and SIGINT.

#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "spatialpin/cli/cli_run_test.h"
#include "spatialpin/models/backends/fake_openai_server_test.h"  // last: httplib
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin::testing {
namespace {

using spatialpin::testing::CompletionBody;
using spatialpin::testing::FakeOpenAiServer;
using spatialpin::testing::ScriptedReply;
using ::testing::HasSubstr;

namespace fs = std::filesystem;
using nlohmann::json;

class ServeCli : public TempDirTest {
 protected:
  // A started `spatialpin serve ARGS --port 0 --quiet`'s port (-1 when it printed no banner).
  static int PortOf(CliProcess& server) {
    const std::string banner = server.ReadLine();
    if (banner.find("listening on http://127.0.0.1:") == std::string::npos) return -1;
    return std::stoi(banner.substr(banner.rfind(':') + 1));
  }
  // A frame folder's files (and, with `meshes`, its meshes) as /v1/scene parts.
  static httplib::MultipartFormDataItems PartsOf(const fs::path& frame, bool meshes) {
    httplib::MultipartFormDataItems items = {{"image", ReadFileBytes(frame / "rgb.png"), "rgb.png", "image/png"},
                                             {"depth", ReadFileBytes(frame / "depth.png"), "depth.png", "image/png"},
                                             {"camera", ReadFileBytes(frame / "camera.json"), "camera.json", ""},
                                             {"objects", ReadFileBytes(frame / "objects.json"), "objects.json", ""}};
    for (const auto& e : fs::directory_iterator(frame / "masks"))
      items.push_back({e.path().stem().string(), ReadFileBytes(e.path()), e.path().filename().string(), "image/png"});
    if (meshes)
      for (const auto& e : fs::directory_iterator(frame / "meshes"))
        items.push_back(
            {"mesh_" + e.path().stem().string().substr(4), ReadFileBytes(e.path()), e.path().filename().string(), ""});
    return items;
  }
};

TEST_F(ServeCli, ServesAndStopsOnEitherSignal) {
  for (const int signal : {SIGTERM, SIGINT}) {
    CliProcess server({"serve", "--port", "0", "--quiet", "--max-request-mb", "1"}, dir_ / "serve.err");
    ASSERT_TRUE(server.started());
    const std::string banner = server.ReadLine();
    ASSERT_THAT(banner, HasSubstr("listening on http://127.0.0.1:")) << ReadFileBytes(dir_ / "serve.err");
    const int port = std::stoi(banner.substr(banner.rfind(':') + 1));
    httplib::Client client("127.0.0.1", port);
    const auto health = client.Get("/healthz");
    ASSERT_TRUE(health);
    EXPECT_EQ(health->status, 200);
    EXPECT_EQ(nlohmann::json::parse(health->body)["status"], "ok");
    const auto big = client.Post("/v1/ask", std::string(2 << 20, ' '), "application/json");
    ASSERT_TRUE(big);
    EXPECT_EQ(big->status, 413);
    server.Signal(signal);
    EXPECT_EQ(server.Wait(), 0);
    EXPECT_THAT(server.ReadLine(), HasSubstr(signal == SIGTERM ? "stopped (SIGTERM)" : "stopped (SIGINT)"));
  }
}

// /v1/scene runs the scene flags' pipeline: the VLM stages (recorded from a
// loopback OpenAI server, then replayed offline) and the reconstructor flags.
TEST_F(ServeCli, SceneRunsTheConfiguredPipelineWithItsVlm) {
  ASSERT_EQ(RunCli("synth --scenes 1 --seed 8 --width 160 --height 120 --max-objects 2 --threads 1 -o " +
                       Quote(dir_ / "synth"),
                   dir_)
                .code,
            0);
  const fs::path frame = dir_ / "synth" / "scene_0000";
  const std::string reply =
      "Object 0: name=first thing; color=red; texture=matte; location=left\n"
      "Object 1: name=second thing; color=blue; texture=glossy; location=right\n"
      "Conclusion: horizontal";
  const std::vector<std::string> common = {"serve", "--port", "0",           "--quiet",   "--icosphere-level",
                                           "1",     "--vlm",  "--vlm-model", "test-model"};
  const auto serve = [&](std::vector<std::string> extra, bool meshes) {
    std::vector<std::string> args = common;
    args.insert(args.end(), extra.begin(), extra.end());
    CliProcess server(args, dir_ / "serve.err");
    const int port = PortOf(server);
    json body;
    if (port > 0) {
      httplib::Client client("127.0.0.1", port);
      client.set_read_timeout(120, 0);
      const auto r = client.Post("/v1/scene", PartsOf(frame, meshes));
      if (r) body = json::parse(r->body);
      EXPECT_TRUE(r && r->status == 200) << (r ? r->body : "no reply");
    }
    server.Signal(SIGTERM);
    EXPECT_EQ(server.Wait(), 0) << ReadFileBytes(dir_ / "serve.err");
    return body;
  };
  json live;
  {
    FakeOpenAiServer vlm(std::vector<ScriptedReply>(3, {200, CompletionBody(reply)}));
    live = serve({"--vlm-base-url", vlm.BaseUrl(), "--vlm-record", (dir_ / "cassette").string()}, true);
    EXPECT_EQ(vlm.received().size(), 3u);  // objects, canonicalization, context
  }
  ASSERT_TRUE(live.contains("scene")) << live.dump();
  EXPECT_EQ(live["vlm_context"], reply);
  for (const json& o : live["scene"]["objects"]) EXPECT_EQ(o["mesh"]["source"], "given") << o.dump();
  const json replayed = serve({"--vlm-replay", (dir_ / "cassette").string()}, true);
  EXPECT_EQ(replayed["vlm_context"], reply);
  EXPECT_EQ(replayed["scene"], live["scene"]);
  // The same request to a server started with --depth-lift: the uploaded meshes are not used.
  CliProcess lifted({"serve", "--port", "0", "--quiet", "--icosphere-level", "1", "--depth-lift"}, dir_ / "lift.err");
  const int port = PortOf(lifted);
  ASSERT_GT(port, 0) << ReadFileBytes(dir_ / "lift.err");
  {
    httplib::Client client("127.0.0.1", port);
    client.set_read_timeout(120, 0);
    const auto r = client.Post("/v1/scene", PartsOf(frame, true));
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    for (const json& o : json::parse(r->body)["scene"]["objects"]) EXPECT_EQ(o["mesh"]["source"], "depth-lift");
  }
  lifted.Signal(SIGTERM);
  EXPECT_EQ(lifted.Wait(), 0);
  // A bad backend fails before the port opens.
  CliProcess bad({"serve", "--port", "0", "--reconstructor", "telepathy"}, dir_ / "bad.err");
  EXPECT_EQ(bad.ReadLine(10000), "");
  EXPECT_EQ(bad.Wait(), 1);
  EXPECT_THAT(ReadFileBytes(dir_ / "bad.err"), HasSubstr("telepathy"));
}

// SIGTERM while a /v1/scene waits on a VLM that takes a minute to answer:
// the process exits when --shutdown-timeout runs out, saying why.
TEST_F(ServeCli, ARequestInFlightCannotOutliveTheShutdownTimeout) {
  ASSERT_EQ(RunCli("synth --scenes 1 --seed 8 --width 160 --height 120 --max-objects 2 --threads 1 -o " +
                       Quote(dir_ / "synth"),
                   dir_)
                .code,
            0);
  FakeOpenAiServer vlm({{200, CompletionBody("Object 0: name=thing"), "", 60000}});
  CliProcess server({"serve", "--port", "0", "--quiet", "--icosphere-level", "1", "--vlm", "--vlm-model", "test-model",
                     "--vlm-base-url", vlm.BaseUrl(), "--vlm-timeout", "120", "--shutdown-timeout", "1"},
                    dir_ / "serve.err");
  const int port = PortOf(server);
  ASSERT_GT(port, 0) << ReadFileBytes(dir_ / "serve.err");
  std::thread request([&] {
    httplib::Client client("127.0.0.1", port);
    client.set_read_timeout(120, 0);
    client.Post("/v1/scene", PartsOf(dir_ / "synth" / "scene_0000", false));  // cut off when the server exits
  });
  for (int i = 0; i < 1200 && vlm.received().empty(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(vlm.received().size(), 1u) << "the request never reached the VLM: " << ReadFileBytes(dir_ / "serve.err");
  const auto start = std::chrono::steady_clock::now();
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 1);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  request.join();
  EXPECT_LT(waited, 30.0);  // ~1 s; a wide margin for a loaded machine, far below the VLM's 60 s
  EXPECT_THAT(ReadFileBytes(dir_ / "serve.err"), HasSubstr("requests still running 1 s after the stop signal; exiting"));
}

TEST_F(ServeCli, APortInUseIsOneErrorLine) {
  // A plain listening socket (no SO_REUSEPORT, which httplib sets and which
  // would let two httplib servers share the port).
  const int holder = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(holder, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(::listen(holder, 1), 0);
  socklen_t len = sizeof addr;
  ::getsockname(holder, reinterpret_cast<sockaddr*>(&addr), &len);
  const int port = ntohs(addr.sin_port);
  CliProcess server({"serve", "--port", std::to_string(port)}, dir_ / "serve.err");
  EXPECT_EQ(server.ReadLine(10000), "");  // no banner: it must not serve
  EXPECT_EQ(server.Wait(), 1);
  EXPECT_THAT(ReadFileBytes(dir_ / "serve.err"), HasSubstr("cannot listen on 127.0.0.1:" + std::to_string(port)));
  ::close(holder);
}

}  // namespace
}  // namespace spatialpin::testing
