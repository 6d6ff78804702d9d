#include "server/dds/bridge.hpp"

#include <spdlog/spdlog.h>

#include <cstring>
#include <mutex>

#include "server/dds/convert.hpp"

namespace corniche::dds {

using proto::Topic;

struct Bridge::Impl {
  BridgeOptions options;
  core::SnapshotBuffer& snapshots;
  core::CommandQueue& commands;
  core::EventLog& events;
  proto::Participant participant;
  dds_entity_t state_w = 0, plan_w = 0, stances_w = 0, events_w = 0, replies_w = 0, joints_w = 0;
  dds_entity_t commands_r = 0, waitset = 0, stop_guard = 0;
  std::atomic<bool> stop{false};
  std::thread publisher, receiver;

  mutable std::mutex stats_mutex;
  BridgeStats counters;
  std::mutex reply_mutex;  // replies come from the simulation thread and from the receiver

  Impl(BridgeOptions o, core::SnapshotBuffer& s, core::CommandQueue& c, core::EventLog& e)
      : options(std::move(o)), snapshots(s), commands(c), events(e), participant(options.domain) {
    const dds_entity_t pp = participant.get();
    const proto::InstanceScope scope = proto::make_instance_scope(pp, options.instance);
    auto writer = [&](Topic t) {
      return proto::make_writer(scope.publisher, proto::make_topic(pp, t), t);
    };
    state_w = writer(Topic::State);
    plan_w = writer(Topic::Plan);
    stances_w = writer(Topic::Stances);
    events_w = writer(Topic::Events);
    replies_w = writer(Topic::Replies);
    commands_r = proto::make_reader(scope.subscriber, proto::make_topic(pp, Topic::Commands),
                                    Topic::Commands);
    if (options.joint_states) {  // ROS 2 uses the default partition
      joints_w =
          proto::make_writer(pp, proto::make_topic(pp, Topic::JointStates), Topic::JointStates);
    }
    waitset = proto::check(dds_create_waitset(pp), "dds_create_waitset");
    stop_guard = proto::check(dds_create_guardcondition(pp), "dds_create_guardcondition");
    proto::check(dds_set_status_mask(commands_r, DDS_DATA_AVAILABLE_STATUS), "dds_set_status_mask");
    proto::check(dds_waitset_attach(waitset, commands_r, commands_r), "dds_waitset_attach");
    proto::check(dds_waitset_attach(waitset, stop_guard, stop_guard), "dds_waitset_attach");
    publisher = std::thread([this] { publish_loop(); });
    receiver = std::thread([this] { receive_loop(); });
  }

  ~Impl() {
    stop = true;
    dds_set_guardcondition(stop_guard, true);
    if (publisher.joinable()) publisher.join();
    if (receiver.joinable()) receiver.join();
  }

  void count(std::uint64_t BridgeStats::*field, dds_return_t rc) {
    std::lock_guard<std::mutex> lock(stats_mutex);
    if (rc < 0) {
      ++counters.write_errors;
    } else {
      ++(counters.*field);
    }
  }

  void write_reply(const core::Reply& r) {
    corniche_msg_CommandReply sample{};
    to_idl(r, options.instance, sample);
    dds_return_t rc;
    {
      std::lock_guard<std::mutex> lock(reply_mutex);
      rc = dds_write(replies_w, &sample);
    }
    if (rc < 0) spdlog::warn("dds: reply {} not written: {}", r.id, dds_strretcode(rc));
    count(&BridgeStats::replies, rc);
  }

  void handle(const corniche_msg_Command& sample) {
    core::Command c = from_idl(sample);
    count(&BridgeStats::commands, 0);
    if (proto::str(sample.instance) != options.instance) {
      write_reply(core::reject(c, core::ReplyCode::InvalidArgument, "instance",
                               "instance '" + std::string(proto::str(sample.instance)) +
                                   "' is not this server ('" + options.instance + "')"));
      return;
    }
    commands.submit(std::move(c), [this](const core::Reply& r) { write_reply(r); });
  }

  void receive_loop() {
    constexpr int kMax = 16;
    void* samples[kMax] = {};
    dds_sample_info_t infos[kMax];
    while (!stop) {
      dds_attach_t triggered[2];
      const dds_return_t n = dds_waitset_wait(waitset, triggered, 2, DDS_MSECS(200));
      if (n < 0) {
        spdlog::error("dds: waitset: {}", dds_strretcode(n));
        return;
      }
      if (stop) return;
      for (;;) {
        std::memset(samples, 0, sizeof samples);  // null buffers: Cyclone lends its samples
        const dds_return_t got = dds_take(commands_r, samples, infos, kMax, kMax);
        if (got <= 0) break;
        for (int i = 0; i < got; ++i) {
          if (infos[i].valid_data) handle(*static_cast<const corniche_msg_Command*>(samples[i]));
        }
        dds_return_loan(commands_r, samples, got);
      }
    }
  }

  void publish_loop() {
    StateBuffers state_buf;
    StanceBuffers stance_buf;
    PlanBuffers plan_buf;
    JointStateBuffers joint_buf;
    std::shared_ptr<const core::StanceSequenceView> last_stances;
    std::shared_ptr<const scene::Scene> last_scene;
    std::shared_ptr<const core::PlanView> last_plan;
    std::uint64_t generation = 0, event_cursor = 0, last_step = ~0ull;
    double next_joint_time = -1.0;
    std::vector<core::Event> pending;
    while (!stop) {
      auto snap = snapshots.wait_newer(generation, std::chrono::milliseconds(100));
      if (stop) break;
      if (snapshots.closed()) {  // the loop has ended: nothing new will come
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      if (snap) {
        if (snap->stances && (snap->stances != last_stances || snap->scene != last_scene)) {
          corniche_msg_StanceSequence s;
          to_idl_stances(*snap, options.instance, stance_buf, s);
          count(&BridgeStats::stance_sequences, dds_write(stances_w, &s));
          last_stances = snap->stances;
          last_scene = snap->scene;
        }
        if (snap->plan && snap->plan != last_plan) {
          corniche_msg_PreviewPlan p;
          to_idl(*snap->plan, options.instance, plan_buf, p);
          count(&BridgeStats::plans, dds_write(plan_w, &p));
          last_plan = snap->plan;
        }
        if (snap->step != last_step || snap->paused) {
          corniche_msg_RobotState s;
          to_idl(*snap, options.instance, state_buf, s);
          count(&BridgeStats::states, dds_write(state_w, &s));
          last_step = snap->step;
        }
        if (joints_w != 0 &&
            (snap->sim_time >= next_joint_time || snap->sim_time < next_joint_time - 1.0)) {
          sensor_msgs_msg_dds__JointState_ j;
          to_joint_state(*snap, joint_buf, j);
          dds_write(joints_w, &j);
          next_joint_time = snap->sim_time + 1.0 / options.joint_state_rate_hz;
        }
      }
      pending.clear();
      events.since(event_cursor, pending);
      for (const core::Event& e : pending) {
        corniche_msg_Event s{};
        to_idl(e, options.instance, s);
        count(&BridgeStats::events, dds_write(events_w, &s));
      }
    }
  }
};

Bridge::Bridge(BridgeOptions options, core::SnapshotBuffer& snapshots, core::CommandQueue& commands,
               core::EventLog& events)
    : impl_(std::make_unique<Impl>(std::move(options), snapshots, commands, events)) {}

Bridge::~Bridge() = default;

BridgeStats Bridge::stats() const {
  std::lock_guard<std::mutex> lock(impl_->stats_mutex);
  return impl_->counters;
}

}  // namespace corniche::dds
