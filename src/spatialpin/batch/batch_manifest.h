#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace spatialpin::batch {

// One frame of a batch and the questions to ask of it.
struct BatchItem {
  std::string name;                 // output folder name, unique in the batch
  std::filesystem::path frame;      // frame folder (absolute)
  std::vector<std::string> questions;
};

// The frames of a batch, sorted by name. `manifest` is either
//   a JSONL file, one {"frame": path, "questions": [..], "name": optional}
//   per line, paths relative to the manifest's folder; name defaults to the
//   frame folder's name; or
//   a folder whose subfolders holding rgb.png or rgb.jpg are the frames
//   (a `spatialpin synth` output, a dataset import), named after them.
// `extra_questions` are asked of every frame, after its own. Throws
// spatialpin::Error naming the manifest and the entry for a bad line, a
// missing "frame", two frames with one name, or no frames at all.
std::vector<BatchItem> ReadBatchManifest(const std::filesystem::path& manifest,
                                         const std::vector<std::string>& extra_questions = {});

// Shard `index` of `count`: the items whose position in the name-sorted list
// is index mod count, so any scheduler's array index picks a fixed,
// disjoint part of the dataset.
struct Shard {
  int index = 0;
  int count = 1;
};
// "i/N" with 0 <= i < N; throws spatialpin::Error otherwise.
Shard ParseShard(const std::string& text);
std::vector<BatchItem> SelectShard(const std::vector<BatchItem>& sorted_items, const Shard& shard);

}  // namespace spatialpin::batch
