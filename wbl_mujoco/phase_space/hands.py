"""Hand targets (world frame [m]): free hands ride with the CoM at a fixed offset; a contact
(the side rail of an MMCM step) is reached by a minimum-jerk move that ends at the
contact time, held fixed while in contact, and left by a move back to the free offset. A hand
that goes from one rail contact straight to the next hops along the rail like a swing foot
(:class:`~.swing.Swing`): up, over the highest rail top between the two points, and down."""

from __future__ import annotations

from collections.abc import Callable, Sequence

from wbl_mujoco.phase_space.plan import ContactInterval, Timeline
from wbl_mujoco.phase_space.swing import Swing

HAND_OFFSET = ((0.0, 0.25, -0.15), (0.0, -0.25, -0.15))  # free hand - CoM [m], (left, right)
HAND_CLEARANCE = 0.08
"""[m]: a hand hopping between two rail contacts passes this far above the highest rail top
between them. On stairs_huge a straight move from the rail over tread 0 to the push point of
step 2 ran into the next segment's post and end (0.15 m higher) with up to 500 N."""


def hand_timelines(events: Sequence[tuple[int, float, float, tuple[float, float, float],
                                          float]], t_end: float,
                   rail_top: Callable[[float, float], float] | None = None
                   ) -> tuple[list[Timeline], list[ContactInterval]]:
    """Timelines of (left, right) hand for contact events (hand, t_contact, t_release, point,
    reach duration), and their contact intervals. ``rail_top(x0, x1)`` [m] is the highest rail
    top over [x0, x1] (None: hops are straight moves)."""
    pieces: dict[int, list[tuple]] = {0: [], 1: []}
    contacts: list[ContactInterval] = []
    cursor = [0.0, 0.0]
    ordered = sorted(events, key=lambda e: e[1])
    for h, t_c, t_r, pt, reach in ordered:
        prev = pieces[h][-1] if pieces[h] else None
        if prev is not None and prev[0] == "fix":  # straight from the last contact
            pa = prev[3]
            if rail_top is None:
                pieces[h].append(("move", cursor[h], t_c, ("fix", pa), ("fix", pt)))
            else:
                peak = max(rail_top(pa[0], pt[0]) + HAND_CLEARANCE, pa[2], pt[2])
                pieces[h].append(("swing", cursor[h], t_c, Swing(cursor[h], t_c, pa, pt, peak)))
        else:
            t_start = max(cursor[h], t_c - reach)
            if t_start > cursor[h]:
                pieces[h].append(("free", cursor[h], t_start, HAND_OFFSET[h]))
            if t_c > t_start:
                pieces[h].append(("move", t_start, t_c, ("free", HAND_OFFSET[h]), ("fix", pt)))
        pieces[h].append(("fix", t_c, t_r, pt, True))
        contacts.append(ContactInterval(("left_hand", "right_hand")[h], t_c, t_r, pt))
        nxt = [e for e in ordered if e[0] == h and e[1] > t_c]
        # the half-length move back only when the next push's reach follows at once
        back = 0.5 * reach if nxt and nxt[0][1] - t_r <= reach + nxt[0][4] else reach
        if not nxt or nxt[0][1] - t_r > back + nxt[0][4]:
            pieces[h].append(("move", t_r, t_r + back, ("fix", pt), ("free", HAND_OFFSET[h])))
            cursor[h] = t_r + back
        else:
            cursor[h] = t_r
    for h in (0, 1):
        pieces[h].append(("free", cursor[h], max(t_end, cursor[h]) + 1.0, HAND_OFFSET[h]))
    return [Timeline(pieces[0]), Timeline(pieces[1])], contacts
