// `spatialpin serve`: the JSON REST API (serve/spatial_server.h).

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "spatialpin/cli/scene_flags.h"
#include "spatialpin/cli/commands.h"
#include "spatialpin/pipeline/scene_pipeline.h"
#include "spatialpin/serve/spatial_server.h"
#include "spatialpin/util/error.h"

namespace spatialpin::cli {
namespace {

// SIGINT / SIGTERM write one byte here; a thread reads it and stops the
// server (a signal handler may not). Libraries start threads before main
// (OpenBLAS's pool), so blocking the signals cannot route them to one thread.
int stop_pipe[2] = {-1, -1};
volatile std::sig_atomic_t stop_signal = 0;

extern "C" void OnStopSignal(int signal) {
  stop_signal = signal;
  const char byte = 1;
  [[maybe_unused]] const ssize_t written = write(stop_pipe[1], &byte, 1);
}

}  // namespace

void RegisterServeCommand(CLI::App& app) {
  struct Args {
    std::string host = "127.0.0.1";
    int port = 8080;
    double max_request_mb = 32;
    size_t max_scenes = 64;
    int threads = 8, read_timeout_s = 20, write_timeout_s = 20, shutdown_timeout_s = 30;
    double request_timeout_s = 60;
    bool quiet = false;
    SceneFlags scene;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd =
      app.add_subcommand("serve", "JSON REST API: POST /v1/scene (multipart), /v1/ask, /v1/plan; GET /healthz");
  // /v1/scene runs `spatialpin scene`'s pipeline with its flags; here
  // --threads is the request pool, so template matching has its own flag.
  AddSceneFlags(cmd, &a->scene);
  cmd->remove_option(cmd->get_option("--threads"));
  a->scene.opt.templates.threads = 1;
  cmd->add_option("--template-threads", a->scene.opt.templates.threads,
                  "Template-matching threads per /v1/scene (0 = all cores)")
      ->capture_default_str();
  cmd->add_option("--host", a->host, "Address to listen on")->capture_default_str();
  cmd->add_option("--port", a->port, "Port (0: one the OS picks, printed)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--threads", a->threads, "Requests served at once")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-request-mb", a->max_request_mb, "Larger request bodies get 413")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-scenes", a->max_scenes, "Scenes kept (least recently used dropped)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--read-timeout", a->read_timeout_s, "Seconds a socket read may take")->capture_default_str();
  cmd->add_option("--write-timeout", a->write_timeout_s, "Seconds a socket write may take")->capture_default_str();
  cmd->add_option("--request-timeout", a->request_timeout_s,
                  "Seconds a whole request may take to arrive, and its reply to be taken (computing not counted)")
      ->check(CLI::Range(0.001, 86400.0))
      ->capture_default_str();
  cmd->add_option("--shutdown-timeout", a->shutdown_timeout_s,
                  "Seconds requests in flight may take after SIGINT/SIGTERM before the process exits anyway")
      ->check(CLI::Range(0, 3600))
      ->capture_default_str();
  cmd->add_flag("--quiet", a->quiet, "No access log on stderr");
  cmd->callback([a, cmd] {
    const ScenePipeline pipeline(ToPipelineOptions(a->scene, *cmd));  // bad backend names fail before the port opens
    serve::ServerOptions options;
    options.max_request_bytes = static_cast<size_t>(a->max_request_mb * 1024 * 1024);
    options.read_timeout_s = a->read_timeout_s;
    options.write_timeout_s = a->write_timeout_s;
    options.request_timeout_s = a->request_timeout_s;
    options.threads = a->threads;
    options.max_scenes = a->max_scenes;
    options.pipeline = &pipeline;
    if (!a->quiet) options.access_log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };

    if (pipe(stop_pipe) != 0) throw Error("serve: cannot create the pipe that receives SIGINT and SIGTERM");
    struct sigaction action {};
    action.sa_handler = OnStopSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    serve::SpatialServer server(std::move(options));
    const int port = server.Bind(a->host, a->port);
    if (a->host != "127.0.0.1" && a->host != "localhost" && a->host != "::1")
      std::fprintf(stderr,
                   "spatialpin serve: warning: listening on %s, not loopback: the server has no authentication, "
                   "anyone who can reach this port can upload frames and read every stored scene\n",
                   a->host.c_str());
    std::atomic<int> received{0};
    std::atomic<bool> listen_returned{false};
    std::thread waiter([&] {
      char byte = 0;
      while (read(stop_pipe[0], &byte, 1) < 0 && errno == EINTR) {
      }
      received = stop_signal;
      server.Stop();
      // Shutdown deadline: a request that does not finish cannot keep the process alive.
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(a->shutdown_timeout_s);
      while (!listen_returned && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (!listen_returned) {
        std::fprintf(stderr, "spatialpin serve: requests still running %d s after the stop signal; exiting\n",
                     a->shutdown_timeout_s);
        std::fflush(stderr);
        std::_Exit(1);
      }
    });
    std::printf("spatialpin serve: listening on http://%s:%d (%d threads, requests up to %.0f MB, %zu scenes kept)\n",
                a->host.c_str(), port, a->threads, a->max_request_mb, a->max_scenes);
    std::fflush(stdout);
    server.Listen();
    listen_returned = true;
    if (!received) OnStopSignal(0);  // Listen ended by itself: release the waiter
    waiter.join();
    std::printf("spatialpin serve: stopped (%s)\n", received == SIGINT ? "SIGINT" : "SIGTERM");
  });
}

}  // namespace spatialpin::cli
