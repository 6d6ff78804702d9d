# The paper's posture weight (Section V-A's table: 2; the defaults use 0.2) with the two task
# choices that make it work on Mistral (config.hpp, TaskWeights::posture, measured 13 Dec):
# - the posture task leaves the limbs of the active contacts and contact targets to their own
#   tasks: the reference is the target stance's static posture (single-support CoM over the
#   support foot) while the preview's CoM cuts across the weight shifts, and a support leg's
#   posture error can only be closed by rolling the base (flat_long fell at 3.1 s);
# - the angular momentum is regulated to zero rather than tracked from the preview (with it
#   tracked, the base pitches 0.3-0.5 rad and flat_long falls at 30.5 s).
# Mistral's flat, flat_long, corniche and carry complete with it (server --until-done, 13 Dec:
# CoM RMS 0.7 / 1.0 / 0.8 / 1.4 mm, friction violations 0 / 0 / 0.02 / 0.06 %). JVRC-1's flat
# walk does not (falls at 2.8 s), so it is not the default.
# corniche-server --controller assets/controller/paper_posture.yaml --scene flat_long ...
weights:
  posture: 2
gains:
  posture_on_contact_limbs: false
  momentum_from_plan: false
