// Commands to the simulation (from DDS, the browser or a journal), their replies, and the
// queue through which every source reaches the simulation thread with the same validation.
//
// Life of a command: `CommandQueue::submit` runs the checks that need no simulation state
// (`validate_fields`: NaN/Inf, quaternions, ranges, required fields) and rejects at once, or
// queues it; the simulation thread takes it between two steps, runs the checks that need the
// current state (names, executed stances, contact on a surface, feasibility, reach), applies it
// or rejects it, and replies exactly once. A rejected command changes nothing.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "control/scene/scene.hpp"
#include "server/core/snapshot.hpp"

namespace corniche::core {

/// What a command asks for. Order and meaning match `corniche_msg_CommandKind` in the IDL.
enum class CommandKind {
  InsertStance,  ///< `stance` inserted before `stance_index` (== count appends)
  UpdateStance,  ///< stance `stance_index`/`stance_label` replaced by `stance`
  DeleteStance,  ///< stance `stance_index`/`stance_label` removed
  MoveContact,   ///< contact `robot_surface` of the stance moved to `pose` (and
                 ///< `environment_surface`)
  SetTiming,     ///< transition into the stance lasts `duration` s
  Pickup,        ///< pick up `object`
  Release,       ///< release the held object (`object` optional, must match if given)
  Pause,
  Resume,
  Step,       ///< advance `steps` physics steps, then pause
  Reset,      ///< back to the initial state of the current scene
  LoadScene,  ///< load `scene` (a file, or a name under assets/scenes) and reset
  SetClock,   ///< switch to `clock`
};

/// Why a command was rejected, or that it was accepted. Order matches `corniche_msg_ReplyCode`.
enum class ReplyCode {
  Accepted,
  InvalidValue,     ///< NaN, Inf, non-unit quaternion, negative duration, ...
  InvalidArgument,  ///< missing field, index out of range, bad enum value
  UnknownStance,
  UnknownSurface,  ///< robot or environment surface name
  UnknownObject,
  ContactOffSurface,  ///< the contact pose lies on no environment surface
  StanceLocked,       ///< edit of a stance already executed or in progress
  Infeasible,         ///< the edit would make the preview infeasible
  OutOfReach,         ///< pickup of an object out of reach
  WrongState,         ///< e.g. release while holding nothing
  LoadFailed,         ///< the scene file cannot be read
  QueueFull,
  ShuttingDown,
  Internal,
};

/// One command. Fields not used by `kind` are ignored (see CommandKind).
struct Command {
  std::uint64_t id = 0;  ///< chosen by the sender; echoed in the reply
  std::string client;    ///< free text naming the sender; echoed in the reply
  CommandKind kind = CommandKind::Pause;
  int stance_index = -1;                  ///< -1 when `stance_label` names the stance
  std::string stance_label;               ///< used when stance_index < 0
  scene::Stance stance;                   ///< InsertStance, UpdateStance
  std::string robot_surface;              ///< MoveContact
  std::string environment_surface;        ///< MoveContact; empty keeps the contact's surface
  scene::Pose pose;                       ///< MoveContact
  double duration = -1.0;                 ///< SetTiming, s (> 0)
  std::string object;                     ///< Pickup, Release
  std::uint32_t steps = 0;                ///< Step (> 0)
  std::string scene;                      ///< LoadScene
  ClockMode clock = ClockMode::Realtime;  ///< SetClock
};

/// The single answer to a command.
struct Reply {
  std::uint64_t id = 0;
  std::string client;
  ReplyCode code = ReplyCode::Accepted;
  std::uint64_t step = 0;  ///< step at which an accepted command took effect
  std::string field;       ///< offending field of a rejection, e.g. "stance.contacts[1].pose"
  std::string message;     ///< human-readable reason naming the field

  bool accepted() const { return code == ReplyCode::Accepted; }
};

/// A rejection reply for `c`.
Reply reject(const Command& c, ReplyCode code, std::string field, std::string message);
/// An acceptance reply for `c` that took effect at `step`.
Reply accept(const Command& c, std::uint64_t step, std::string message = {});

/// Stable lowercase names ("insert_stance", "unknown_stance", "fast"), as used in JSON/YAML.
const char* to_string(CommandKind k);
const char* to_string(ReplyCode c);
const char* to_string(ClockMode m);
std::optional<CommandKind> command_kind_from_string(std::string_view s);
std::optional<ReplyCode> reply_code_from_string(std::string_view s);
std::optional<ClockMode> clock_mode_from_string(std::string_view s);

/// Checks that need no simulation state (finite numbers, unit quaternions, positive durations
/// and step counts, required names); the rejection names the field, or nothing if it passes.
std::optional<Reply> validate_fields(const Command& c);

/// A queued command and the way to answer it.
struct PendingCommand {
  Command command;
  std::function<void(const Reply&)> reply;  ///< called exactly once, from the simulation thread
};

/// Multi-producer, single-consumer queue of validated commands. Thread-safe.
class CommandQueue {
 public:
  /// A queue holding at most `capacity` commands; more are rejected with QueueFull.
  explicit CommandQueue(std::size_t capacity = 256);

  /// Validates and queues `c`; `on_reply` is called exactly once: at once (from this thread) on
  /// a field rejection, a full queue or after close(), else from the simulation thread.
  void submit(Command c, std::function<void(const Reply&)> on_reply);

  /// Same, with the reply delivered through a future.
  std::future<Reply> submit(Command c);

  /// Moves every queued command to `out` (simulation thread); returns how many.
  std::size_t drain(std::vector<PendingCommand>& out);

  /// Waits until a command is queued, `deadline` passes or the queue is closed; true if a
  /// command is waiting.
  bool wait_until(std::chrono::steady_clock::time_point deadline);

  /// Wakes the waiting consumer without a command (e.g. to notice a shutdown request).
  void wake();

  /// Refuses further commands and answers the queued ones with ShuttingDown.
  void close();

  std::size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable queued_;
  std::deque<PendingCommand> queue_;
  std::size_t capacity_;
  bool closed_ = false;
  bool woken_ = false;
};

}  // namespace corniche::core
