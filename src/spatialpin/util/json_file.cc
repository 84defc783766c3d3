#include "spatialpin/util/json_file.h"

#include "spatialpin/util/file_bytes.h"

#include <cmath>

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin {

namespace fs = std::filesystem;

nlohmann::json ReadJsonFile(const fs::path& path, const std::string& what) {
  const std::string text = ReadFileBytes(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number like 1e999
    throw Error(fmt::format("{}: not valid JSON ({})", what.empty() ? path.string() : what, e.what()));
  }
}

void WriteJsonFileAtomic(const fs::path& path, const nlohmann::json& j) { WriteFileAtomic(path, j.dump(1) + "\n"); }

void JsonAt::Fail(const std::string& problem) const {
  if (where_.empty()) throw Error(fmt::format("{}: {}", what_, problem));
  throw Error(fmt::format("{}: field '{}' {}", what_, where_, problem));
}

JsonAt JsonAt::operator[](const std::string& key) const {
  if (!value_.is_object()) Fail("must be a JSON object");
  const auto it = value_.find(key);
  const std::string path = where_.empty() ? key : where_ + "." + key;
  if (it == value_.end()) JsonAt(value_, what_, path).Fail("is missing");
  return JsonAt(*it, what_, path);
}

std::optional<JsonAt> JsonAt::Find(const std::string& key) const {
  if (!value_.is_object()) Fail("must be a JSON object");
  const auto it = value_.find(key);
  if (it == value_.end() || it->is_null()) return std::nullopt;
  return JsonAt(*it, what_, where_.empty() ? key : where_ + "." + key);
}

JsonAt JsonAt::operator[](std::size_t index) const {
  if (!value_.is_array()) Fail("must be an array");
  if (index >= value_.size()) Fail(fmt::format("has {} elements, element {} is missing", value_.size(), index));
  return JsonAt(value_[index], what_, fmt::format("{}[{}]", where_, index));
}

std::size_t JsonAt::ArraySize() const {
  if (!value_.is_array()) Fail("must be an array");
  return value_.size();
}

double JsonAt::Number() const {
  if (!value_.is_number()) Fail("must be a number");
  const double v = value_.get<double>();
  if (!std::isfinite(v)) Fail("must be a finite number");
  return v;
}

int JsonAt::Int() const {
  if (!value_.is_number_integer()) Fail("must be an integer");
  return value_.get<int>();
}

bool JsonAt::Bool() const {
  if (!value_.is_boolean()) Fail("must be true or false");
  return value_.get<bool>();
}

std::string JsonAt::String() const {
  if (!value_.is_string()) Fail("must be a string");
  return value_.get<std::string>();
}

Eigen::VectorXd JsonAt::Vector(int n) const {
  if (!value_.is_array() || static_cast<int>(value_.size()) != n)
    Fail(fmt::format("must be an array of {} numbers", n));
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = (*this)[static_cast<std::size_t>(i)].Number();
  return v;
}

Eigen::MatrixXd JsonAt::Matrix(int rows, int cols) const {
  if (!value_.is_array() || static_cast<int>(value_.size()) != rows)
    Fail(fmt::format("must be a {}x{} matrix (an array of {} rows)", rows, cols, rows));
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    const JsonAt row = (*this)[static_cast<std::size_t>(r)];
    if (!row.value().is_array() || static_cast<int>(row.value().size()) != cols)
      Fail(fmt::format("must be a {}x{} matrix; row {} does not hold {} numbers", rows, cols, r, cols));
    for (int c = 0; c < cols; ++c) m(r, c) = row[static_cast<std::size_t>(c)].Number();
  }
  return m;
}

nlohmann::json ToJson(const Eigen::Vector2d& v) { return nlohmann::json::array({v.x(), v.y()}); }
nlohmann::json ToJson(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json ToJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace spatialpin
