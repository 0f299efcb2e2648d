"""Test-session setup: headless rendering unless the caller chose a GL backend."""

import os

# MuJoCo reads MUJOCO_GL when it is first imported, so this must run before any test module.
os.environ.setdefault("MUJOCO_GL", "egl")
