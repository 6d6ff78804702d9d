# Walking `flat` with a stance moved mid-course: once two stances are done, the left foot of the
# final stance is moved 5 cm forward and 3 cm outward; the robot must finish the sequence
# standing, with its left foot measured on the edited stance. The feet are checked at 11.5 s of
# sim time, ~0.8 s after the end of the sequence: with the paper's posture weight as the default
# (0d18232, the posture off the contact limbs) the right sole leaves the floor for ~0.1 s just
# after the last step (measured 13 Dec: out of contact at 10.70-10.78 s of sim time, in contact
# again from 10.8 s; not with the unedited walk, nor with assets/controller/posture_0_2.yaml).
name: walk flat with a stance moved mid-course
timeout: 900
steps:
  - command: {kind: set_clock, clock: fast}
  - wait: {state: "stances_done >= 2 and fallen == false", timeout: 300}
  - command: {kind: move_contact, stance_index: last, robot_surface: left_foot, offset: [0.05, 0.03, 0.0]}
  - wait: {event: sequence_done, timeout: 600}
  - wait: {state: "sim_time >= 11.5", timeout: 60}
  - expect: {state: "done == true and fallen == false"}
  - expect: {contact: {robot_surface: left_foot, at_stance: last, tolerance: 0.03}}
  - expect: {contact: {robot_surface: right_foot, at_stance: last, tolerance: 0.03}}
