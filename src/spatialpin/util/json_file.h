#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>


namespace spatialpin {

// Parses a JSON file; throws spatialpin::Error naming the file (or `what`,
// e.g. "model card a.json") when it is missing, unreadable or not JSON (with
// the parser's position).
nlohmann::json ReadJsonFile(const std::filesystem::path& path, const std::string& what = "");

// Writes `j` (indented) to `path` atomically: a temp file beside it, then a
// rename, so a reader never sees half a file.
void WriteJsonFileAtomic(const std::filesystem::path& path, const nlohmann::json& j);

// A position inside a parsed JSON document that reads typed values and, on a
// missing or mistyped field, throws spatialpin::Error naming the document
// (`what`, usually the file) and the field path, e.g.
//   "scenes/a/scene.json: field 'objects[2].size_m' must be an array of 3 numbers".
// Holds a reference: the document must outlive it.
class JsonAt {
 public:
  JsonAt(const nlohmann::json& value, std::string what, std::string where = "")
      : value_(value), what_(std::move(what)), where_(std::move(where)) {}

  JsonAt operator[](const std::string& key) const;         // required member
  std::optional<JsonAt> Find(const std::string& key) const;  // optional member (absent or null -> nullopt)
  JsonAt operator[](std::size_t index) const;              // array element
  std::size_t ArraySize() const;                           // throws unless an array

  double Number() const;
  int Int() const;
  bool Bool() const;
  std::string String() const;
  Eigen::VectorXd Vector(int n) const;  // array of n numbers
  Eigen::Vector2d Vec2() const { return Vector(2); }
  Eigen::Vector3d Vec3() const { return Vector(3); }
  Eigen::MatrixXd Matrix(int rows, int cols) const;  // array of rows arrays of cols numbers

  const nlohmann::json& value() const { return value_; }
  const std::string& what() const { return what_; }
  const std::string& where() const { return where_; }
  [[noreturn]] void Fail(const std::string& problem) const;

 private:
  const nlohmann::json& value_;
  std::string what_;
  std::string where_;
};

// JSON helpers for the writers.
nlohmann::json ToJson(const Eigen::Vector2d& v);
nlohmann::json ToJson(const Eigen::Vector3d& v);
nlohmann::json ToJson(const Eigen::MatrixXd& m);  // rows of numbers

}  // namespace spatialpin
