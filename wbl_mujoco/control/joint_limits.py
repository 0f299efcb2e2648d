r"""Joint position limits as bounds on the joint accelerations of the whole-body QP.

Requiring the joint to stop inside its range within a horizon T under constant acceleration,
:math:`q + \dot q T + \tfrac12 \ddot q T^2 \in [q_{min}, q_{max}]`, gives

.. math:: \frac{2(q_{min} - q - \dot q T)}{T^2} \le \ddot q \le
          \frac{2(q_{max} - q - \dot q T)}{T^2} \quad [rad/s^2],

clipped to ±a_max so that a joint already outside its range (MuJoCo's limits are soft) is
pushed back with a bounded acceleration, and with the lower bound never above the upper one.
"""

from __future__ import annotations

import numpy as np


def joint_acceleration_bounds(
    q: np.ndarray,
    qd: np.ndarray,
    q_min: np.ndarray,
    q_max: np.ndarray,
    horizon: float,
    max_acc: float,
) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) joint-acceleration bounds [rad/s²] for positions q [rad], rates qd
    [rad/s], limits q_min, q_max [rad], horizon T [s] > 0 and clip value max_acc [rad/s²]."""
    scale = 2.0 / (horizon * horizon)
    lo = np.clip(scale * (q_min - q - qd * horizon), -max_acc, max_acc)
    hi = np.clip(scale * (q_max - q - qd * horizon), -max_acc, max_acc)
    return np.minimum(lo, hi), hi
