// Scripted scenarios (`corniche run SCRIPT.yaml`): a list of commands, waits on events or state
// conditions with timeouts, and expectations, run against one server. Format in client/README.md.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "client/command_spec.hpp"
#include "client/session.hpp"

namespace corniche::client {

/// `field op value [and field op value ...]` over the state, e.g. "done == true and fallen ==
/// false".
struct Condition {
  struct Term {
    std::string field, op, value;
  };
  std::vector<Term> terms;
  std::string text;
};

/// Parses a condition; throws SpecError naming `where` on an unknown field or operator.
Condition parse_condition(const std::string& text, const std::string& where);
/// Evaluates it; on false, `why` says which term failed with the value seen.
bool evaluate(const Condition& c, const StateView& s, std::string* why);

/// One step of a script.
struct ScriptStep {
  enum class Kind {
    Command,
    WaitEvent,
    WaitState,
    ExpectState,
    ExpectContact,
    ExpectStance,
    Sleep
  };
  Kind kind = Kind::Command;
  int line = 0;             ///< 1-based line in the file
  std::string description;  ///< short text for the progress bar and the report
  CommandSpec command;
  std::string expect_code = "accepted";
  std::string expect_field;    ///< empty: any
  std::string expect_message;  ///< text the reply's message must contain; empty: any
  std::string event;           ///< WaitEvent kind
  std::optional<int> event_stance;
  std::string event_subject;
  Condition condition;
  double timeout_s = 10.0;
  std::string surface;  ///< ExpectContact / ExpectStance contact
  std::array<double, 3> position{};
  double tolerance = 0.02;
  int stance_index = -1;  ///< ExpectStance
  double sleep_s = 0.0;
};

struct Script {
  std::string name;
  double timeout_s = 600.0;
  std::vector<ScriptStep> steps;
};

/// Reads a script file; throws SpecError "file:line: key: reason".
Script load_script(const std::string& file);

/// The outcome of a run.
struct ScriptResult {
  bool passed = false;
  std::size_t steps_done = 0;
  std::optional<std::size_t> failed_step;
  int failed_line = 0;
  std::string failure;  ///< what was expected and what was seen
};

/// Runs `script` on `session`; `progress(i, n, text)` is called before each step.
ScriptResult run_script(
    const Script& script, Session& session,
    const std::function<void(std::size_t, std::size_t, const std::string&)>& progress);

}  // namespace corniche::client
