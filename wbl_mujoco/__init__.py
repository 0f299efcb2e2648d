"""wbl_mujoco: GR(1)-synthesized whole-body locomotion planning for a MuJoCo humanoid.

Implements Zhao, Topcu & Sentis, "High-Level Planner Synthesis for Whole-Body Locomotion in
Unstructured Environments": a GR(1) game between the contact planner and its environment is
synthesized into a finite automaton that drives a torque-controlled humanoid in MuJoCo.
"""

import sys as _sys

# ProxSuite picks its AVX-512 or AVX2 build when the CPU has one; their solutions depend on
# where the arrays lie in memory (one QP, identical inputs, solved in ten processes: two
# answers differing in the last bits), so a closed-loop run was not reproducible. The plain
# build is deterministic and solves the whole-body QP as fast (scripts/bench_control.py). Set
# before anything imports proxsuite (mink does, through qpsolvers); see
# control/proxqp_solver.py, which checks it.
for _simd in ("proxsuite.proxsuite_pywrap_avx512", "proxsuite.proxsuite_pywrap_avx2"):
    _sys.modules.setdefault(_simd, None)

__version__ = "0.1.0"
