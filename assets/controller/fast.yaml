# The whole-body QP at the paper's 200 Hz (HRP-2's rate, Section V-A) on the reduced QP (torques
# eliminated: same solution as eq. (18), fewer variables): about twice the realtime factor of the
# defaults. corniche-server --controller assets/controller/fast.yaml --scene flat ...
# Measured (config.hpp, 13 Dec): completes flat, flat_long, corniche and carry in corniche-server;
# the carry closed-loop gtest falls with it at 34.5 s, which is why it is not the default.
wbc_period_steps: 5
eliminate_torques: true
