#include "control/scene/yaml_reader.hpp"

#include <cmath>

namespace corniche::scene::detail {

void fail(const std::string& file, const std::string& key, const std::string& why) {
  throw SceneError(file, key, why);
}

MapReader::MapReader(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap()) fail(file_, path_.empty() ? "<root>" : path_, "expected a map of keys");
}

std::string MapReader::path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool MapReader::has(const std::string& key) const {
  return static_cast<bool>(node_[key]);
}

YAML::Node MapReader::child(const std::string& key) {
  YAML::Node n = node_[key];
  if (!n) fail(file_, path(key), "missing required key");
  used_.insert(key);
  return n;
}

double scalar_number(const YAML::Node& n, const std::string& file, const std::string& key) {
  if (!n.IsScalar()) fail(file, key, "expected a number");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(file, key, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(file, key, "number is not finite ('" + n.Scalar() + "')");
  return v;
}

double MapReader::number(const std::string& key) {
  return scalar_number(child(key), file_, path(key));
}

double MapReader::number_or(const std::string& key, double fallback) {
  return has(key) ? number(key) : fallback;
}

std::string MapReader::text(const std::string& key) {
  YAML::Node n = child(key);
  if (!n.IsScalar() || n.Scalar().empty()) fail(file_, path(key), "expected a non-empty string");
  return n.Scalar();
}

std::string MapReader::text_or(const std::string& key, const std::string& fallback) {
  return has(key) ? text(key) : fallback;
}

bool MapReader::flag_or(const std::string& key, bool fallback) {
  if (!has(key)) return fallback;
  YAML::Node n = child(key);
  try {
    if (n.IsScalar()) return n.as<bool>();
  } catch (const YAML::Exception&) {
  }
  fail(file_, path(key), "expected true or false");
}

Eigen::VectorXd MapReader::numbers_of(const std::string& key, int n1, int n2) {
  YAML::Node n = child(key);
  const int size = n.IsSequence() ? static_cast<int>(n.size()) : -1;
  if (size != n1 && size != n2) {
    const std::string want =
        n1 == n2 ? std::to_string(n1) : std::to_string(n1) + " or " + std::to_string(n2);
    fail(file_, path(key), "expected a list of " + want + " numbers");
  }
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i)
    v[i] = scalar_number(n[i], file_, path(key) + "[" + std::to_string(i) + "]");
  return v;
}

Eigen::VectorXd MapReader::numbers(const std::string& key, int n) {
  return numbers_of(key, n, n);
}

void MapReader::finish() const {
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    if (!used_.count(k)) fail(file_, path(k), "unknown key");
  }
}

}  // namespace corniche::scene::detail
