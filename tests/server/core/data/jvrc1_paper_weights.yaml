# JVRC-1 at the paper's task weights (posture 2, momentum x,y 1; the library defaults), which
# override the pins of JVRC-1's description (tests/control/model/data/jvrc1.yaml), with the
# bounded replan start of assets/controller/replan_bounded.yaml: from the measured start
# (the default) JVRC-1's plan height ratchets down in its single supports and it falls at 2.4 s
# (config.hpp, ReplanSettings, has the measurements).
weights:
  momentum_xy: 1.0
  posture: 2.0
gains:
  posture_on_contact_limbs: false
  momentum_from_plan: false
replan:
  com_horizontal: 0.002
  com_axis: 0.05
  velocity_horizontal: 0.02
  velocity_axis: 0.25
  angular_momentum: 2.0
