# Commands on a standing robot (stepped clock): each bad command is rejected with its own code
# and changes nothing; good ones take effect at the step they were applied. (The left foot of
# stance 4 is a future placement; that of stance 2 is the initial one, held since stance 0.)
name: commands on a standing robot
timeout: 120
steps:
  - command: {kind: set_clock, clock: stepped}
  - command: {kind: step, steps: 200}
  - wait: {state: "step == 200 and paused == true", timeout: 30}
  - command: {kind: move_contact, stance_index: 4, robot_surface: left_foot, position: [.nan, 0.1, 0.0]}
    expect: {code: invalid_value, field: pose}
  - command: {kind: set_timing, stance_index: 2, duration: .inf}
    expect: {code: invalid_value, field: duration}
  - command: {kind: move_contact, stance_index: 999, robot_surface: left_foot, position: [0.1, 0.1, 0.0]}
    expect: {code: unknown_stance, field: stance_index}
  - command: {kind: delete_stance, stance_label: no-such-stance}
    expect: {code: unknown_stance, field: stance_label}
  - command: {kind: move_contact, stance_index: 2, robot_surface: tail, position: [0.1, 0.1, 0.0]}
    expect: {code: unknown_surface, field: robot_surface}
  - command: {kind: move_contact, stance_index: 4, robot_surface: left_foot, environment_surface: lava,
              position: [0.1, 0.1, 0.0]}
    expect: {code: unknown_surface, field: environment_surface}
  - command: {kind: move_contact, stance_index: 4, robot_surface: left_foot, position: [0.1, 0.1, 0.3]}
    expect: {code: contact_off_surface, field: pose}
  - command: {kind: move_contact, stance_index: 0, robot_surface: left_foot, position: [0.0, 0.1, 0.0]}
    expect: {code: stance_locked, field: stance_index}
  - command: {kind: move_contact, stance_index: 4, robot_surface: left_foot, position: [3.0, 0.1, 0.0]}
    expect: {code: infeasible, field: pose}
  - command: {kind: pickup, object: unicorn}
    expect: {code: unknown_object, field: object}
  - command: {kind: load_scene, scene: no-such-scene}
    expect: {code: load_failed, field: scene}
  - command: {kind: step, steps: 0}
    expect: {code: invalid_argument, field: steps}
  # nothing above changed anything
  - expect: {state: "step == 200 and stance_revision == 0 and fallen == false"}
  - command: {kind: step, steps: 300}
  - wait: {state: "step == 500", timeout: 30}
  - expect: {state: "fallen == false and contacts >= 2"}
  - command: {kind: reset}
  - wait: {state: "step == 0", timeout: 10}
  - command: {kind: pause}
  - command: {kind: set_clock, clock: fast}
  - command: {kind: resume}
  - wait: {state: "step >= 1000", timeout: 60}
  - command: {kind: pause}
  - wait: {event: paused, timeout: 10}
  # the event and the state are two topics: the paused state sample may arrive after the event
  - wait: {state: "paused == true", timeout: 10}
  - expect: {state: "paused == true and fallen == false"}
