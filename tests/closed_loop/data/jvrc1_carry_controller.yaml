# Controller settings of JVRC-1's carry (jvrc1_carry.yaml), over JVRC-1's description's pins
# (tests/control/model/data/jvrc1.yaml): each preview replan starts from the previous plan
# within bounds of the measured state (assets/controller/replan_bounded.yaml's), and the CoM
# reference's speed is averaged over 1 s instead of the preview's 3 s. From the measured start
# the plan sinks with the stair's loaded knee (JVRC-1's 100 N·m carries 64 kg with the box) and
# the knee folds at 25.1 s; with the bounds alone the 3 s average runs 4-7.6 cm behind the
# stance CoMs where the carried steps onto the stair speed up, and it falls at 27.5 s.
# jvrc1_carry_test.cpp has the measurements. Neither is a default: Mistral's corniche falls
# with a 1 s window, and the bounds raise Mistral's CoM RMS 2-10x (config.hpp, ReplanSettings).
replan:
  com_horizontal: 0.002
  com_axis: 0.05
  velocity_horizontal: 0.02
  velocity_axis: 0.25
  angular_momentum: 2.0
  reference_window: 1.0
