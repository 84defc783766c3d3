#pragma once

// One request to a VLM whose reply a parser must read, asked again with the
// parser's complaint when it cannot: every stage of the progressive
// prompting and the one-shot questions (vlm_questions.h) send this way.

#include <string>
#include <utility>

#include <fmt/format.h>

#include "spatialpin/models/vlm.h"
#include "spatialpin/reason/prompt_library.h"
#include "spatialpin/reason/reply_text.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

// Sends `request` and returns {reply, parse(reply)}. A reply::ReplyError from
// `parse` is answered with its complaint (the "reprompt" prompt) and the
// request sent again with both turns added, up to `reprompts` times; the last
// complaint then fails it, saying how often it was asked. Each attempt is one
// Vlm::Complete call, so a cassette records every one.
template <class Parse>
auto SendParsed(const Vlm& vlm, VlmRequest request, int reprompts, const Parse& parse) {
  for (int attempt = 0;; ++attempt) {
    std::string reply = vlm.Complete(request).text;
    try {
      auto parsed = parse(reply);
      return std::pair{std::move(reply), std::move(parsed)};
    } catch (const reply::ReplyError& e) {
      if (attempt >= reprompts)
        throw Error(attempt == 0 ? std::string(e.what()) : fmt::format("{} (asked {} times)", e.what(), attempt + 1));
      request.messages.push_back({"assistant", std::move(reply), {}});
      request.messages.push_back({"user", FillPrompt(kReprompt, {{"problem", e.problem()}}), {}});
    }
  }
}

}  // namespace spatialpin
