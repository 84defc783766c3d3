#include "spatialpin/models/backends/torch_runner.h"

#include <filesystem>
#include <mutex>
#include <regex>

#include <fmt/format.h>
#include <ATen/Parallel.h>
#include <torch/script.h>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

constexpr const char* kReexport =
    "re-export it with PyTorch 1.13 (Debian's python3-torch: torch.jit.trace(model, example_inputs).save(PATH); "
    "README \"Models in-process\")";

// LibTorch's load errors, turned into what the user must do. The messages
// matched are LibTorch 1.13's own (measured with files a newer PyTorch would
// write: a higher archive version, and ops added after 1.13).
std::string ExplainLoadError(const std::string& name, const std::string& message) {
  std::smatch m;
  static const std::regex kVersion("read a PyTorch file with version ([0-9]+), but the maximum supported version for "
                                   "reading is ([0-9]+)");
  static const std::regex kOp("Unknown (builtin op|type name|function|method)[^:]*: '?([A-Za-z0-9_.:]+)'?");
  if (std::regex_search(message, m, kVersion))
    return fmt::format("{}: saved by a newer PyTorch (archive format {}; LibTorch 1.13 reads up to {}): {}", name,
                       m[1].str(), m[2].str(), kReexport);
  if (std::regex_search(message, m, kOp)) {
    std::string what = m[2].str();
    while (!what.empty() && what.back() == '.') what.pop_back();  // the sentence's full stop
    return fmt::format("{}: uses {} {}, which LibTorch 1.13 does not have (the file was saved by a newer PyTorch): {}",
                       name, m[1].str(), what, kReexport);
  }
  if (message.find("constants.pkl") != std::string::npos || message.find("PytorchStreamReader") != std::string::npos ||
      message.find("zip archive") != std::string::npos)
    return fmt::format("{}: not a TorchScript archive (a torch.save of a module or state_dict cannot be run; save the "
                       "output of torch.jit.trace or torch.jit.script): {}",
                       name, message.substr(0, message.find('\n')));
  return fmt::format("{}: cannot load: {}", name, message.substr(0, 400));
}

torch::Tensor ToTensor(const NamedBlob& b, const std::string& what) {
  const cv::Mat& m = b.blob;
  if (m.empty()) throw Error(fmt::format("{}: input \"{}\" is empty", what, b.name));
  std::vector<int64_t> sizes(m.size.p, m.size.p + m.dims);
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  switch (b.type) {
    case BlobType::kFloat32:
      if (c.depth() != CV_32F) throw Error(fmt::format("{}: float input \"{}\" is not CV_32F", what, b.name));
      return torch::from_blob(const_cast<void*>(static_cast<const void*>(c.data)), sizes, torch::kFloat32).clone();
    case BlobType::kInt64:
      if (c.depth() != CV_32S) throw Error(fmt::format("{}: int64 input \"{}\" is not CV_32S", what, b.name));
      return torch::from_blob(const_cast<void*>(static_cast<const void*>(c.data)), sizes, torch::kInt32).to(torch::kInt64);
    case BlobType::kBool: {
      cv::Mat f;
      c.convertTo(f, CV_32F);
      return torch::from_blob(f.data, sizes, torch::kFloat32).ne(0);
    }
  }
  throw Error(what + ": unknown blob type");
}

cv::Mat ToMat(const torch::Tensor& t) {
  const torch::Tensor f = t.detach().to(torch::kCPU).to(torch::kFloat32).contiguous();
  std::vector<int> dims(f.sizes().begin(), f.sizes().end());
  if (dims.empty()) dims = {1};
  if (dims.size() == 1) dims.insert(dims.begin(), 1);  // cv::Mat has at least 2 dimensions
  return cv::Mat(int(dims.size()), dims.data(), CV_32F, f.data_ptr<float>()).clone();
}

std::string ShapeOf(const torch::Tensor& t) {
  std::string s;
  for (int64_t d : t.sizes()) s += (s.empty() ? "" : "x") + std::to_string(d);
  return s.empty() ? "scalar" : s;
}

}  // namespace

