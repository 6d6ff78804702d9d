// corniche: the thin command-line client of a Corniche server over DDS.
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <thread>

#include "client/command_spec.hpp"
#include "client/script.hpp"
#include "client/session.hpp"

namespace {

using namespace corniche::client;
using nlohmann::json;
using std::chrono::milliseconds;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) {
  g_stop = true;
}

struct Globals {
  std::string server = "corniche";
  int domain = 0;
  bool json = false;
  double timeout = 5.0;
};

milliseconds ms(double s) {
  return milliseconds(static_cast<long long>(s * 1000.0));
}

json to_json(const std::array<double, 3>& a) {
  return json{a[0], a[1], a[2]};
}

json to_json(const StateView& s) {
  json contacts = json::array();
  for (const ContactView& c : s.contacts) {
    contacts.push_back({{"robot_surface", c.robot_surface},
                        {"environment_surface", c.environment_surface},
                        {"position", to_json(c.position)},
                        {"force", to_json(c.force)}});
  }
  return json{{"step", s.step},
              {"sim_time", s.sim_time},
              {"phase", s.phase},
              {"active_stance", s.active_stance},
              {"stances_done", s.stances_done},
              {"stance_count", s.stance_count},
              {"stance_revision", s.stance_revision},
              {"held_object", s.held_object},
              {"paused", s.paused},
              {"fallen", s.fallen},
              {"done", s.done},
              {"clock", s.clock},
              {"realtime_factor", s.realtime_factor},
              {"base", to_json(s.base)},
              {"com", to_json(s.com)},
              {"joints", s.joints},
              {"contacts", contacts}};
}

json to_json(const StancesView& v) {
  json stances = json::array();
  for (const StanceItem& s : v.stances) {
    json contacts = json::array();
    for (const ContactView& c : s.contacts) {
      contacts.push_back(
          {{"robot_surface", c.robot_surface},
           {"environment_surface", c.environment_surface},
           {"position", to_json(c.position)},
           {"orientation",
            {c.orientation[0], c.orientation[1], c.orientation[2], c.orientation[3]}},
           {"friction", c.friction}});
    }
    stances.push_back({{"label", s.label},
                       {"status", s.status},
                       {"duration", s.duration},
                       {"contacts", contacts}});
  }
  return json{{"revision", v.revision},
              {"scene", v.scene},
              {"active", v.active},
              {"done", v.done},
              {"stances", stances}};
}

json to_json(const ReplyView& r) {
  return json{{"id", r.id},     {"code", r.code},   {"accepted", r.accepted()},
              {"step", r.step}, {"field", r.field}, {"message", r.message}};
}

void print_state(const StateView& s) {
  std::printf("step %llu  t %.3f s  clock %s%s  rtf %.2f\n",
              static_cast<unsigned long long>(s.step), s.sim_time, s.clock.c_str(),
              s.paused ? " (paused)" : "", s.realtime_factor);
  std::printf("phase %s  stance %d  done %u/%u%s%s\n", s.phase.c_str(), s.active_stance,
              s.stances_done, s.stance_count, s.done ? "  SEQUENCE DONE" : "",
              s.fallen ? "  FALLEN" : "");
  std::printf("base (%.3f, %.3f, %.3f)  com (%.3f, %.3f, %.3f)  joints %zu\n", s.base[0], s.base[1],
              s.base[2], s.com[0], s.com[1], s.com[2], s.joints);
  if (!s.held_object.empty()) std::printf("holding %s\n", s.held_object.c_str());
  for (const ContactView& c : s.contacts) {
    std::printf("  contact %-12s on %-12s at (%.3f, %.3f, %.3f)  fz %.1f N\n",
                c.robot_surface.c_str(), c.environment_surface.c_str(), c.position[0],
                c.position[1], c.position[2], c.force[2]);
  }
}

