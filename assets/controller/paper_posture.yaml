# The paper's posture weight (Section V-A's table: 2) with the two task choices that make it
# work, written out: since 13 Dec 2026 these are also the built-in defaults (config.hpp,
# TaskWeights::posture), so this file pins them against later default changes.
# - the posture task leaves the limbs of the active contacts and contact targets to their own
#   tasks: the reference is the target stance's static posture (single-support CoM over the
#   support foot) while the preview's CoM cuts across the weight shifts, and a support leg's
#   posture error can only be closed by rolling the base (flat_long fell at 3.1 s);
# - the angular momentum is regulated to zero rather than tracked from the preview (with it
#   tracked, the base pitches 0.3-0.5 rad and flat_long falls at 30.5 s).
# Mistral's flat, flat_long, corniche and carry complete with it (server --until-done, 13 Dec
# 18:10: CoM RMS 0.73 / 1.02 / 0.79 / 1.40 mm, friction violations 0 / 0 / 0.02 / 0.06 %).
# JVRC-1 also needs its description's momentum_xy 0.3 (config.hpp, TaskWeights::momentum_xy).
# corniche-server --controller assets/controller/paper_posture.yaml --scene flat_long ...
weights:
  posture: 2
gains:
  posture_on_contact_limbs: false
  momentum_from_plan: false