struct TorchRunner::Impl {
  std::mutex mutex;  // one forward at a time: LibTorch parallelises inside
  torch::jit::Module module;
};

TorchRunner::TorchRunner(const std::string& path, ModelCard card, int threads)
    : ModelRunner(std::move(card)), path_(path), impl_(std::make_unique<Impl>()) {
  if (!std::filesystem::is_regular_file(path)) throw Error(fmt::format("{}: no such file", Name()));
  if (threads > 0) at::set_num_threads(threads);
  try {
    impl_->module = torch::jit::load(path, torch::kCPU);
    impl_->module.eval();
  } catch (const c10::Error& e) {
    throw Error(ExplainLoadError(Name(), e.what_without_backtrace()));
  } catch (const std::exception& e) {
    throw Error(ExplainLoadError(Name(), e.what()));
  }
}

TorchRunner::~TorchRunner() = default;

std::vector<NamedBlob> TorchRunner::RunAll(const cv::Mat& bgr, const std::vector<NamedBlob>& extra) const {
  std::vector<NamedBlob> fed;
  const std::string image_name = card_.input_name.empty() ? "image" : card_.input_name;
  if (!bgr.empty()) fed.push_back({image_name, card_.MakeInputBlob(bgr)});
  fed.insert(fed.end(), extra.begin(), extra.end());
  std::vector<torch::jit::IValue> args;
  if (card_.inputs.empty()) {
    for (const NamedBlob& b : fed) args.emplace_back(ToTensor(b, Name()));
  } else {
    for (const std::string& name : card_.inputs) {
      const auto it = std::find_if(fed.begin(), fed.end(), [&](const NamedBlob& b) { return b.name == name; });
      if (it == fed.end()) {
        std::string have;
        for (const NamedBlob& b : fed) have += (have.empty() ? "" : ", ") + b.name;
        throw Error(fmt::format("{}: the card's input \"{}\" is not fed (the backend feeds: {})", Name(), name, have));
      }
      args.emplace_back(ToTensor(*it, Name()));
    }
  }
  torch::jit::IValue out;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    c10::InferenceMode guard;
    try {
      out = impl_->module.forward(args);
    } catch (const c10::Error& e) {
      std::string shapes;
      for (const auto& a : args) shapes += (shapes.empty() ? "" : ", ") + ShapeOf(a.toTensor());
      const std::string msg = e.what_without_backtrace();
      throw Error(fmt::format("{}: forward failed on inputs {}: {}", Name(), shapes, msg.substr(0, 600)));
    }
  }
  std::vector<NamedBlob> outs;
  const auto name_at = [&](size_t i) {
    return i < card_.outputs.size() ? card_.outputs[i] : i == 0 && !card_.output_name.empty() ? card_.output_name
                                                                                               : "output" + std::to_string(i);
  };
  const auto add = [&](const std::string& name, const torch::jit::IValue& v) {
    if (!v.isTensor())
      throw Error(fmt::format("{}: output \"{}\" is a {}, not a tensor", Name(), name, v.tagKind()));
    outs.push_back({name, ToMat(v.toTensor())});
  };
  if (out.isTensor()) {
    add(name_at(0), out);
  } else if (out.isTuple()) {
    const auto& elems = out.toTupleRef().elements();
    for (size_t i = 0; i < elems.size(); ++i) add(name_at(i), elems[i]);
  } else if (out.isList()) {
    const auto list = out.toList();
    for (size_t i = 0; i < list.size(); ++i) add(name_at(i), list.get(i));
  } else if (out.isGenericDict()) {
    for (const auto& kv : out.toGenericDict()) add(kv.key().toStringRef(), kv.value());
  } else {
    throw Error(fmt::format("{}: returns a {}, not tensors", Name(), out.tagKind()));
  }
  return outs;
}

cv::Mat TorchRunner::Run(const cv::Mat& bgr, const std::vector<NamedBlob>& extra) const {
  const std::vector<NamedBlob> outs = RunAll(bgr, extra);
  return BlobNamed(outs, card_.output_name, Name());
}

int TorchThreads() { return at::get_num_threads(); }

}  // namespace spatialpin