void print_stances(const StancesView& v) {
  std::printf("scene %s  revision %u  active %d  done %u\n", v.scene.c_str(), v.revision, v.active,
              v.done);
  for (std::size_t i = 0; i < v.stances.size(); ++i) {
    const StanceItem& s = v.stances[i];
    std::printf("%3zu %-6s %-14s", i, s.status.c_str(), s.label.c_str());
    if (s.duration > 0) std::printf(" duration %.2f s", s.duration);
    std::printf("\n");
    for (const ContactView& c : s.contacts) {
      std::printf("      %-12s on %-12s (%.3f, %.3f, %.3f)\n", c.robot_surface.c_str(),
                  c.environment_surface.c_str(), c.position[0], c.position[1], c.position[2]);
    }
  }
}

// Sends one command and prints its reply; exit status 0 if accepted, 3 if rejected.
int command(Session& s, const Globals& g, CommandSpec spec) {
  CommandSample sample(std::move(spec));
  const ReplyView r = s.send(sample.get(), ms(g.timeout));
  if (g.json) {
    std::cout << to_json(r).dump() << "\n";
  } else if (r.accepted()) {
    std::printf("accepted at step %llu%s%s\n", static_cast<unsigned long long>(r.step),
                r.message.empty() ? "" : ": ", r.message.c_str());
  } else {
    std::fprintf(stderr, "rejected: %s%s%s: %s\n", r.code.c_str(),
                 r.field.empty() ? "" : " (field ", r.field.empty() ? "" : (r.field + ")").c_str(),
                 r.message.c_str());
  }
  return r.accepted() ? 0 : 3;
}

