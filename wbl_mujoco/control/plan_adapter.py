"""Turn a phase-space planner sample into a controller :class:`Phase` (duck-typed).

The planner (:mod:`wbl_mujoco.phase_space`) samples a reference with the attributes
``com_pos``, ``com_vel``, ``com_acc`` (3,), ``foot_pos``, ``foot_vel`` (2, 3) sole centres,
``hand_pos``, ``hand_vel`` (2, 3) grasp sites, and ``contacts`` = (left foot, right foot,
left hand, right hand). This module reads only those attributes (no import of the planner):

- the contact flags become the :class:`SupportSet`;
- a foot in contact gets no reference (it holds the pose it touched down with); a swinging
  foot gets its sole position and linear velocity, flat (``foot_rotation``, default level
  with the world axes);
- a hand in contact gets none (it holds where it grasped); a free hand gets its grasp-site
  position and velocity when ``track_free_hands`` is set.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from wbl_mujoco.control.references import (
    CoMReference,
    FrameReference,
    Phase,
    SupportSet,
    TaskReferences,
)
from wbl_mujoco.exceptions import WblError


def _twist(linear: npt.ArrayLike) -> np.ndarray:
    out = np.zeros(6)
    out[0:3] = np.asarray(linear, dtype=np.float64)
    return out


def phase_from_reference(
    ref: Any,
    foot_rotation: npt.ArrayLike | None = None,
    torso_rotation: npt.ArrayLike | None = None,
    track_free_hands: bool = True,
    next_ref: Any = None,
) -> Phase:
    """The controller phase for one planner sample ``ref`` (see the module docstring).

    The planner gives foot and hand velocities but no accelerations; with ``next_ref`` (a
    sample a little later, attribute ``t`` [s]) their accelerations are the finite
    difference of the velocities, a feed-forward that lets fast swings be tracked.

    Raises:
        WblError: ``ref`` lacks one of the attributes above, or no limb is in contact.
    """
    try:
        contacts = tuple(bool(c) for c in ref.contacts)
        com = CoMReference(ref.com_pos, ref.com_vel, ref.com_acc)
        foot_pos, foot_vel = np.asarray(ref.foot_pos), np.asarray(ref.foot_vel)
        hand_pos, hand_vel = np.asarray(ref.hand_pos), np.asarray(ref.hand_vel)
    except AttributeError as err:
        raise WblError(f"planner reference lacks an attribute the controller needs: {err}") from err
    if len(contacts) != 4:
        raise WblError(f"planner contacts must be 4 flags, got {len(contacts)}")
    foot_acc, hand_acc = np.zeros((2, 3)), np.zeros((2, 3))
    if next_ref is not None:
        dt = float(next_ref.t) - float(ref.t)
        if dt > 0.0:
            foot_acc = (np.asarray(next_ref.foot_vel) - foot_vel) / dt
            hand_acc = (np.asarray(next_ref.hand_vel) - hand_vel) / dt
    rot = np.eye(3) if foot_rotation is None else np.asarray(foot_rotation, dtype=np.float64)
    feet = tuple(
        None
        if contacts[i]
        else FrameReference(foot_pos[i], rot, _twist(foot_vel[i]), _twist(foot_acc[i]))
        for i in range(2)
    )
    hands = tuple(
        FrameReference(hand_pos[i], np.eye(3), _twist(hand_vel[i]), _twist(hand_acc[i]))
        if track_free_hands and not contacts[2 + i]
        else None
        for i in range(2)
    )
    refs = TaskReferences(
        com=com,
        feet=(feet[0], feet[1]),
        hands=(hands[0], hands[1]),
        torso_rotation=None if torso_rotation is None else np.asarray(torso_rotation),
    )
    return Phase(refs, SupportSet(*contacts))
