// Internal: a checked view of one YAML map that records the keys read, so that unknown keys,
// wrong types and bad numbers become SceneError with the full key path. Setup code only.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <set>
#include <string>

#include "control/scene/parse.hpp"

namespace corniche::scene::detail {

/// Throws SceneError(file, key, reason).
[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& why);

/// A YAML map being read; finish() rejects the keys that were never asked for.
class MapReader {
 public:
  /// Checks that `node` is a map; `path` is its key path ("" for the document root).
  MapReader(const YAML::Node& node, std::string file, std::string path);

  bool has(const std::string& key) const;
  /// The raw child node (marks the key as used); throws if absent.
  YAML::Node child(const std::string& key);
  /// A finite number; throws if absent, not a number or NaN/Inf.
  double number(const std::string& key);
  double number_or(const std::string& key, double fallback);
  std::string text(const std::string& key);
  std::string text_or(const std::string& key, const std::string& fallback);
  bool flag_or(const std::string& key, bool fallback);
  /// A list of exactly n finite numbers.
  Eigen::VectorXd numbers(const std::string& key, int n);
  /// A list of finite numbers whose length is one of n1, n2.
  Eigen::VectorXd numbers_of(const std::string& key, int n1, int n2);
  /// Full key path of a child key.
  std::string path(const std::string& key) const;
  const std::string& file() const { return file_; }
  const std::string& here() const { return path_; }
  /// Throws on the first key present in the map but never read.
  void finish() const;

 private:
  YAML::Node node_;
  std::string file_, path_;
  std::set<std::string> used_;
};

/// A finite number from a scalar node; `key` names it in errors.
double scalar_number(const YAML::Node& n, const std::string& file, const std::string& key);

}  // namespace corniche::scene::detail
