"""Test-session setup: headless rendering unless the caller chose a GL backend."""

import os

# MuJoCo reads MUJOCO_GL when it is first imported, so this must run before any test module.
os.environ.setdefault("MUJOCO_GL", "egl")
# Single-threaded BLAS: the control QPs are small, and threaded reductions change the order of
# floating-point sums between runs, which made closed-loop runs differ by millimetres.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
