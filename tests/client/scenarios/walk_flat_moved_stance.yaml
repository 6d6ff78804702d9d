# Walking `flat` with a stance moved mid-course: once two stances are done, the left foot of the
# final stance is moved 5 cm forward and 3 cm outward; the robot must finish the sequence
# standing, with its left foot measured on the edited stance.
name: walk flat with a stance moved mid-course
timeout: 900
steps:
  - command: {kind: set_clock, clock: fast}
  - wait: {state: "stances_done >= 2 and fallen == false", timeout: 300}
  - command: {kind: move_contact, stance_index: last, robot_surface: left_foot, offset: [0.05, 0.03, 0.0]}
  - wait: {event: sequence_done, timeout: 600}
  - expect: {state: "done == true and fallen == false"}
  - expect: {contact: {robot_surface: left_foot, at_stance: last, tolerance: 0.03}}
  - expect: {contact: {robot_surface: right_foot, at_stance: last, tolerance: 0.03}}
