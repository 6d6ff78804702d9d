# A session whose journal is replayed: steps, an accepted stance edit, resets between steps.
name: recorded session for a replay
timeout: 120
steps:
  - command: {kind: step, steps: 333}
  - wait: {state: "step == 333", timeout: 30}
  - command: {kind: set_timing, stance_index: 2, duration: 1.5}
  - command: {kind: step, steps: 250}
  - wait: {state: "step == 583", timeout: 30}
  - command: {kind: reset}
  - command: {kind: step, steps: 417}
  - wait: {state: "step == 417 and paused == true", timeout: 30}
