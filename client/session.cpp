#include "client/session.hpp"

#include <cstring>
#include <random>
#include <thread>

namespace corniche::client {

using proto::Topic;
using Clock = std::chrono::steady_clock;

namespace {

ContactView contact_view(const corniche_msg_Contact& c) {
  ContactView v;
  v.robot_surface = proto::str(c.robot_surface);
  v.environment_surface = proto::str(c.environment_surface);
  for (int i = 0; i < 3; ++i) v.position[i] = c.pose.position[i];
  for (int i = 0; i < 4; ++i) v.orientation[i] = c.pose.orientation[i];
  v.friction = c.friction;
  return v;
}

StateView state_view(const corniche_msg_RobotState& s) {
  StateView v;
  v.step = s.step;
  v.sim_time = s.sim_time;
  for (int i = 0; i < 3; ++i) {
    v.base[i] = s.base.position[i];
    v.com[i] = s.com[i];
  }
  v.joints = s.joint_names._length;
  for (uint32_t i = 0; i < s.contacts._length; ++i) {
    const corniche_msg_ContactWrench& w = s.contacts._buffer[i];
    ContactView c;
    c.robot_surface = proto::str(w.robot_surface);
    c.environment_surface = proto::str(w.environment_surface);
    for (int k = 0; k < 3; ++k) {
      c.position[k] = w.pose.position[k];
      c.force[k] = w.force[k];
    }
    for (int k = 0; k < 4; ++k) c.orientation[k] = w.pose.orientation[k];
    v.contacts.push_back(std::move(c));
  }
  v.phase = proto::str(s.phase);
  v.held_object = proto::str(s.held_object);
  v.clock = proto::clock_mode_name(s.clock);
  v.active_stance = s.active_stance;
  v.stances_done = s.stances_done;
  v.stance_count = s.stance_count;
  v.stance_revision = s.stance_revision;
  v.paused = s.paused;
  v.fallen = s.fallen;
  v.done = s.done;
  v.realtime_factor = s.realtime_factor;
  return v;
}

const char* status_name(corniche_msg_StanceStatus s) {
  switch (s) {
    case corniche_msg_STANCE_DONE:
      return "done";
    case corniche_msg_STANCE_ACTIVE:
      return "active";
    case corniche_msg_STANCE_FUTURE:
      return "future";
  }
  return "unknown";
}

StancesView stances_view(const corniche_msg_StanceSequence& s) {
  StancesView v;
  v.revision = s.revision;
  v.scene = proto::str(s.scene);
  v.active = s.active;
  v.done = s.done;
  for (uint32_t i = 0; i < s.stances._length; ++i) {
    const corniche_msg_Stance& st = s.stances._buffer[i];
    StanceItem it;
    it.label = proto::str(st.label);
    it.status = status_name(st.status);
    it.duration = st.duration;
    for (uint32_t k = 0; k < st.contacts._length; ++k)
      it.contacts.push_back(contact_view(st.contacts._buffer[k]));
    v.stances.push_back(std::move(it));
  }
  return v;
}

// Takes every available sample of `reader`, handing each valid one to `f`.
template <typename T, typename F>
void take_all(dds_entity_t reader, F&& f) {
  constexpr int kMax = 32;
  void* samples[kMax];
  dds_sample_info_t infos[kMax];
  for (;;) {
    std::memset(samples, 0, sizeof samples);
    const dds_return_t n = dds_take(reader, samples, infos, kMax, kMax);
    if (n <= 0) return;
    for (int i = 0; i < n; ++i) {
      if (infos[i].valid_data) f(*static_cast<const T*>(samples[i]));
    }
    dds_return_loan(reader, samples, n);
  }
}

}  // namespace

struct Session::Impl {
  proto::Participant participant;
  dds_entity_t commands_w = 0, replies_r = 0, state_r = 0, stances_r = 0, events_r = 0;
  dds_entity_t waitset = 0;
  std::string client;
  std::uint64_t next_id;
  std::optional<StateView> last_state;
  std::uint64_t state_serial = 0, returned_serial = 0;
  std::optional<StancesView> last_stances;
  std::vector<EventView> pending_events;

  Impl(dds_domainid_t domain, const std::string& server, std::string name)
      : participant(domain), client(std::move(name)) {
    const dds_entity_t pp = participant.get();
    const proto::InstanceScope scope = proto::make_instance_scope(pp, server);
    auto reader = [&](Topic t) {
      return proto::make_reader(scope.subscriber, proto::make_topic(pp, t), t);
    };
    replies_r = reader(Topic::Replies);
    state_r = reader(Topic::State);
    stances_r = reader(Topic::Stances);
    events_r = reader(Topic::Events);
    commands_w = proto::make_writer(scope.publisher, proto::make_topic(pp, Topic::Commands),
                                    Topic::Commands);
    waitset = proto::check(dds_create_waitset(pp), "dds_create_waitset");
    for (dds_entity_t r : {replies_r, state_r, stances_r, events_r}) {
      proto::check(dds_set_status_mask(r, DDS_DATA_AVAILABLE_STATUS), "dds_set_status_mask");
      proto::check(dds_waitset_attach(waitset, r, r), "dds_waitset_attach");
    }
    // ids: a random 32-bit prefix per session, then a counter (unique across clients in practice)
    std::random_device rd;
    next_id = (static_cast<std::uint64_t>(rd()) << 32) | 1u;
  }

