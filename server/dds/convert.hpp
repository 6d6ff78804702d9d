// Conversions between the IDL samples (proto/corniche.idl) and the server's own types. Samples
// built here point into the C++ objects they came from (no copies): keep those alive and
// unchanged until the write returns.
#pragma once

#include <string>
#include <vector>

#include "proto/dds.hpp"
#include "server/core/command.hpp"
#include "server/core/event.hpp"
#include "server/core/snapshot.hpp"

namespace corniche::dds {

/// The command a sample carries (strings copied; the sample may be returned afterwards).
core::Command from_idl(const corniche_msg_Command& c);
/// A stance from its sample.
scene::Stance from_idl(const corniche_msg_Stance& s);

/// Storage behind the pointers of a RobotState sample, reused from one write to the next.
struct StateBuffers {
  std::vector<char*> names;
  std::vector<corniche_msg_ContactWrench> contacts;
};
/// Fills `out` from `s`; `instance` must outlive the write.
void to_idl(const core::Snapshot& s, const std::string& instance, StateBuffers& buf,
            corniche_msg_RobotState& out);

/// Storage behind a StanceSequence sample.
struct StanceBuffers {
  std::vector<corniche_msg_Stance> stances;
  std::vector<std::vector<corniche_msg_Contact>> contacts;
  std::vector<std::vector<corniche_msg_Point2>> polygons;  // per robot surface of the layout
};
/// Fills `out` from the stance sequence of `s` (with each contact's polygon from the robot
/// layout and its friction: the contact's own, else min(robot surface, environment surface)).
void to_idl_stances(const core::Snapshot& s, const std::string& instance, StanceBuffers& buf,
                    corniche_msg_StanceSequence& out);

/// Storage behind a PreviewPlan sample.
struct PlanBuffers {
  std::vector<corniche_msg_PlanSample> samples;
};
void to_idl(const core::PlanView& p, const std::string& instance, PlanBuffers& buf,
            corniche_msg_PreviewPlan& out);

/// Fills an Event sample (points into `e` and `instance`).
void to_idl(const core::Event& e, const std::string& instance, corniche_msg_Event& out);
/// Fills a CommandReply sample (points into `r` and `instance`).
void to_idl(const core::Reply& r, const std::string& instance, corniche_msg_CommandReply& out);

/// Storage behind a ROS 2 JointState sample.
struct JointStateBuffers {
  std::vector<char*> names;
  std::string frame_id = "base";
};
void to_joint_state(const core::Snapshot& s, JointStateBuffers& buf,
                    sensor_msgs_msg_dds__JointState_& out);

}  // namespace corniche::dds
