# Walking `flat`, the end of the sequence is rewritten mid-course with delete and insert: the
# last stance (right foot brought beside the left at x = 2.02) is deleted, and a new last stance
# puts the right foot 10 cm further and 3 cm wider (2.12, -0.12). The robot must finish standing
# with both feet measured on the inserted stance. Before that, an update the preview itself
# cannot plan (the reference CoM of the last stance 0.5 m to the side of its feet, which no
# geometric screen checks) is rejected with the preview's reason and changes nothing.
name: walk flat with the end rewritten by delete and insert
timeout: 900
steps:
  - command: {kind: set_clock, clock: fast}
  - wait: {state: "stances_done >= 2 and fallen == false", timeout: 300}
  - command:
      kind: update_stance
      stance_index: last
      stance:
        label: off-support CoM
        com: [2.02, 0.5, 0.75]
        contacts:
          - {robot_surface: right_foot, environment_surface: floor, position: [2.02, -0.09, 0.0]}
          - {robot_surface: left_foot, environment_surface: floor, position: [2.02, 0.09, 0.0]}
    expect: {code: infeasible, field: stance, message: "preview: "}
  - expect: {state: "stance_revision == 0 and fallen == false"}
  - command: {kind: delete_stance, stance_index: last}
  - command:
      kind: insert_stance
      stance_index: 22
      stance:
        label: new end
        contacts:
          - {robot_surface: right_foot, environment_surface: floor, position: [2.12, -0.12, 0.0]}
          - {robot_surface: left_foot, environment_surface: floor, position: [2.02, 0.09, 0.0]}
  - wait: {state: "stance_revision == 2", timeout: 10}
  - wait: {event: sequence_done, timeout: 600}
  - expect: {state: "done == true and fallen == false"}
  - expect: {stance: {index: 22, robot_surface: right_foot, position: [2.12, -0.12, 0.0]}}
  - expect: {contact: {robot_surface: right_foot, at_stance: last, tolerance: 0.03}}
  - expect: {contact: {robot_surface: left_foot, at_stance: last, tolerance: 0.03}}
