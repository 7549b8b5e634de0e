// Reading JSON documents with errors that name the file and the field.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "io/core/error.h"

namespace ulr {

// nlohmann's message without its "[json.exception.parse_error.101] " tag: the user
// needs the line and column, not the library's error number.
inline std::string JsonErrorText(const nlohmann::json::exception& e) {
  std::string text = e.what();
  if (text.rfind("[json.exception.", 0) == 0) {
    if (const size_t end = text.find("] "); end != std::string::npos) text.erase(0, end + 2);
  }
  if (e.id == 406) text += " (past the range of a double)";  // out_of_range.406: 1e999
  return text;
}

// Parses a whole JSON file. Throws ulr::Error naming the file when it is a folder,
// cannot be opened (`cannot_open` says what the file should have been) or is malformed
// (numbers past double's range included).
inline nlohmann::json ParseJsonFile(const std::filesystem::path& file, std::string_view cannot_open) {
  std::error_code ec;
  if (std::filesystem::exists(file, ec) && !std::filesystem::is_regular_file(file, ec)) ThrowIn(file, "is not a file");
  std::ifstream stream(file);
  if (!stream) ThrowIn(file, cannot_open);
  try {
    return nlohmann::json::parse(stream);
  } catch (const nlohmann::json::exception& e) {
    ThrowIn(file, StrCat("malformed JSON: ", JsonErrorText(e)));
  }
}

// Reading: every accessor names the file and the field it failed on.
class JsonReader {
  using json = nlohmann::json;

 public:
  explicit JsonReader(std::filesystem::path file) : file_(std::move(file)) {}

  const json& Member(const json& object, const std::string& key, const std::string& field) const {
    if (!object.is_object()) ThrowIn(file_, field, "expected a JSON object");
    auto it = object.find(key);
    if (it == object.end()) ThrowIn(file_, Join(field, key), "missing");
    return *it;
  }
  double Number(const json& object, const std::string& key, const std::string& field) const {
    const json& value = Member(object, key, field);
    if (!value.is_number()) ThrowIn(file_, Join(field, key), "expected a number");
    const double number = value.get<double>();
    if (!std::isfinite(number)) ThrowIn(file_, Join(field, key), "not finite");
    return number;
  }
  int Integer(const json& object, const std::string& key, const std::string& field) const {
    const json& value = Member(object, key, field);
    if (!value.is_number_integer()) ThrowIn(file_, Join(field, key), "expected an integer");
    // Checked before narrowing: 2^32 + 128 must not pass as 128.
    if (value.is_number_unsigned() ? value.get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<int>::max())
                                   : value.get<int64_t>() < std::numeric_limits<int>::min() ||
                                         value.get<int64_t>() > std::numeric_limits<int>::max()) {
      ThrowIn(file_, Join(field, key), StrCat("out of range (", value.dump(), ")"));
    }
    return value.get<int>();
  }
  std::string String(const json& object, const std::string& key, const std::string& field) const {
    const json& value = Member(object, key, field);
    if (!value.is_string()) ThrowIn(file_, Join(field, key), "expected a string");
    return value.get<std::string>();
  }
  Eigen::Vector3d Vector3(const json& object, const std::string& key,
                          const std::string& field) const {
    const json& value = Member(object, key, field);
    const std::string where = Join(field, key);
    if (!value.is_array() || value.size() != 3) ThrowIn(file_, where, "expected 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = Element(value, i, where);
    return v;
  }
  Eigen::Matrix3d Matrix3(const json& object, const std::string& key,
                          const std::string& field) const {
    const json& value = Member(object, key, field);
    const std::string where = Join(field, key);
    if (!value.is_array() || value.size() != 3) {
      ThrowIn(file_, where, "expected 3 rows of 3 numbers");
    }
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) {
      if (!value[r].is_array() || value[r].size() != 3) {
        ThrowIn(file_, where, "expected 3 rows of 3 numbers");
      }
      for (int c = 0; c < 3; ++c) m(r, c) = Element(value[r], c, where);
    }
    return m;
  }
  const std::filesystem::path& file() const { return file_; }

  static std::string Join(const std::string& field, const std::string& key) {
    return field.empty() ? key : field + "." + key;
  }

 private:
  double Element(const json& array, int i, const std::string& where) const {
    if (!array[i].is_number()) ThrowIn(file_, where, "expected numbers");
    const double v = array[i].get<double>();
    if (!std::isfinite(v)) ThrowIn(file_, where, "not finite");
    return v;
  }
  std::filesystem::path file_;
};

}  // namespace ulr
