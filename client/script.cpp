#include "client/script.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <thread>

namespace corniche::client {

using Clock = std::chrono::steady_clock;

namespace {

const char* const kFields[] = {"step",
                               "sim_time",
                               "active_stance",
                               "stances_done",
                               "stance_count",
                               "stance_revision",
                               "paused",
                               "fallen",
                               "done",
                               "phase",
                               "held_object",
                               "clock",
                               "realtime_factor",
                               "base_x",
                               "base_y",
                               "base_z",
                               "com_x",
                               "com_y",
                               "com_z",
                               "contacts"};
const char* const kOps[] = {"==", "!=", "<=", ">=", "<", ">"};

// The state field as text (booleans "true"/"false") and, when numeric, as a number.
std::pair<std::string, std::optional<double>> field_value(const StateView& s,
                                                          const std::string& f) {
  auto num = [](double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", x);
    return std::make_pair(std::string(b), std::optional<double>(x));
  };
  auto flag = [](bool b) {
    return std::make_pair(std::string(b ? "true" : "false"), std::optional<double>(b ? 1.0 : 0.0));
  };
  if (f == "step") return num(static_cast<double>(s.step));
  if (f == "sim_time") return num(s.sim_time);
  if (f == "active_stance") return num(s.active_stance);
  if (f == "stances_done") return num(s.stances_done);
  if (f == "stance_count") return num(s.stance_count);
  if (f == "stance_revision") return num(s.stance_revision);
  if (f == "paused") return flag(s.paused);
  if (f == "fallen") return flag(s.fallen);
  if (f == "done") return flag(s.done);
  if (f == "phase") return {s.phase, std::nullopt};
  if (f == "held_object") return {s.held_object, std::nullopt};
  if (f == "clock") return {s.clock, std::nullopt};
  if (f == "realtime_factor") return num(s.realtime_factor);
  if (f == "base_x") return num(s.base[0]);
  if (f == "base_y") return num(s.base[1]);
  if (f == "base_z") return num(s.base[2]);
  if (f == "com_x") return num(s.com[0]);
  if (f == "com_y") return num(s.com[1]);
  if (f == "com_z") return num(s.com[2]);
  if (f == "contacts") return num(static_cast<double>(s.contacts.size()));
  return {"", std::nullopt};
}

std::string describe(const CommandSpec& c) {
  std::string d = std::string("command ") + proto::command_kind_name(c.kind);
  if (c.stance_index >= 0) d += " stance " + std::to_string(c.stance_index);
  if (!c.stance_label.empty()) d += " stance '" + c.stance_label + "'";
  if (!c.object.empty()) d += " " + c.object;
  if (c.steps > 0) d += " " + std::to_string(c.steps);
  return d;
}

double number(const YAML::Node& n, const std::string& where) {
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    throw SpecError(where + ": not a number");
  }
}

std::string text(const YAML::Node& n, const std::string& where) {
  try {
    return n.as<std::string>();
  } catch (const YAML::Exception&) {
    throw SpecError(where + ": not a string");
  }
}

ScriptStep parse_step(const YAML::Node& n, const std::string& where) {
  ScriptStep s;
  s.line = n.Mark().line + 1;
  if (!n.IsMap()) throw SpecError(where + ": expected a map (command, wait, expect or sleep)");
  if (n["command"]) {
    s.kind = ScriptStep::Kind::Command;
    s.command = command_from_yaml(n["command"], where + ".command");
    s.description = describe(s.command);
    if (const YAML::Node e = n["expect"]) {
      if (e.IsMap()) {
        if (e["code"]) s.expect_code = text(e["code"], where + ".expect.code");
        if (e["field"]) s.expect_field = text(e["field"], where + ".expect.field");
        if (e["message"]) s.expect_message = text(e["message"], where + ".expect.message");
      } else {
        s.expect_code = text(e, where + ".expect");
      }
    }
    if (n["timeout"]) s.timeout_s = number(n["timeout"], where + ".timeout");
    return s;
  }
  if (const YAML::Node w = n["wait"]) {
    if (!w.IsMap()) throw SpecError(where + ".wait: expected {event: ...} or {state: ...}");
    if (w["timeout"]) s.timeout_s = number(w["timeout"], where + ".wait.timeout");
    if (w["event"]) {
      s.kind = ScriptStep::Kind::WaitEvent;
      s.event = text(w["event"], where + ".wait.event");
      bool known = false;
      for (int k = corniche_msg_EVENT_STANCE_REACHED; k <= corniche_msg_EVENT_SCENE_LOADED; ++k) {
        known = known || s.event == proto::event_kind_name(static_cast<corniche_msg_EventKind>(k));
      }
      if (!known) throw SpecError(where + ".wait.event: '" + s.event + "' is not an event kind");
      if (w["stance"])
        s.event_stance = static_cast<int>(number(w["stance"], where + ".wait.stance"));
      if (w["subject"]) s.event_subject = text(w["subject"], where + ".wait.subject");
      s.description = "wait for event " + s.event +
                      (s.event_stance ? " stance " + std::to_string(*s.event_stance) : "") +
                      (s.event_subject.empty() ? "" : " " + s.event_subject);
      return s;
    }
    if (w["state"]) {
      s.kind = ScriptStep::Kind::WaitState;
      s.condition = parse_condition(text(w["state"], where + ".wait.state"), where + ".wait.state");
      s.description = "wait until " + s.condition.text;
      return s;
    }
    throw SpecError(where + ".wait: needs event or state");
  }
  if (const YAML::Node e = n["expect"]) {
    if (!e.IsMap()) throw SpecError(where + ".expect: expected {state|contact|stance: ...}");
    if (e["state"]) {
      s.kind = ScriptStep::Kind::ExpectState;
      s.condition =
          parse_condition(text(e["state"], where + ".expect.state"), where + ".expect.state");
      s.description = "expect " + s.condition.text;
      return s;
    }
    const bool contact = static_cast<bool>(e["contact"]);
    if (contact || e["stance"]) {
      const YAML::Node c = contact ? e["contact"] : e["stance"];
      const std::string w = where + (contact ? ".expect.contact" : ".expect.stance");
      s.kind = contact ? ScriptStep::Kind::ExpectContact : ScriptStep::Kind::ExpectStance;
      if (!c["robot_surface"]) throw SpecError(w + ".robot_surface: missing");
      s.surface = text(c["robot_surface"], w + ".robot_surface");
      if (contact && c["at_stance"]) {  // where the stance sequence puts that contact
        s.stance_index = c["at_stance"].IsScalar() && c["at_stance"].Scalar() == "last"
                             ? kLastStance
                             : static_cast<int>(number(c["at_stance"], w + ".at_stance"));
      } else {
        if (!c["position"] || !c["position"].IsSequence() || c["position"].size() != 3) {
          throw SpecError(w + ".position: expected [x, y, z]" +
                          (contact ? std::string(" (or at_stance: index)") : std::string()));
        }
        for (int i = 0; i < 3; ++i) s.position[i] = number(c["position"][i], w + ".position");
      }
      if (c["tolerance"]) s.tolerance = number(c["tolerance"], w + ".tolerance");
      if (!contact) {
        if (!c["index"]) throw SpecError(w + ".index: missing");
        s.stance_index = static_cast<int>(number(c["index"], w + ".index"));
      }
      char b[160];
      std::snprintf(
          b, sizeof b, "expect %s %s at (%.3f, %.3f, %.3f)",
          contact ? "measured contact" : ("stance " + std::to_string(s.stance_index)).c_str(),
          s.surface.c_str(), s.position[0], s.position[1], s.position[2]);
      s.description = b;
      if (contact && s.stance_index != -1) {
        s.description =
            "expect measured contact " + s.surface + " where stance " +
            (s.stance_index == kLastStance ? std::string("last") : std::to_string(s.stance_index)) +
            " puts it";
      }
      return s;
    }
    throw SpecError(where + ".expect: needs state, contact or stance");
  }
  if (n["sleep"]) {
    s.kind = ScriptStep::Kind::Sleep;
    s.sleep_s = number(n["sleep"], where + ".sleep");
    s.description = "sleep " + std::to_string(s.sleep_s) + " s";
    return s;
  }
  throw SpecError(where + ": a step is one of command, wait, expect, sleep");
}

std::string fmt3(const std::array<double, 3>& p) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.4f, %.4f, %.4f)", p[0], p[1], p[2]);
  return b;
}

double distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// The planned contact of `surface` in stance `index` (or `label`) of the current sequence.
std::optional<ContactView> planned_contact(Session& session, int index, const std::string& label,
                                           const std::string& surface, std::string* why) {
  auto v = session.stances(std::chrono::milliseconds(2000));
  if (!v) {
    *why = "no stance sequence received";
    return std::nullopt;
  }
  int i = index == kLastStance ? static_cast<int>(v->stances.size()) - 1 : index;
  if (index == -1) {
    for (std::size_t k = 0; k < v->stances.size(); ++k) {
      if (v->stances[k].label == label) i = static_cast<int>(k);
    }
  }
  if (i < 0 || i >= static_cast<int>(v->stances.size())) {
    *why = "stance " + (index >= 0 ? std::to_string(index) : "'" + label + "'") +
           " does not exist (" + std::to_string(v->stances.size()) + " stances)";
    return std::nullopt;
  }
  for (const ContactView& k : v->stances[i].contacts) {
    if (k.robot_surface == surface) return k;
  }
  *why = "stance " + std::to_string(i) + " has no contact " + surface;
  return std::nullopt;
}

std::chrono::milliseconds ms(double s) {
  return std::chrono::milliseconds(static_cast<long long>(std::max(0.0, s) * 1000.0));
}

}  // namespace

