# The defaults before 13 Dec 2026 (evening): posture weight 0.2 (a tenth of the paper's) on
# every joint, and the momentum task tracking the preview's L and L̇. Mistral's four scenes and
# JVRC-1's flat walk complete with it too (CoM RMS flat 1.59 mm, JVRC-1 flat 2.0 mm); config.hpp.
# corniche-server --controller assets/controller/posture_0_2.yaml --scene flat ...
weights:
  posture: 0.2
gains:
  posture_on_contact_limbs: true
  momentum_from_plan: true
