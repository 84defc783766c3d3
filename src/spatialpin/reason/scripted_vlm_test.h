#pragma once

// Test support: an in-process Vlm answering each stage from a script.

#include <deque>
#include <map>
#include <string>
#include <vector>

#include "spatialpin/models/vlm.h"
#include "spatialpin/util/error.h"

namespace spatialpin::testing {

// An in-process Vlm that answers each stage from a script and keeps every
// request it was sent.
using Script = std::map<std::string, std::deque<std::string>>;  // stage -> replies in turn

class ScriptedVlm : public Vlm {
 public:
  explicit ScriptedVlm(Script replies) : replies_(std::move(replies)) {}
  std::string Name() const override { return "scripted"; }
  VlmReply Complete(const VlmRequest& request) const override {
    requests_.push_back(request);
    auto it = replies_.find(request.stage);
    if (it == replies_.end() || it->second.empty())
      throw Error("scripted VLM: no reply left for stage '" + request.stage + "'");
    VlmReply reply{it->second.front(), "scripted-model", 10, 5};
    if (it->second.size() > 1) it->second.pop_front();  // the last reply repeats
    return reply;
  }
  const std::vector<VlmRequest>& Requests() const { return requests_; }
  std::vector<std::string> Stages() const {
    std::vector<std::string> s;
    for (const VlmRequest& r : requests_) s.push_back(r.stage);
    return s;
  }

 private:
  mutable Script replies_;
  mutable std::vector<VlmRequest> requests_;
};

}  // namespace spatialpin::testing