Condition parse_condition(const std::string& text, const std::string& where) {
  Condition c;
  c.text = text;
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  for (std::size_t i = 0; i < words.size();) {
    if (i + 2 >= words.size())
      throw SpecError(where + ": '" + text + "': expected 'field op value'");
    Condition::Term t{words[i], words[i + 1], words[i + 2]};
    bool field_ok = false, op_ok = false;
    for (const char* f : kFields) field_ok = field_ok || t.field == f;
    for (const char* o : kOps) op_ok = op_ok || t.op == o;
    if (!field_ok) throw SpecError(where + ": '" + t.field + "' is not a state field");
    if (!op_ok) throw SpecError(where + ": '" + t.op + "' is not ==, !=, <, <=, > or >=");
    if (t.value.size() >= 2 && (t.value.front() == '"' || t.value.front() == '\'')) {
      t.value = t.value.substr(1, t.value.size() - 2);
    }
    c.terms.push_back(t);
    i += 3;
    if (i < words.size()) {
      if (words[i] != "and")
        throw SpecError(where + ": '" + words[i] + "': terms are joined by 'and'");
      ++i;
      if (i >= words.size()) throw SpecError(where + ": '" + text + "' ends with 'and'");
    }
  }
  if (c.terms.empty()) throw SpecError(where + ": empty condition");
  return c;
}

bool evaluate(const Condition& c, const StateView& s, std::string* why) {
  for (const Condition::Term& t : c.terms) {
    const auto [txt, num] = field_value(s, t.field);
    bool ok = false;
    char* end = nullptr;
    const double rhs = std::strtod(t.value.c_str(), &end);
    const bool rhs_num = end != t.value.c_str() && *end == '\0';
    const double rhs_v = t.value == "true" ? 1.0 : t.value == "false" ? 0.0 : rhs;
    if (num && (rhs_num || t.value == "true" || t.value == "false")) {
      const double l = *num;
      ok = t.op == "=="   ? l == rhs_v
           : t.op == "!=" ? l != rhs_v
           : t.op == "<"  ? l < rhs_v
           : t.op == "<=" ? l <= rhs_v
           : t.op == ">"  ? l > rhs_v
                          : l >= rhs_v;
    } else {
      ok = t.op == "==" ? txt == t.value : t.op == "!=" ? txt != t.value : false;
    }
    if (!ok) {
      if (why != nullptr) *why = t.field + " is " + txt + " (wanted " + t.op + " " + t.value + ")";
      return false;
    }
  }
  return true;
}

