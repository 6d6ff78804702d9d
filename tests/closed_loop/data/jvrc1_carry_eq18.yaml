# JVRC-1's carry with eq. (18) at 1 kHz (assets/controller/eq18_1khz.yaml's two keys) and the
# carry's own settings (jvrc1_carry_controller.yaml, which says why): the server takes one
# --controller file.
wbc_period_steps: 1
eliminate_torques: false
replan:
  com_horizontal: 0.002
  com_axis: 0.05
  velocity_horizontal: 0.02
  velocity_axis: 0.25
  angular_momentum: 2.0
  reference_window: 1.0
