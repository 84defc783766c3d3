#include "spatialpin/plan/rrt_problems.h"

#include <algorithm>

#include <fmt/format.h>

#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

double Quantile(std::vector<double> v, double q) {  // nearest rank, as the bench table
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t rank = static_cast<size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::max<size_t>(rank, 1) - 1];
}

}  // namespace

std::vector<RrtProblem> ReadRrtProblems(const std::filesystem::path& path) {
  const nlohmann::json doc = ReadJsonFile(path);
  const JsonAt root(doc, path.string());
  if (root["format"].String() != "rrt-peer-problems/1") root["format"].Fail("must be \"rrt-peer-problems/1\"");
  std::vector<RrtProblem> out;
  const JsonAt problems = root["problems"];
  for (size_t i = 0; i < problems.ArraySize(); ++i) {
    const JsonAt p = problems[i];
    RrtProblem r;
    r.id = p["id"].String();
    const Eigen::MatrixXd b = p["bounds"].Matrix(3, 2);
    r.bounds = Box3(b.col(0), b.col(1));
    r.start = p["start"].Vec3();
    r.goal = p["goal"].Vec3();
    const JsonAt boxes = p["boxes"];
    for (size_t k = 0; k < boxes.ArraySize(); ++k) {
      const Eigen::VectorXd v = boxes[k].Vector(6);
      if ((v.tail<3>().array() < v.head<3>().array()).any()) boxes[k].Fail("has a max below its min");
      r.boxes.emplace_back(v.head<3>(), v.tail<3>());
    }
    out.push_back(std::move(r));
  }
  return out;
}

RrtProblemStats RunRrtProblems(const std::vector<RrtProblem>& problems, int seeds, const RrtOptions& options) {
  RrtProblemStats stats;
  std::vector<double> times, ratios, lengths;
  for (const RrtProblem& p : problems) {
    const CollisionWorld world(p.boxes);
    for (int seed = 1; seed <= seeds; ++seed) {
      RrtOptions o = options;
      o.seed = static_cast<uint64_t>(seed);
      const RrtResult r = PlanRrtStar(world, p.start, p.goal, p.bounds, o);
      ++stats.runs;
      times.push_back(r.time_ms);
      if (!r.solved) continue;
      ++stats.solved;
      bool free = true;
      for (size_t i = 1; i < r.path.size() && free; ++i)
        for (const Box3& b : p.boxes)
          if (SegmentBoxEntry(r.path[i - 1], r.path[i], b)) {
            free = false;
            break;
          }
      stats.collision_free += free;
      lengths.push_back(r.length_m);
      ratios.push_back(r.length_m / std::max((p.goal - p.start).norm(), 1e-12));
    }
  }
  stats.median_ms = Quantile(times, 0.5);
  stats.p90_ms = Quantile(times, 0.9);
  stats.median_length_ratio = Quantile(ratios, 0.5);
  stats.median_length_m = Quantile(lengths, 0.5);
  return stats;
}

}  // namespace spatialpin
