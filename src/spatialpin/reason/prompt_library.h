#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace spatialpin {

// The progressive-prompting stages (paper, "Prompting: ..."), in the order
// they run. Each names its prompt file (prompts/<stage>.txt, compiled into the
// binary) and the VlmRequest::stage it sends.
inline constexpr std::string_view kStageSystem = "system";              // the system message of every request
// Set-of-marks naming of objects found without boxes (before "objects").
inline constexpr std::string_view kStageRegions = "regions";            // name each numbered region
inline constexpr std::string_view kStageObjects = "objects";            // objects understanding by constraining
inline constexpr std::string_view kStageCanonicalize = "canonicalize";  // perspective canonicalization
inline constexpr std::string_view kStageContext = "context";            // objects and spatial context understanding
inline constexpr std::string_view kStageAnswer = "answer";              // a spatial question
// One-shot questions outside the conversation (vlm_questions.h).
inline constexpr std::string_view kStageAnswerImageOnly = "answer_image_only";  // the VLM alone: image(s), question
inline constexpr std::string_view kStageAnswerChange = "answer_change";  // IrSD: both images and contexts, camera change
// Robot tasks (appendix "Task Proposal", "Axes-Constrained Motion Planning"),
// after the context stage like a question.
inline constexpr std::string_view kStageTasks = "tasks";                // tasks for one manipulating object
inline constexpr std::string_view kStageMotion = "motion";              // a task's motion plan
inline constexpr std::string_view kStageGrasp = "grasp";                // pick and stack: grip, grasp and drop height
// Not a stage: the follow-up sent when a stage's reply does not parse.
inline constexpr std::string_view kReprompt = "reprompt";

// Every prompt the binary holds, by stage name, sorted.
std::vector<std::string> PromptStages();

// The raw template of one stage; throws spatialpin::Error naming the stage
// and the known ones when there is none.
std::string_view PromptTemplate(std::string_view stage);

// The stage's template with every `{name}` replaced by values.at(name).
// A placeholder is '{' + letters, digits or '_' + '}'; other braces are
// literal, and substituted values are not scanned again. Throws
// spatialpin::Error naming the stage when the template uses a placeholder
// that `values` lacks, or `values` holds one the template does not use (a
// misspelt key would otherwise vanish silently).
std::string FillPrompt(std::string_view stage, const std::map<std::string, std::string>& values);

// The same on any template text; `what` names it in errors.
std::string FillTemplate(std::string_view text, const std::map<std::string, std::string>& values,
                         std::string_view what);

}  // namespace spatialpin
