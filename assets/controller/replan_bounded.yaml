# Replans from the previous plan's state, kept within these offsets of the measured state
# (config.hpp, ReplanSettings; controller.cpp, Controller's replan). The default (all 0) replans
# from the measured state, which turns every persistent tracking lag into the next plan (the
# "ratchet": JVRC-1's flat walk at the paper's weights has its plan height go 0.864 -> 0.55 m
# in 2.3 s and falls). With this file JVRC-1's flat walk completes at the paper's weights; on
# Mistral every scene completes but the CoM RMS against the plan is 5-19 mm (the lag the
# measured start hid), and JVRC-1's corniche falls at 35 s (74 s from the measured start).
# Figures and the alternatives tried: config.hpp.
# corniche-server --controller assets/controller/replan_bounded.yaml --scene flat ...
replan:
  com_horizontal: 0.002
  com_axis: 0.05
  velocity_horizontal: 0.02
  velocity_axis: 0.25
  angular_momentum: 2.0
