#include <memory>
#include <string>

#include "spatialpin/bench/scratch_dir.h"
#include "spatialpin/bench/stages.h"
#include "spatialpin/synth/synth_dataset.h"

namespace spatialpin::bench {
namespace {

struct OneSceneInput {
  std::unique_ptr<ScratchDir> dir;
  synth::SynthOptions options;  // 640x480
  size_t questions = 0;         // keeps the work observable
};

}  // namespace

void RegisterSynthBenchStages(BenchRegistry& registry) {
  registry.Register("synth.one_scene",
                    "GenerateScene (sample, render, ground truth) and WriteGeneratedFrame of one 640x480 scene, one core",
                    [] {
                      auto in = std::make_shared<OneSceneInput>();
                      in->dir = std::make_unique<ScratchDir>("synth.one_scene");
                      // Same seed and index every time: each repetition rewrites the same files.
                      return [in] {
                        const synth::GeneratedScene scene = synth::GenerateScene(3, 0, in->options);
                        const auto entry = synth::WriteGeneratedFrame(scene, in->dir->path() / "scene", in->options, 3);
                        in->questions += entry["questions"].get<size_t>();
                      };
                    });
}

}  // namespace spatialpin::bench
