#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace spatialpin {

// The reply to the set-of-marks stage ("regions", prompts/regions.txt): one
// name per numbered region, "Region <n>: <name>" per line. Also accepted:
// markdown around the lines, "Object"/"#" for "Region", "-" or "=" for ":",
// a trailing full stop, prose before and after. Returns `count` names in
// number order; a number the reply leaves out, or names "unknown", is
// "object <n>". Throws spatialpin::Error "VLM stage 'regions': ..." with the
// reply when no line names a region, a number is out of range or named twice.
std::vector<std::string> ParseRegionNamesReply(std::string_view reply, int count);

}  // namespace spatialpin