Script load_script(const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw SpecError(file + ": " + e.what());
  }
  Script s;
  if (!root.IsMap()) throw SpecError(file + ": expected a map with steps");
  s.name = root["name"] ? root["name"].as<std::string>() : file;
  if (root["timeout"]) s.timeout_s = number(root["timeout"], file + ": timeout");
  if (!root["steps"] || !root["steps"].IsSequence())
    throw SpecError(file + ": steps: expected a list");
  for (std::size_t i = 0; i < root["steps"].size(); ++i) {
    const YAML::Node n = root["steps"][i];
    const std::string where =
        file + ":" + std::to_string(n.Mark().line + 1) + ": steps[" + std::to_string(i) + "]";
    s.steps.push_back(parse_step(n, where));
  }
  return s;
}

ScriptResult run_script(
    const Script& script, Session& session,
    const std::function<void(std::size_t, std::size_t, const std::string&)>& progress) {
  ScriptResult r;
  const auto script_deadline = Clock::now() + ms(script.timeout_s);
  std::vector<EventView> seen;  // every event since the start; waits consume them in order
  std::size_t cursor = 0;
  auto fail = [&](std::size_t i, const std::string& why) {
    r.failed_step = i;
    r.failed_line = script.steps[i].line;
    r.failure = why;
    return r;
  };
  auto bounded = [&](double timeout_s) {
    return std::min(Clock::now() + ms(timeout_s), script_deadline);
  };
  for (std::size_t i = 0; i < script.steps.size(); ++i) {
    const ScriptStep& st = script.steps[i];
    if (progress) progress(i, script.steps.size(), st.description);
    for (EventView& e : session.events()) seen.push_back(std::move(e));
    switch (st.kind) {
      case ScriptStep::Kind::Command: {
        CommandSpec spec = st.command;
        if (spec.stance_index == kLastStance) {
          auto v = session.stances(std::chrono::milliseconds(2000));
          if (!v || v->stances.empty())
            return fail(i, "stance_index last: no stance sequence received");
          spec.stance_index = static_cast<int>(v->stances.size()) - 1;
        }
        if (spec.offset) {  // relative move: from where the sequence has the contact now
          std::string why;
          auto k = planned_contact(session, spec.stance_index, spec.stance_label,
                                   spec.robot_surface, &why);
          if (!k) return fail(i, "offset: " + why);
          for (int d = 0; d < 3; ++d) spec.position[d] = k->position[d] + (*spec.offset)[d];
          if (!spec.has_orientation) spec.orientation = k->orientation;
        }
        CommandSample sample(spec);
        ReplyView rep;
        try {
          rep = session.send(sample.get(), ms(st.timeout_s));
        } catch (const SessionError& e) {
          return fail(i, e.what());
        }
        if (rep.code != st.expect_code ||
            (!st.expect_field.empty() && rep.field != st.expect_field) ||
            rep.message.find(st.expect_message) == std::string::npos) {
          return fail(
              i, "expected reply " + st.expect_code +
                     (st.expect_field.empty() ? "" : " on field " + st.expect_field) +
                     (st.expect_message.empty() ? "" : " saying '" + st.expect_message + "'") +
                     ", got " + rep.code + (rep.field.empty() ? "" : " on field " + rep.field) +
                     (rep.message.empty() ? "" : ": " + rep.message));
        }
        break;
      }
      case ScriptStep::Kind::WaitEvent: {
        const auto deadline = bounded(st.timeout_s);
        bool found = false;
        while (!found) {
          for (; cursor < seen.size() && !found; ++cursor) {
            const EventView& e = seen[cursor];
            found = e.kind == st.event && (!st.event_stance || e.stance == *st.event_stance) &&
                    (st.event_subject.empty() || e.subject == st.event_subject);
          }
          if (found) break;
          if (Clock::now() >= deadline) {
            auto s = session.state(std::chrono::milliseconds(0));
            return fail(
                i, "timed out after " + std::to_string(st.timeout_s) + " s waiting for event " +
                       st.event +
                       (s ? " (state at step " + std::to_string(s->step) + ", phase " + s->phase +
                                ", stance " + std::to_string(s->active_stance) + ")"
                          : ""));
          }
          session.next_state(std::chrono::milliseconds(50));
          for (EventView& e : session.events()) seen.push_back(std::move(e));
        }
        break;
      }
      case ScriptStep::Kind::WaitState: {
        const auto deadline = bounded(st.timeout_s);
        std::string why = "no state received";
        for (;;) {
          auto s = session.state(std::chrono::milliseconds(0));
          if (s && evaluate(st.condition, *s, &why)) break;
          if (Clock::now() >= deadline) {
            return fail(i, "timed out after " + std::to_string(st.timeout_s) + " s waiting until " +
                               st.condition.text + ": " + why);
          }
          session.next_state(std::chrono::milliseconds(50));
        }
        break;
      }
      case ScriptStep::Kind::ExpectState: {
        auto s = session.next_state(std::chrono::milliseconds(500));
        if (!s) s = session.state(std::chrono::milliseconds(1000));
        std::string why = "no state received";
        if (!s || !evaluate(st.condition, *s, &why)) return fail(i, st.condition.text + ": " + why);
        break;
      }
      case ScriptStep::Kind::ExpectContact: {
        auto s = session.next_state(std::chrono::milliseconds(500));
        if (!s) s = session.state(std::chrono::milliseconds(1000));
        if (!s) return fail(i, "no state received");
        const ContactView* c = nullptr;
        for (const ContactView& k : s->contacts) {
          if (k.robot_surface == st.surface) c = &k;
        }
        if (c == nullptr)
          return fail(i, st.surface + " is not in contact (step " + std::to_string(s->step) + ")");
        std::array<double, 3> target = st.position;
        if (st.stance_index != -1) {
          std::string why;
          auto k = planned_contact(session, st.stance_index, "", st.surface, &why);
          if (!k) return fail(i, why);
          target = k->position;
        }
        const double d = distance(c->position, target);
        if (d > st.tolerance) {
          return fail(i, st.surface + " is at " + fmt3(c->position) + ", " + std::to_string(d) +
                             " m from " + fmt3(target) + " (tolerance " +
                             std::to_string(st.tolerance) + ")");
        }
        break;
      }
      case ScriptStep::Kind::ExpectStance: {
        auto v = session.stances(std::chrono::milliseconds(2000));
        if (!v) return fail(i, "no stance sequence received");
        if (st.stance_index < 0 || st.stance_index >= static_cast<int>(v->stances.size())) {
          return fail(i, "stance " + std::to_string(st.stance_index) + " does not exist (" +
                             std::to_string(v->stances.size()) + " stances)");
        }
        const ContactView* c = nullptr;
        for (const ContactView& k : v->stances[st.stance_index].contacts) {
          if (k.robot_surface == st.surface) c = &k;
        }
        if (c == nullptr)
          return fail(i, "stance " + std::to_string(st.stance_index) + " has no " + st.surface);
        const double d = distance(c->position, st.position);
        if (d > st.tolerance) {
          return fail(i, "stance " + std::to_string(st.stance_index) + " " + st.surface +
                             " is at " + fmt3(c->position) + ", not " + fmt3(st.position));
        }
        break;
      }
      case ScriptStep::Kind::Sleep:
        std::this_thread::sleep_for(ms(st.sleep_s));
        break;
    }
    r.steps_done = i + 1;
    if (Clock::now() >= script_deadline) return fail(i, "the script's timeout passed");
  }
  r.passed = true;
  return r;
}

}  // namespace corniche::client
