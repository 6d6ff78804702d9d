# The reference formulation: the whole-body QP of eq. (18) with the joint torques as variables,
# solved at every 1 kHz physics step (the defaults solve the reduced QP, torques eliminated, at
# the paper's 200 Hz: same q̈, λ, τ to 1e-8 per step, about twice the realtime factor).
# corniche-server --controller assets/controller/eq18_1khz.yaml --scene carry ...
# Measured (13 Dec): flat, flat_long, corniche and carry complete with it, as with the defaults.
wbc_period_steps: 1
eliminate_torques: false