std::array<double, 3> parse3(const std::string& text, const std::string& flag) {
  std::array<double, 3> a{};
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf", &a[0], &a[1], &a[2]) != 3) {
    throw CLI::ValidationError(flag, "expected x,y,z");
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"corniche: command-line client of a Corniche simulation server (DDS)"};
  app.require_subcommand(1);
  Globals g;
  app.add_option("--server", g.server, "instance name of the server")->capture_default_str();
  app.add_option("--domain", g.domain, "DDS domain id")->capture_default_str();
  app.add_flag("--json", g.json, "machine-readable output");
  app.add_option("--timeout", g.timeout, "seconds to wait for the server and for replies")
      ->capture_default_str();

  auto* status = app.add_subcommand("status", "print the server's current state");
  auto* watch = app.add_subcommand("watch", "a live one-screen summary (Ctrl-C stops)");
  double watch_hz = 5.0;
  int watch_count = 0;
  watch->add_option("--rate", watch_hz, "refreshes per second")->capture_default_str();
  watch->add_option("--count", watch_count, "stop after this many refreshes (0: never)");
  auto* stances = app.add_subcommand("stances", "list the stance sequence");

  auto* edit = app.add_subcommand("edit", "edit the stance sequence (flags or --file)");
  int e_index = -1;
  std::string e_label, e_contact, e_position, e_surface, e_file;
  double e_yaw = 0.0, e_duration = -1.0;
  edit->add_option("--stance", e_index, "index of the stance");
  edit->add_option("--label", e_label, "label of the stance (instead of --stance)");
  edit->add_option("--contact", e_contact, "robot surface of the contact to move (e.g. left_sole)");
  edit->add_option("--position", e_position, "new contact position x,y,z (m)");
  edit->add_option("--yaw", e_yaw, "new contact yaw (degrees)");
  edit->add_option("--surface", e_surface, "new environment surface of the contact");
  edit->add_option("--duration", e_duration,
                   "set the duration of the transition into the stance (s)");
  bool e_delete = false;
  edit->add_flag("--delete", e_delete, "delete the stance");
  edit->add_option(
      "--file", e_file,
      "YAML file: a list of commands (insert_stance, update_stance, move_contact, ...)");

  auto* pickup = app.add_subcommand("pickup", "pick up an object by name");
  std::string object;
  pickup->add_option("OBJECT", object, "object name")->required();
  auto* release = app.add_subcommand("release", "release the held object");
  release->add_option("OBJECT", object, "object name (default: the held one)");
  auto* pause = app.add_subcommand("pause", "pause the simulation");
  auto* resume = app.add_subcommand("resume", "resume the simulation");
  auto* step = app.add_subcommand("step", "advance N physics steps, then pause");
  std::uint32_t steps = 1;
  bool step_wait = false;
  step->add_option("N", steps, "number of steps")->required()->check(CLI::PositiveNumber);
  step->add_flag("--wait", step_wait, "wait until the steps are done");
  auto* reset = app.add_subcommand("reset", "back to the scene's initial state");
  auto* load = app.add_subcommand("load", "load another scene");
  std::string scene;
  load->add_option("SCENE", scene, "scene name (assets/scenes) or file on the server")->required();
  auto* clock = app.add_subcommand("clock", "set the clock mode");
  std::string mode;
  clock->add_option("MODE", mode, "realtime | fast | stepped")
      ->required()
      ->check(CLI::IsMember({"realtime", "fast", "stepped"}));
  auto* run =
      app.add_subcommand("run", "run a scripted scenario (exit 0 if every expectation held)");
  std::string script_file;
  run->add_option("SCRIPT", script_file, "scenario YAML")->required()->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    Script script;
    if (*run) script = load_script(script_file);  // parse errors before touching DDS
    std::vector<CommandSpec> edits;
    if (*edit) {
      if (!e_file.empty()) {
        YAML::Node root;
        try {
          root = YAML::LoadFile(e_file);
        } catch (const YAML::Exception& ex) {
          throw SpecError(e_file + ": " + ex.what());
        }
        if (!root.IsSequence()) throw SpecError(e_file + ": expected a list of commands");
        for (std::size_t i = 0; i < root.size(); ++i) {
          edits.push_back(command_from_yaml(root[i], e_file + ": [" + std::to_string(i) + "]"));
        }
      } else {
        CommandSpec c;
        c.stance_index = e_index;
        c.stance_label = e_label;
        if (e_index < 0 && e_label.empty())
          throw CLI::ValidationError("--stance", "--stance or --label is required");
        if (e_delete) {
          c.kind = corniche_msg_CMD_DELETE_STANCE;
        } else if (!e_contact.empty()) {
          if (e_position.empty())
            throw CLI::ValidationError("--position", "required with --contact");
          c.kind = corniche_msg_CMD_MOVE_CONTACT;
          c.robot_surface = e_contact;
          c.environment_surface = e_surface;
          c.position = parse3(e_position, "--position");
          const double h = 0.5 * e_yaw * M_PI / 180.0;
          c.orientation = {0.0, 0.0, std::sin(h), std::cos(h)};
        } else if (e_duration > 0 || edit->count("--duration")) {
          c.kind = corniche_msg_CMD_SET_TIMING;
          c.duration = e_duration;
        } else {
          throw CLI::ValidationError("edit",
                                     "give --contact/--position, --duration, --delete or --file");
        }
        edits.push_back(c);
      }
    }

    Session session(g.domain, g.server);
    session.connect(ms(g.timeout));

    if (*status) {
      auto s = session.state(ms(g.timeout));
      if (!s) throw SessionError("no state from server '" + g.server + "'");
      if (g.json) {
        std::cout << to_json(*s).dump() << "\n";
      } else {
        print_state(*s);
      }
      return 0;
    }
    if (*watch) {
      const bool tty = isatty(1) != 0 && !g.json;
      for (int n = 0; !g_stop && (watch_count == 0 || n < watch_count); ++n) {
        auto s = session.state(ms(g.timeout));
        if (!s) throw SessionError("no state from server '" + g.server + "'");
        if (g.json) {
          std::cout << to_json(*s).dump() << "\n" << std::flush;
        } else {
          if (tty) std::printf("\033[H\033[2J");
          std::printf("corniche %s (domain %d)\n", g.server.c_str(), g.domain);
          print_state(*s);
          for (const EventView& e : session.events()) {
            std::printf("  event %s %s %s\n", e.kind.c_str(), e.subject.c_str(), e.message.c_str());
          }
          std::fflush(stdout);
        }
        std::this_thread::sleep_for(ms(1.0 / std::max(watch_hz, 0.1)));
      }
      return 0;
    }
    if (*stances) {
      auto v = session.stances(ms(g.timeout));
      if (!v) throw SessionError("no stance sequence from server '" + g.server + "'");
      if (g.json) {
        std::cout << to_json(*v).dump() << "\n";
      } else {
        print_stances(*v);
      }
      return 0;
    }
    if (*edit) {
      for (CommandSpec& c : edits) {
        if (const int rc = command(session, g, std::move(c)); rc != 0) return rc;
      }
      return 0;
    }
    CommandSpec c;
    if (*pickup || *release) {
      c.kind = *pickup ? corniche_msg_CMD_PICKUP : corniche_msg_CMD_RELEASE;
      c.object = object;
    } else if (*pause) {
      c.kind = corniche_msg_CMD_PAUSE;
    } else if (*resume) {
      c.kind = corniche_msg_CMD_RESUME;
    } else if (*reset) {
      c.kind = corniche_msg_CMD_RESET;
    } else if (*load) {
      c.kind = corniche_msg_CMD_LOAD_SCENE;
      c.scene = scene;
    } else if (*clock) {
      c.kind = corniche_msg_CMD_SET_CLOCK;
      c.clock = *clock_mode(mode);
    } else if (*step) {
      c.kind = corniche_msg_CMD_STEP;
      c.steps = steps;
      CommandSample sample(c);
      const ReplyView r = session.send(sample.get(), ms(g.timeout));
      if (!r.accepted()) return command(session, g, c);  // prints the rejection
      std::uint64_t until = r.step + steps;
      if (step_wait) {
        for (auto s = session.state(ms(g.timeout)); !s || s->step < until;) {
          s = session.next_state(ms(g.timeout));
          if (!s) throw SessionError("no state while stepping");
        }
      }
      if (g.json) {
        std::cout << to_json(r).dump() << "\n";
      } else {
        std::printf("accepted at step %llu\n", static_cast<unsigned long long>(r.step));
      }
      return 0;
    } else if (*run) {
      const bool tty = isatty(1) != 0 && !g.json;
      auto progress = [&](std::size_t i, std::size_t n, const std::string& what) {
        if (!tty) return;
        const int width = 30;
        const int filled = n == 0 ? width : static_cast<int>(width * i / n);
        std::printf("\r\033[K[%s%s] %zu/%zu %s", std::string(filled, '#').c_str(),
                    std::string(width - filled, '.').c_str(), i, n, what.substr(0, 60).c_str());
        std::fflush(stdout);
      };
      const ScriptResult r = run_script(script, session, progress);
      if (tty) std::printf("\r\033[K");
      if (g.json) {
        json j{{"script", script.name},
               {"passed", r.passed},
               {"steps", script.steps.size()},
               {"steps_done", r.steps_done}};
        if (r.failed_step) {
          j["failure"] = {{"step", *r.failed_step},
                          {"line", r.failed_line},
                          {"what", script.steps[*r.failed_step].description},
                          {"detail", r.failure}};
        }
        std::cout << j.dump() << "\n";
      } else if (r.passed) {
        std::printf("PASS %s: %zu steps\n", script.name.c_str(), script.steps.size());
      } else {
        std::printf("FAIL %s: step %zu (%s:%d) %s\n  %s\n", script.name.c_str(), *r.failed_step,
                    script_file.c_str(), r.failed_line,
                    script.steps[*r.failed_step].description.c_str(), r.failure.c_str());
      }
      return r.passed ? 0 : 1;
    }
    return command(session, g, c);
  } catch (const SpecError& e) {
    std::fprintf(stderr, "corniche: %s\n", e.what());
    return 2;
  } catch (const CLI::ValidationError& e) {
    std::fprintf(stderr, "corniche: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "corniche: %s\n", e.what());
    return 4;
  }
}
