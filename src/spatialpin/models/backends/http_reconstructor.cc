#include "spatialpin/models/backends/http_reconstructor.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>

#include <fmt/format.h>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/mesh/mesh_io.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

std::string MeshExtensionOf(const std::string& bytes) {
  if (bytes.rfind("glTF", 0) == 0) return ".glb";
  if (bytes.rfind("ply", 0) == 0) return ".ply";
  // OBJ is text: comments, vertices and the like from the first line on.
  const auto first = bytes.find_first_not_of(" \t\r\n");
  if (first != std::string::npos) {
    for (const char* start : {"#", "v ", "vn ", "vt ", "o ", "g ", "mtllib ", "s "})
      if (bytes.compare(first, std::string(start).size(), start) == 0) return ".obj";
  }
  return "";
}

HttpReconstructor::HttpReconstructor(std::string url, HttpRetryOptions options)
    : url_(std::move(url)), options_(options) {}

std::string HttpReconstructor::Name() const { return "http reconstructor at " + RedactUrl(url_); }

Reconstruction HttpReconstructor::Reconstruct(const ReconstructionInput& input) const {
  const std::string what = fmt::format("{} (object {})", Name(), input.object_id);
  HttpRequest request;
  request.method = "POST";
  request.url = url_;
  request.headers = {"Content-Type: image/png", "Accept: model/gltf-binary, application/ply, model/obj"};
  request.body = EncodeObjectCrop(input);
  const HttpResponse reply = SendWithRetries(request, options_, what);
  const std::string ext = MeshExtensionOf(reply.body);
  if (ext.empty())
    throw Error(fmt::format("{}: the reply is not a GLB, PLY or OBJ mesh ({} bytes: \"{}\")", what, reply.body.size(),
                            BodyExcerpt(reply.body)));
  // assimp and the PLY reader read files; the reply goes through one.
  static std::atomic<int> counter{0};
  const std::filesystem::path tmp = std::filesystem::temp_directory_path() /
                                    fmt::format("spatialpin_mesh_{}_{}{}", ::getpid(), counter++, ext);
  WriteFileAtomic(tmp, reply.body);
  try {
    Reconstruction r{ReadMesh(tmp, MeshUnits::kMetres), false, "http"};
    std::filesystem::remove(tmp);
    return r;
  } catch (const Error& e) {
    std::filesystem::remove(tmp);
    throw Error(fmt::format("{}: the reply is not a usable {} mesh: {}", what, ext.substr(1), e.what()));
  }
}

}  // namespace spatialpin
