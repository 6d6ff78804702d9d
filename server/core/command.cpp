#include "server/core/command.hpp"

#include <array>
#include <cmath>
#include <memory>
#include <utility>

namespace corniche::core {

Reply reject(const Command& c, ReplyCode code, std::string field, std::string message) {
  Reply r;
  r.id = c.id;
  r.client = c.client;
  r.code = code;
  r.field = std::move(field);
  r.message = std::move(message);
  return r;
}

Reply accept(const Command& c, std::uint64_t step, std::string message) {
  Reply r;
  r.id = c.id;
  r.client = c.client;
  r.code = ReplyCode::Accepted;
  r.step = step;
  r.message = std::move(message);
  return r;
}

namespace {

constexpr std::array<const char*, 13> kKindNames = {
    "insert_stance", "update_stance", "delete_stance", "move_contact", "set_timing",
    "pickup",        "release",       "pause",         "resume",       "step",
    "reset",         "load_scene",    "set_clock"};
constexpr std::array<const char*, 15> kCodeNames = {"accepted",
                                                    "invalid_value",
                                                    "invalid_argument",
                                                    "unknown_stance",
                                                    "unknown_surface",
                                                    "unknown_object",
                                                    "contact_off_surface",
                                                    "stance_locked",
                                                    "infeasible",
                                                    "out_of_reach",
                                                    "wrong_state",
                                                    "load_failed",
                                                    "queue_full",
                                                    "shutting_down",
                                                    "internal"};
constexpr std::array<const char*, 3> kClockNames = {"realtime", "fast", "stepped"};

template <typename E, std::size_t N>
std::optional<E> from_names(const std::array<const char*, N>& names, std::string_view s) {
  for (std::size_t i = 0; i < N; ++i) {
    if (s == names[i]) return static_cast<E>(i);
  }
  return std::nullopt;
}

bool finite(const Eigen::Vector3d& v) {
  return v.allFinite();
}

// A pose is usable if every number is finite and the quaternion is unit up to 1e-6: a client
// normalising in single precision still passes, a zero or garbage quaternion does not.
std::optional<std::string> pose_problem(const scene::Pose& p) {
  if (!finite(p.position)) return "position is not finite";
  if (!p.orientation.coeffs().allFinite()) return "orientation is not finite";
  if (std::abs(p.orientation.norm() - 1.0) > 1e-6) return "orientation is not a unit quaternion";
  return std::nullopt;
}

std::optional<Reply> stance_problem(const Command& c, const scene::Stance& s,
                                    const std::string& prefix) {
  if (s.contacts.empty()) {
    return reject(c, ReplyCode::InvalidArgument, prefix + ".contacts", "a stance needs a contact");
  }
  for (std::size_t i = 0; i < s.contacts.size(); ++i) {
    const scene::Contact& k = s.contacts[i];
    const std::string f = prefix + ".contacts[" + std::to_string(i) + "]";
    if (k.robot_surface.empty()) {
      return reject(c, ReplyCode::InvalidArgument, f + ".robot_surface",
                    f + ".robot_surface is empty");
    }
    if (k.environment_surface.empty()) {
      return reject(c, ReplyCode::InvalidArgument, f + ".environment_surface",
                    f + ".environment_surface is empty");
    }
    if (auto why = pose_problem(k.pose)) {
      return reject(c, ReplyCode::InvalidValue, f + ".pose", f + ".pose: " + *why);
    }
    if (k.friction && !(std::isfinite(*k.friction) && *k.friction >= 0.0)) {
      return reject(c, ReplyCode::InvalidValue, f + ".friction",
                    f + ".friction must be finite and >= 0");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (s.contacts[j].robot_surface == k.robot_surface) {
        return reject(c, ReplyCode::InvalidArgument, f + ".robot_surface",
                      f + ".robot_surface '" + k.robot_surface + "' appears twice in the stance");
      }
    }
  }
  if (s.com && !finite(*s.com)) {
    return reject(c, ReplyCode::InvalidValue, prefix + ".com", prefix + ".com is not finite");
  }
  if (s.duration && !(std::isfinite(*s.duration) && *s.duration > 0.0)) {
    return reject(c, ReplyCode::InvalidValue, prefix + ".duration",
                  prefix + ".duration must be finite and > 0");
  }
  return std::nullopt;
}

bool addresses_stance(CommandKind k) {
  return k == CommandKind::UpdateStance || k == CommandKind::DeleteStance ||
         k == CommandKind::MoveContact || k == CommandKind::SetTiming;
}

}  // namespace

const char* to_string(CommandKind k) {
  return kKindNames.at(static_cast<std::size_t>(k));
}
const char* to_string(ReplyCode c) {
  return kCodeNames.at(static_cast<std::size_t>(c));
}
const char* to_string(ClockMode m) {
  return kClockNames.at(static_cast<std::size_t>(m));
}
std::optional<CommandKind> command_kind_from_string(std::string_view s) {
  return from_names<CommandKind>(kKindNames, s);
}
std::optional<ReplyCode> reply_code_from_string(std::string_view s) {
  return from_names<ReplyCode>(kCodeNames, s);
}
std::optional<ClockMode> clock_mode_from_string(std::string_view s) {
  return from_names<ClockMode>(kClockNames, s);
}

std::optional<Reply> validate_fields(const Command& c) {
  if (static_cast<int>(c.kind) < 0 || static_cast<std::size_t>(c.kind) >= kKindNames.size()) {
    return reject(c, ReplyCode::InvalidArgument, "kind", "kind is not a known command");
  }
  if (addresses_stance(c.kind) && c.stance_index < 0 && c.stance_label.empty()) {
    return reject(c, ReplyCode::InvalidArgument, "stance_index",
                  "stance_index or stance_label must name the stance");
  }
  switch (c.kind) {
    case CommandKind::InsertStance:
      if (c.stance_index < 0) {
        return reject(c, ReplyCode::InvalidArgument, "stance_index",
                      "stance_index (the position to insert at) must be >= 0");
      }
      return stance_problem(c, c.stance, "stance");
    case CommandKind::UpdateStance:
      return stance_problem(c, c.stance, "stance");
    case CommandKind::MoveContact:
      if (c.robot_surface.empty()) {
        return reject(c, ReplyCode::InvalidArgument, "robot_surface",
                      "robot_surface must name the contact to move");
      }
      if (auto why = pose_problem(c.pose)) {
        return reject(c, ReplyCode::InvalidValue, "pose", "pose: " + *why);
      }
      return std::nullopt;
    case CommandKind::SetTiming:
      if (!(std::isfinite(c.duration) && c.duration > 0.0)) {
        return reject(c, ReplyCode::InvalidValue, "duration", "duration must be finite and > 0");
      }
      return std::nullopt;
    case CommandKind::Pickup:
      if (c.object.empty()) {
        return reject(c, ReplyCode::InvalidArgument, "object", "object must name the object");
      }
      return std::nullopt;
    case CommandKind::Step:
      if (c.steps == 0) {
        return reject(c, ReplyCode::InvalidArgument, "steps", "steps must be > 0");
      }
      return std::nullopt;
    case CommandKind::LoadScene:
      if (c.scene.empty()) {
        return reject(c, ReplyCode::InvalidArgument, "scene", "scene must name a scene");
      }
      return std::nullopt;
    case CommandKind::SetClock:
      if (static_cast<int>(c.clock) < 0 ||
          static_cast<std::size_t>(c.clock) >= kClockNames.size()) {
        return reject(c, ReplyCode::InvalidArgument, "clock", "clock is not a known mode");
      }
      return std::nullopt;
    default:
      return std::nullopt;
  }
}

CommandQueue::CommandQueue(std::size_t capacity) : capacity_(capacity) {}

void CommandQueue::submit(Command c, std::function<void(const Reply&)> on_reply) {
  if (auto rejected = validate_fields(c)) {
    on_reply(*rejected);
    return;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  if (closed_) {
    lock.unlock();
    on_reply(reject(c, ReplyCode::ShuttingDown, "", "the server is shutting down"));
    return;
  }
  if (queue_.size() >= capacity_) {
    lock.unlock();
    on_reply(reject(c, ReplyCode::QueueFull, "",
                    "the command queue is full (" + std::to_string(capacity_) + " waiting)"));
    return;
  }
  queue_.push_back(PendingCommand{std::move(c), std::move(on_reply)});
  lock.unlock();
  queued_.notify_one();
}

std::future<Reply> CommandQueue::submit(Command c) {
  auto promise = std::make_shared<std::promise<Reply>>();
  std::future<Reply> f = promise->get_future();
  submit(std::move(c), [promise](const Reply& r) { promise->set_value(r); });
  return f;
}

std::size_t CommandQueue::drain(std::vector<PendingCommand>& out) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::size_t n = queue_.size();
  for (auto& p : queue_) out.push_back(std::move(p));
  queue_.clear();
  woken_ = false;
  return n;
}

bool CommandQueue::wait_until(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  queued_.wait_until(lock, deadline, [&] { return !queue_.empty() || closed_ || woken_; });
  woken_ = false;
  return !queue_.empty();
}

void CommandQueue::wake() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    woken_ = true;
  }
  queued_.notify_all();
}

void CommandQueue::close() {
  std::deque<PendingCommand> left;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    left.swap(queue_);
  }
  queued_.notify_all();
  for (auto& p : left) {
    p.reply(reject(p.command, ReplyCode::ShuttingDown, "", "the server is shutting down"));
  }
}

std::size_t CommandQueue::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queue_.size();
}

}  // namespace corniche::core