  // Reads everything that arrived; replies go to `replies`.
  void drain(std::vector<ReplyView>* replies) {
    take_all<corniche_msg_RobotState>(state_r, [&](const corniche_msg_RobotState& s) {
      last_state = state_view(s);
      ++state_serial;
    });
    take_all<corniche_msg_StanceSequence>(
        stances_r, [&](const corniche_msg_StanceSequence& s) { last_stances = stances_view(s); });
    take_all<corniche_msg_Event>(events_r, [&](const corniche_msg_Event& e) {
      EventView v;
      v.seq = e.seq;
      v.step = e.step;
      v.sim_time = e.sim_time;
      v.kind = proto::event_kind_name(e.kind);
      v.subject = proto::str(e.subject);
      v.message = proto::str(e.message);
      v.stance = e.stance_index;
      pending_events.push_back(std::move(v));
    });
    take_all<corniche_msg_CommandReply>(replies_r, [&](const corniche_msg_CommandReply& r) {
      if (replies == nullptr) return;
      ReplyView v;
      v.id = r.id;
      v.code = proto::reply_code_name(r.code);
      v.step = r.step;
      v.field = proto::str(r.field);
      v.message = proto::str(r.message);
      replies->push_back(std::move(v));
    });
  }

  // Waits for data on any reader until `deadline`; false on timeout.
  bool wait(Clock::time_point deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now());
    if (left.count() <= 0) return false;
    dds_attach_t xs[4];
    return dds_waitset_wait(waitset, xs, 4, left.count()) > 0;
  }
};

Session::Session(dds_domainid_t domain, std::string server, std::string client_name)
    : impl_(std::make_unique<Impl>(domain, server, std::move(client_name))),
      server_(std::move(server)) {}

Session::~Session() = default;

void Session::connect(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    dds_publication_matched_status_t pub{};
    dds_subscription_matched_status_t sub{};
    dds_get_publication_matched_status(impl_->commands_w, &pub);
    dds_get_subscription_matched_status(impl_->replies_r, &sub);
    if (pub.current_count > 0 && sub.current_count > 0) return;
    if (Clock::now() >= deadline) {
      throw SessionError("no server '" + server_ + "' answers on this DDS domain (waited " +
                         std::to_string(timeout.count()) + " ms)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

ReplyView Session::send(corniche_msg_Command& c, std::chrono::milliseconds timeout) {
  const std::uint64_t id = impl_->next_id++;
  c.id = id;
  c.instance = const_cast<char*>(server_.c_str());
  c.client = const_cast<char*>(impl_->client.c_str());
  const dds_return_t rc = dds_write(impl_->commands_w, &c);
  if (rc < 0) throw SessionError(std::string("command not sent: ") + dds_strretcode(rc));
  const auto deadline = Clock::now() + timeout;
  std::vector<ReplyView> replies;
  for (;;) {
    replies.clear();
    impl_->drain(&replies);
    for (ReplyView& r : replies) {
      if (r.id == id) return r;
    }
    if (!impl_->wait(deadline)) {
      impl_->drain(&replies);
      for (ReplyView& r : replies) {
        if (r.id == id) return r;
      }
      throw SessionError("server '" + server_ + "' did not reply within " +
                         std::to_string(timeout.count()) + " ms");
    }
  }
}

std::optional<StateView> Session::state(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  impl_->drain(nullptr);
  while (!impl_->last_state && impl_->wait(deadline)) impl_->drain(nullptr);
  impl_->returned_serial = impl_->state_serial;
  return impl_->last_state;
}

std::optional<StateView> Session::next_state(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  impl_->drain(nullptr);
  while (impl_->state_serial == impl_->returned_serial && impl_->wait(deadline))
    impl_->drain(nullptr);
  if (impl_->state_serial == impl_->returned_serial) return std::nullopt;
  impl_->returned_serial = impl_->state_serial;
  return impl_->last_state;
}

std::optional<StancesView> Session::stances(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  impl_->drain(nullptr);
  while (!impl_->last_stances && impl_->wait(deadline)) impl_->drain(nullptr);
  return impl_->last_stances;
}

std::vector<EventView> Session::events() {
  impl_->drain(nullptr);
  std::vector<EventView> out;
  out.swap(impl_->pending_events);
  return out;
}

}  // namespace corniche::client
