#include "spatialpin/util/json_file.h"
#include "spatialpin/models/backends/vlm_cassette.h"

#include <cctype>
#include <set>
#include <system_error>

#include <fmt/format.h>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/util/error.h"
#include "spatialpin/util/sha256.h"

namespace spatialpin {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "spatialpin-vlm-cassette/1";

std::string Dump(const json& j, int indent = -1) { return j.dump(indent, ' ', false, json::error_handler_t::replace); }

// The stage as a file-name part: letters, digits, '-' and '_' kept.
std::string FileStage(const std::string& stage) {
  std::string s = stage.empty() ? "request" : stage;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return s;
}

json ReplyJson(const VlmReply& r) {
  return {{"text", r.text},
          {"model", r.model},
          {"prompt_tokens", r.prompt_tokens},
          {"completion_tokens", r.completion_tokens},
          {"finish_reason", r.finish_reason}};
}

json ReadCassette(const std::filesystem::path& path) {
  const json j = ReadJsonFile(path, "VLM cassette " + path.string());
  if (!j.is_object() || j.value("format", "") != kFormat || !j.contains("request") || !j["request"].is_object() ||
      !j.contains("reply") || !j["reply"].is_object() || !j.contains("hash") || !j["hash"].is_string())
    throw Error(fmt::format("VLM cassette {}: expected a \"{}\" object with hash, request and reply", path.string(),
                            kFormat));
  return j;
}

VlmReply ReplyFromJson(const json& r, const std::filesystem::path& path) {
  try {
    VlmReply reply;
    reply.text = r.at("text").get<std::string>();
    reply.model = r.value("model", "");
    reply.prompt_tokens = r.value("prompt_tokens", 0);
    reply.completion_tokens = r.value("completion_tokens", 0);
    reply.finish_reason = r.value("finish_reason", "");
    return reply;
  } catch (const json::exception& e) {
    throw Error(fmt::format("VLM cassette {}: bad \"reply\" ({})", path.string(), e.what()));
  }
}

}  // namespace

json CanonicalVlmRequest(const std::string& model, const VlmRequest& request) {
  json messages = json::array();
  for (const auto& m : request.messages) {
    json images = json::array();
    for (const auto& image : m.images)
      images.push_back({{"mime", image.mime}, {"bytes", image.bytes.size()}, {"sha256", Sha256Hex(image.bytes)}});
    messages.push_back({{"role", m.role}, {"text", m.text}, {"images", std::move(images)}});
  }
  return {{"model", model},
          {"messages", std::move(messages)},
          {"temperature", request.temperature},
          {"max_tokens", request.max_tokens}};
}

std::string VlmRequestHash(const std::string& model, const VlmRequest& request) {
  // nlohmann's objects keep their keys sorted, so the compact dump is canonical.
  return Sha256Hex(Dump(CanonicalVlmRequest(model, request)));
}

std::filesystem::path CassettePath(const std::filesystem::path& dir, const std::string& stage,
                                   const std::string& hash) {
  return dir / fmt::format("{}-{}.json", FileStage(stage), hash.substr(0, 16));
}

RecordingVlm::RecordingVlm(std::unique_ptr<Vlm> inner, std::filesystem::path dir)
    : inner_(std::move(inner)), dir_(std::move(dir)) {
  if (!inner_) throw Error("VLM recorder: no VLM to record");
}

std::string RecordingVlm::Name() const { return fmt::format("{}, recorded into {}", inner_->Name(), dir_.string()); }

VlmReply RecordingVlm::Complete(const VlmRequest& request) const {
  VlmReply reply = inner_->Complete(request);
  const std::string model = inner_->Model();
  const std::string hash = VlmRequestHash(model, request);
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw Error(fmt::format("VLM cassettes {}: cannot create the folder ({})", dir_.string(), ec.message()));
  const json cassette = {{"format", kFormat},
                         {"stage", request.stage},
                         {"hash", hash},
                         {"request", CanonicalVlmRequest(model, request)},
                         {"reply", ReplyJson(reply)}};
  WriteFileAtomic(CassettePath(dir_, request.stage, hash), Dump(cassette, 2) + "\n");
  return reply;
}

ReplayVlm::ReplayVlm(std::filesystem::path dir, std::string model) : dir_(std::move(dir)), model_(std::move(model)) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir_, ec))
    throw Error(fmt::format("VLM replay: {} is not a folder of cassettes (record one with --vlm-record)",
                            dir_.string()));
  if (!model_.empty()) return;
  std::set<std::string> models;
  for (const auto& entry : std::filesystem::directory_iterator(dir_))
    if (entry.is_regular_file() && entry.path().extension() == ".json")
      models.insert(ReadCassette(entry.path())["request"].value("model", ""));
  if (models.size() > 1)
    throw Error(fmt::format("VLM replay: the cassettes in {} were recorded with {} models ({}); choose one with "
                            "--vlm-model",
                            dir_.string(), models.size(), fmt::join(models, ", ")));
  if (!models.empty()) model_ = *models.begin();
}

std::string ReplayVlm::Name() const { return fmt::format("VLM replay of '{}' from {}", model_, dir_.string()); }

VlmReply ReplayVlm::Complete(const VlmRequest& request) const {
  const std::string hash = VlmRequestHash(model_, request);
  const std::filesystem::path path = CassettePath(dir_, request.stage, hash);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw Error(fmt::format("{}: no cassette for stage '{}' (request hash {}, expected {}); record it first with "
                            "--vlm-record {}",
                            Name(), request.stage, hash, path.string(), dir_.string()));
  const json cassette = ReadCassette(path);
  if (cassette["hash"] != hash)
    throw Error(fmt::format("VLM cassette {}: holds request {}, not {} of stage '{}'; record it again",
                            path.string(), cassette["hash"].get<std::string>(), hash, request.stage));
  return ReplyFromJson(cassette["reply"], path);
}

}  // namespace spatialpin
