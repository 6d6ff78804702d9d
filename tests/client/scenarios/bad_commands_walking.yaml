# A sequence of bad commands while the robot walks `flat`: each is rejected with its expected
# code, the stance sequence does not change, and the robot keeps walking to the end.
name: bad commands while walking
timeout: 900
steps:
  - command: {kind: set_clock, clock: fast}
  - wait: {state: "stances_done >= 1 and fallen == false", timeout: 300}
  - command: {kind: move_contact, stance_index: last, robot_surface: left_foot, position: [.nan, 0.1, 0.0]}
    expect: {code: invalid_value, field: pose}
  - command: {kind: set_timing, stance_index: last, duration: -1.0}
    expect: {code: invalid_value, field: duration}
  - command: {kind: move_contact, stance_index: 999, robot_surface: left_foot, position: [0.1, 0.1, 0.0]}
    expect: {code: unknown_stance, field: stance_index}
  - command: {kind: move_contact, stance_index: last, robot_surface: tail, position: [0.1, 0.1, 0.0]}
    expect: {code: unknown_surface, field: robot_surface}
  - command: {kind: move_contact, stance_index: last, robot_surface: left_foot, offset: [0.0, 0.0, 0.3]}
    expect: {code: contact_off_surface, field: pose}
  - command: {kind: move_contact, stance_index: 0, robot_surface: left_foot, offset: [0.05, 0.0, 0.0]}
    expect: {code: stance_locked, field: stance_index}
  - command: {kind: move_contact, stance_index: last, robot_surface: left_foot, offset: [3.0, 0.0, 0.0]}
    expect: {code: infeasible, field: pose}
  - command: {kind: pickup, object: unicorn}
    expect: {code: unknown_object, field: object}
  - expect: {state: "stance_revision == 0 and fallen == false"}
  - wait: {event: sequence_done, timeout: 600}
  - expect: {state: "done == true and fallen == false"}
