#include "proto/dds.hpp"

#include <algorithm>

namespace corniche::proto {

DdsError::DdsError(const std::string& what, dds_return_t rc)
    : std::runtime_error(what + ": " + dds_strretcode(rc)), rc_(rc) {}

dds_entity_t check(dds_entity_t rc, const char* what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

Participant::Participant(dds_domainid_t domain) {
  handle_ = check(dds_create_participant(domain, nullptr, nullptr), "dds_create_participant");
}

Participant::~Participant() {
  if (handle_ > 0) dds_delete(handle_);
}

Participant& Participant::operator=(Participant&& o) noexcept {
  if (this != &o) {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = o.handle_;
    o.handle_ = 0;
  }
  return *this;
}

const char* topic_name(Topic t) {
  switch (t) {
    case Topic::State:
      return "corniche/state";
    case Topic::Plan:
      return "corniche/plan";
    case Topic::Stances:
      return "corniche/stances";
    case Topic::Events:
      return "corniche/events";
    case Topic::Commands:
      return "corniche/commands";
    case Topic::Replies:
      return "corniche/replies";
    case Topic::JointStates:
      return "rt/joint_states";
  }
  return "";
}

const dds_topic_descriptor_t* topic_descriptor(Topic t) {
  switch (t) {
    case Topic::State:
      return &corniche_msg_RobotState_desc;
    case Topic::Plan:
      return &corniche_msg_PreviewPlan_desc;
    case Topic::Stances:
      return &corniche_msg_StanceSequence_desc;
    case Topic::Events:
      return &corniche_msg_Event_desc;
    case Topic::Commands:
      return &corniche_msg_Command_desc;
    case Topic::Replies:
      return &corniche_msg_CommandReply_desc;
    case Topic::JointStates:
      return &sensor_msgs_msg_dds__JointState__desc;
  }
  return nullptr;
}

namespace {

// Reliable with a keep-last history; transient local also keeps `depth` samples for late
// joiners, which the durability service QoS (not the history QoS) governs in Cyclone.
QosPtr reliable_qos(int32_t depth, bool transient_local) {
  QosPtr q(dds_create_qos());
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  if (transient_local) {
    dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_durability_service(q.get(), 0, DDS_HISTORY_KEEP_LAST, depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  } else {
    dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  }
  return q;
}

}  // namespace

QosPtr topic_qos(Topic t) {
  switch (t) {
    case Topic::State: {
      QosPtr q(dds_create_qos());
      dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
      return q;
    }
    case Topic::Plan:
    case Topic::Stances:
      return reliable_qos(1, true);
    case Topic::Events:
      return reliable_qos(256, false);
    case Topic::Commands:
      return reliable_qos(64, false);
    case Topic::Replies:
      return reliable_qos(64, true);
    case Topic::JointStates:
      return reliable_qos(10, false);
  }
  return QosPtr(dds_create_qos());
}

bool valid_instance_name(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

std::string instance_partition(std::string_view name) {
  return "corniche." + std::string(name);
}

InstanceScope make_instance_scope(dds_entity_t participant, std::string_view instance) {
  if (!valid_instance_name(instance)) {
    throw DdsError("instance name '" + std::string(instance) + "' (use 1-64 of [A-Za-z0-9_-])",
                   DDS_RETCODE_BAD_PARAMETER);
  }
  const std::string partition = instance_partition(instance);
  const char* parts[] = {partition.c_str()};
  QosPtr q(dds_create_qos());
  dds_qset_partition(q.get(), 1, parts);
  InstanceScope s;
  s.publisher = check(dds_create_publisher(participant, q.get(), nullptr), "dds_create_publisher");
  s.subscriber =
      check(dds_create_subscriber(participant, q.get(), nullptr), "dds_create_subscriber");
  return s;
}

dds_entity_t make_topic(dds_entity_t participant, Topic t) {
  QosPtr q = topic_qos(t);
  return check(dds_create_topic(participant, topic_descriptor(t), topic_name(t), q.get(), nullptr),
               topic_name(t));
}

dds_entity_t make_writer(dds_entity_t publisher, dds_entity_t topic, Topic t) {
  QosPtr q = topic_qos(t);
  return check(dds_create_writer(publisher, topic, q.get(), nullptr), "dds_create_writer");
}

dds_entity_t make_reader(dds_entity_t subscriber, dds_entity_t topic, Topic t) {
  QosPtr q = topic_qos(t);
  return check(dds_create_reader(subscriber, topic, q.get(), nullptr), "dds_create_reader");
}

const char* reply_code_name(corniche_msg_ReplyCode c) {
  switch (c) {
    case corniche_msg_REPLY_ACCEPTED:
      return "accepted";
    case corniche_msg_REPLY_INVALID_VALUE:
      return "invalid_value";
    case corniche_msg_REPLY_INVALID_ARGUMENT:
      return "invalid_argument";
    case corniche_msg_REPLY_UNKNOWN_STANCE:
      return "unknown_stance";
    case corniche_msg_REPLY_UNKNOWN_SURFACE:
      return "unknown_surface";
    case corniche_msg_REPLY_UNKNOWN_OBJECT:
      return "unknown_object";
    case corniche_msg_REPLY_CONTACT_OFF_SURFACE:
      return "contact_off_surface";
    case corniche_msg_REPLY_STANCE_LOCKED:
      return "stance_locked";
    case corniche_msg_REPLY_INFEASIBLE:
      return "infeasible";
    case corniche_msg_REPLY_OUT_OF_REACH:
      return "out_of_reach";
    case corniche_msg_REPLY_WRONG_STATE:
      return "wrong_state";
    case corniche_msg_REPLY_LOAD_FAILED:
      return "load_failed";
    case corniche_msg_REPLY_QUEUE_FULL:
      return "queue_full";
    case corniche_msg_REPLY_SHUTTING_DOWN:
      return "shutting_down";
    case corniche_msg_REPLY_INTERNAL:
      return "internal";
  }
  return "unknown";
}

const char* event_kind_name(corniche_msg_EventKind k) {
  switch (k) {
    case corniche_msg_EVENT_STANCE_REACHED:
      return "stance_reached";
    case corniche_msg_EVENT_CONTACT_MADE:
      return "contact_made";
    case corniche_msg_EVENT_CONTACT_BROKEN:
      return "contact_broken";
    case corniche_msg_EVENT_OBJECT_PICKED:
      return "object_picked";
    case corniche_msg_EVENT_OBJECT_RELEASED:
      return "object_released";
    case corniche_msg_EVENT_PLAN_INFEASIBLE:
      return "plan_infeasible";
    case corniche_msg_EVENT_FALL_DETECTED:
      return "fall_detected";
    case corniche_msg_EVENT_SEQUENCE_DONE:
      return "sequence_done";
    case corniche_msg_EVENT_PAUSED:
      return "paused";
    case corniche_msg_EVENT_RESUMED:
      return "resumed";
    case corniche_msg_EVENT_RESET:
      return "reset";
    case corniche_msg_EVENT_SCENE_LOADED:
      return "scene_loaded";
  }
  return "unknown";
}

const char* command_kind_name(corniche_msg_CommandKind k) {
  switch (k) {
    case corniche_msg_CMD_INSERT_STANCE:
      return "insert_stance";
    case corniche_msg_CMD_UPDATE_STANCE:
      return "update_stance";
    case corniche_msg_CMD_DELETE_STANCE:
      return "delete_stance";
    case corniche_msg_CMD_MOVE_CONTACT:
      return "move_contact";
    case corniche_msg_CMD_SET_TIMING:
      return "set_timing";
    case corniche_msg_CMD_PICKUP:
      return "pickup";
    case corniche_msg_CMD_RELEASE:
      return "release";
    case corniche_msg_CMD_PAUSE:
      return "pause";
    case corniche_msg_CMD_RESUME:
      return "resume";
    case corniche_msg_CMD_STEP:
      return "step";
    case corniche_msg_CMD_RESET:
      return "reset";
    case corniche_msg_CMD_LOAD_SCENE:
      return "load_scene";
    case corniche_msg_CMD_SET_CLOCK:
      return "set_clock";
  }
  return "unknown";
}

const char* clock_mode_name(corniche_msg_ClockMode m) {
  switch (m) {
    case corniche_msg_CLOCK_REALTIME:
      return "realtime";
    case corniche_msg_CLOCK_FAST:
      return "fast";
    case corniche_msg_CLOCK_STEPPED:
      return "stepped";
  }
  return "unknown";
}

}  // namespace corniche::proto
