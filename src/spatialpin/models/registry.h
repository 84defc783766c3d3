#pragma once

#include <memory>
#include <string>

#include "spatialpin/mesh/depth_lift.h"
#include "spatialpin/models/box_detector.h"
#include "spatialpin/models/depth_estimator.h"
#include "spatialpin/models/inpainter.h"
#include "spatialpin/models/intrinsics_estimator.h"
#include "spatialpin/models/model_options.h"
#include "spatialpin/models/reconstructor.h"
#include "spatialpin/models/segmenter.h"
#include "spatialpin/models/vlm.h"

namespace spatialpin {

// Every backend by its spec: the one place that knows which implementations
// exist (models/backends/*_factory.cc). The pipeline and the commands depend
// on the interfaces and this registry, never on a backend. Each factory
// builds the backend now (loads its model, asks its server for metadata), so
// a bad name or a missing model fails before any image is processed, with a
// message naming the flag or setting that provides it.

// `spec` is sensor | onnx:PATH | torchscript:PATH | kserve:URL#MODEL (PATH a model or its .json card). Model backends load (ONNX)
// or query the server's metadata (KServe) here, so a bad model or a server
// that is down fails before any image is processed.
std::unique_ptr<DepthEstimator> MakeDepthEstimator(const std::string& spec, const ModelOptions& options = {});

// `spec` is given | fov:DEGREES | exif | onnx:PATH | kserve:URL#MODEL.
// "given" uses input.given; "fov:60" a fixed vertical FOV; ONNX and KServe
// models return the vertical FOV (their card as for MakeDepthEstimator).
std::unique_ptr<IntrinsicsEstimator> MakeIntrinsicsEstimator(const std::string& spec,
                                                             const ModelOptions& options = {});

// `spec` is box-depth | grabcut | onnx:MODEL.onnx | onnx:CARD.json |
// kserve:URL#MODEL (a box-prompted mask model; a KServe model without a card
// takes xyxy boxes in input pixels and returns logits). Model backends load
// or query the server here. ("files", masks from the frame folder, is not a
// segmenter: the frame already has them.)
std::unique_ptr<Segmenter> MakeSegmenter(const std::string& spec, const ModelOptions& options = {});

// `spec` is torchscript:MODEL|CARD.json (in-process, OWL-ViT's contract:
// token ids from the card's CLIP tokenizer files; ModelDetector) or
// kserve:URL#MODEL (a detector taking the image and a BYTES text input;
// README "Perception backends" has the tensor contract). A KServe card
// (options.card_path) is optional: without one the input size comes from the
// server's metadata and boxes are xyxy in model-input pixels.
std::unique_ptr<BoxDetector> MakeBoxDetector(const std::string& spec, const ModelOptions& options = {});

// `spec` is telea | ns (navier-stokes) | onnx:MODEL.onnx | onnx:CARD.json |
// kserve:URL#MODEL (a LaMa-style image + mask -> image model).
std::unique_ptr<Inpainter> MakeInpainter(const std::string& spec, const ModelOptions& options = {});

// `spec` is auto (the frame's mesh when it has one, else depth-lift) | file
// (the frame's meshes only) | depth-lift | http:URL (an image-to-3D service,
// HttpReconstructor). Throws spatialpin::Error naming --reconstructor for an
// unknown spec.
std::unique_ptr<Reconstructor> MakeReconstructor(const std::string& spec, const DepthLiftOptions& lift = {},
                                                 const HttpRetryOptions& http = {});

// The VLM the options describe: a replay of `replay_dir`; else the
// OpenAI-compatible HTTP client, wrapped in a recorder when `record_dir` is
// set. Overrides (temperature, max_tokens, max_image_side) apply before the
// recorder, so cassettes hash what is really sent. Throws spatialpin::Error
// naming the missing variable and flag when no base URL or model is set, or
// when both record and replay are asked for.
std::unique_ptr<Vlm> MakeVlm(const VlmOptions& options, const EnvLookup& env = ProcessEnv);

}  // namespace spatialpin
