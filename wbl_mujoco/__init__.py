"""wbl_mujoco: GR(1)-synthesized whole-body locomotion planning for a MuJoCo humanoid.

Implements Zhao, Topcu & Sentis, "High-Level Planner Synthesis for Whole-Body Locomotion in
Unstructured Environments": a GR(1) game between the contact planner and its environment is
synthesized into a finite automaton that drives a torque-controlled humanoid in MuJoCo.
"""

__version__ = "0.1.0"
