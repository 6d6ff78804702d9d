// A client's connection to one Corniche server over DDS: sends commands and waits for their
// single reply, and follows the state, the stance sequence and the events. Plain C++ views of
// the samples so the rest of the client never touches the generated C types.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "proto/dds.hpp"

namespace corniche::client {

struct ContactView {
  std::string robot_surface, environment_surface;
  std::array<double, 3> position{};
  std::array<double, 4> orientation{0, 0, 0, 1};  ///< x y z w
  std::array<double, 3> force{};
  double friction = -1.0;
};

struct StateView {
  std::uint64_t step = 0;
  double sim_time = 0.0;
  std::array<double, 3> base{}, com{};
  std::size_t joints = 0;
  std::vector<ContactView> contacts;  ///< measured
  std::string phase, held_object, clock;
  int active_stance = -1;
  std::uint32_t stances_done = 0, stance_count = 0, stance_revision = 0;
  bool paused = false, fallen = false, done = false;
  double realtime_factor = 0.0;
};

struct StanceItem {
  std::string label, status;  ///< status: done, active, future
  double duration = -1.0;
  std::vector<ContactView> contacts;
};

struct StancesView {
  std::uint32_t revision = 0;
  std::string scene;
  int active = -1;
  std::uint32_t done = 0;
  std::vector<StanceItem> stances;
};

struct EventView {
  std::uint64_t seq = 0, step = 0;
  double sim_time = 0.0;
  std::string kind, subject, message;
  int stance = -1;
};

struct ReplyView {
  std::uint64_t id = 0;
  std::string code;  ///< "accepted", "unknown_stance", ...
  std::uint64_t step = 0;
  std::string field, message;
  bool accepted() const { return code == "accepted"; }
};

/// Thrown when the server cannot be reached or does not answer in time.
class SessionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Session {
 public:
  /// Joins `domain` and addresses the server named `server`; throws proto::DdsError.
  Session(dds_domainid_t domain, std::string server, std::string client_name = "corniche");
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Waits until the server's command reader and reply writer are matched; throws
  /// SessionError naming the server after `timeout`.
  void connect(std::chrono::milliseconds timeout);

  /// Sends `c` (its instance, id and client are set here) and waits for its reply; throws
  /// SessionError on timeout.
  ReplyView send(corniche_msg_Command& c, std::chrono::milliseconds timeout);

  /// The newest state received, waiting up to `timeout` for a first one.
  std::optional<StateView> state(std::chrono::milliseconds timeout);
  /// A state newer than the last one returned, waiting up to `timeout`.
  std::optional<StateView> next_state(std::chrono::milliseconds timeout);
  /// The current stance sequence (transient local: available to a late joiner).
  std::optional<StancesView> stances(std::chrono::milliseconds timeout);
  /// Events received since the last call (they are read from the moment of construction).
  std::vector<EventView> events();

  const std::string& server() const { return server_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string server_;
};

}  // namespace corniche::client
