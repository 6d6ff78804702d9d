// Shared test helpers: the robots every numerical test runs on, random states, finite
// differences on the configuration manifold.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <random>
#include <string>

#include "control/model/configuration.hpp"
#include "control/model/robot_description.hpp"

namespace corniche::model::test {

inline std::string mistralYaml() {
  return std::string(CORNICHE_SOURCE_DIR) + "/assets/robots/mistral.yaml";
}
inline std::string jvrcYaml() {
  return std::string(CORNICHE_SOURCE_DIR) + "/tests/control/model/data/jvrc1.yaml";
}
inline bool jvrcPresent() {
  return std::filesystem::exists(std::string(CORNICHE_SHARED_DIR) +
                                 "/robots/jvrc1/urdf/jvrc1.urdf");
}

/// Loads a robot once per process (by name: "mistral" or "jvrc1"); nullptr when absent.
inline const RobotDescription* robot(const std::string& name) {
  static std::unique_ptr<RobotDescription> mistral, jvrc;
  if (name == "mistral") {
    if (!mistral) mistral = std::make_unique<RobotDescription>(loadRobotDescription(mistralYaml()));
    return mistral.get();
  }
  if (!jvrcPresent()) return nullptr;
  if (!jvrc) jvrc = std::make_unique<RobotDescription>(loadRobotDescription(jvrcYaml()));
  return jvrc.get();
}

/// Parameterised fixture over the two robots; skips JVRC-1 when ../shared is absent.
class RobotTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    desc_ = robot(GetParam());
    if (!desc_) GTEST_SKIP() << "JVRC-1 not found under " CORNICHE_SHARED_DIR "/robots/jvrc1";
  }
  const Model& model() const { return desc_->model; }
  Eigen::VectorXd randomQ() { return randomConfiguration(model(), rng_); }
  Eigen::VectorXd randomV(double scale = 1.0) {
    std::uniform_real_distribution<double> u(-scale, scale);
    Eigen::VectorXd v(model().nv);
    for (int i = 0; i < v.size(); ++i) v(i) = u(rng_);
    return v;
  }
  Eigen::VectorXd plus(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t) const {
    Eigen::VectorXd out(q.size());
    integrate(model(), q, v, t, out);
    return out;
  }
  Eigen::VectorXd unit(int k) const { return Eigen::VectorXd::Unit(model().nv, k); }

  const RobotDescription* desc_ = nullptr;
  std::mt19937 rng_{42};
};

#define CORNICHE_ROBOTS(Fixture)                                                   \
  INSTANTIATE_TEST_SUITE_P(Robots, Fixture, ::testing::Values("mistral", "jvrc1"), \
                           [](const auto& info) { return info.param; })

}  // namespace corniche::model::test
