"""The WBL game of the paper (Section IV), as DESIGN.md section 2 fixes it.

Variables: e (environment action), q (keyframe; owned by the environment as in the paper, or
by the system), s (contact action) and p (locomotion mode). Every clause carries its paper
label. A propositional invariant G(f) is stated twice under the same label: f in the owner's
init section (so it holds at step 0) and X f in its safety section.

The vocabulary (actions, keyframes, S5's moves) comes from :mod:`wbl_mujoco.spec.vocabulary`;
nothing here re-derives it.
"""

from __future__ import annotations

from typing import Literal

from wbl_mujoco.exceptions import SpecError
from wbl_mujoco.spec.formula import (
    Formula,
    X,
    conj,
    eq,
    iff,
    implies,
    member,
    ne,
)
from wbl_mujoco.spec.gr1 import GR1Spec
from wbl_mujoco.spec.variables import Domain, Owner, Variable
from wbl_mujoco.spec.vocabulary import (
    ALLOWED_ACTIONS,
    MODE_OF_ACTION,
    NORMAL_ENV_ACTIONS,
    STOP,
    SWING,
    EnvAction,
    Mode,
    SysAction,
    keyframes,
    moves,
    nominal_keyframe,
)

KeyframeOwner = Literal["env", "sys"]

MAX_LEVELS = 64  # keeps q's domain (N^2 + 2 values) within what the solver handles quickly


def wbl_spec(levels: int = 3, keyframes_owner: KeyframeOwner = "env") -> GR1Spec:
    """Build the WBL specification for an N x N keyframe grid.

    Args:
        levels: N, the number of apex-velocity and step-length levels (N = 3 is the paper).
        keyframes_owner: ``"env"`` (the paper: q is an input, with the transience liveness
            phi_q and the trivial system goal) or ``"sys"`` (the planner chooses q within the
            moves of S5, and must visit the nominal keyframe infinitely often).
    """
    if not 1 <= levels <= MAX_LEVELS:
        raise SpecError(f"--levels must be in 1..{MAX_LEVELS}, got {levels}")
    if keyframes_owner not in ("env", "sys"):
        raise SpecError(f"keyframe owner must be 'env' or 'sys', got {keyframes_owner!r}")
    n = levels
    kfs = keyframes(n)
    normal = [k for k in kfs if k.is_normal]
    q_owner = Owner.ENV if keyframes_owner == "env" else Owner.SYS
    q_safety = "env_safety" if q_owner is Owner.ENV else "sys_safety"
    q_init = "env_init" if q_owner is Owner.ENV else "sys_init"

    spec = GR1Spec(name=f"wbl_N{n}_{keyframes_owner}")
    spec.declare(Variable("e", Owner.ENV, Domain.enum(a.value for a in EnvAction)))
    spec.declare(Variable("q", q_owner, Domain.enum(k.name for k in kfs)))
    spec.declare(Variable("s", Owner.SYS, Domain.enum(a.value for a in SysAction)))
    spec.declare(Variable("p", Owner.SYS, Domain.enum(m.value for m in Mode)))

    def invariant(init: str, safety: str, label: str, f: Formula, text: str) -> None:
        spec.add(init, label, f, text)
        spec.add(safety, label, X(f), text)

    # Initial conditions (paper Section IV-A).
    spec.add("env_init", "env_init", ~member("e", (EnvAction.SC, EnvAction.HA)),
             "e not in {sc, ha}")
    spec.add(q_init, q_init, member("q", (k.name for k in normal)), "q normal")
    spec.add("sys_init", "sys_init",
             ~member("s", (SysAction.LN_AF, SysAction.LD_AH, SysAction.LD_AF)),
             "s not in {ln_af, ld_ah, ld_af}")

    # S0: no huge rise, crack or human in two consecutive steps.
    for x in (EnvAction.HD, EnvAction.HU, EnvAction.HA, EnvAction.SC):
        spec.add("env_safety", "S0", implies(eq("e", x), X(ne("e", x))), f"G({x} -> X !{x})")

    # S1-S3: the contact actions allowed for each environment action.
    for x in EnvAction:
        allowed = sorted(ALLOWED_ACTIONS[x])
        label = "S1" if x.is_normal else ("S2" if x is EnvAction.SC else "S3")
        f = implies(eq("e", x), member("s", allowed))
        invariant("sys_init", "sys_safety", label, f, f"G({x} -> s in {{{', '.join(allowed)}}})")
    # The "<-" halves of S2 and S3: the event actions only for their events.
    invariant("sys_init", "sys_safety", "S2",
              implies(eq("s", SysAction.LN_AF), eq("e", EnvAction.SC)), "G(ln_af -> sc)")
    invariant("sys_init", "sys_safety", "S3",
              implies(member("s", (SysAction.LD_AH, SysAction.LD_AF)), eq("e", EnvAction.HA)),
              "G(s in {ld_ah, ld_af} -> ha)")

    # S4: neither event forever.
    spec.add("env_liveness", "S4", ne("e", EnvAction.HA), "GF !ha")
    spec.add("env_liveness", "S4", ne("e", EnvAction.SC), "GF !sc")

    # S5: keyframe moves given the next environment action (normal -> normal).
    for k in normal:
        for x in sorted(NORMAL_ENV_ACTIONS):
            nxt = sorted(m.name for m in moves(k, x, n))
            f = implies(conj((eq("q", k.name), X(eq("e", x)))), X(member("q", nxt)))
            spec.add(q_safety, "S5", f, f"G((q = {k} & X e = {x}) -> X q in {{{', '.join(nxt)}}})")
    # S5': after a swing or a stop the walk resumes at the nominal step length.
    resume = sorted({m.name for x in NORMAL_ENV_ACTIONS for m in moves(kfs[-1], x, n)})
    f = implies(conj((member("q", (SWING, STOP)), X(member("e", sorted(NORMAL_ENV_ACTIONS))))),
                X(member("q", resume)))
    spec.add(q_safety, "S5'", f, f"G((q in {{swing, stop}} & X e normal) -> X q in {resume})")

    # S6, S7: the event keyframes.
    invariant(q_init, q_safety, "S6", iff(eq("e", EnvAction.SC), eq("q", SWING)),
              "G(sc <-> q = swing)")
    invariant(q_init, q_safety, "S7", iff(eq("e", EnvAction.HA), eq("q", STOP)),
              "G(ha <-> q = stop)")

    # The mode of each contact action.
    for mode in Mode:
        acts = sorted(a for a, m in MODE_OF_ACTION.items() if m is mode)
        invariant("sys_init", "sys_safety", "modes", iff(member("s", acts), eq("p", mode)),
                  f"G(s in {{{', '.join(acts)}}} <-> {mode})")

    if q_owner is Owner.ENV:
        # phi_q: transience, no keyframe forever (paper Eq. (3)).
        for k in kfs:
            spec.add("env_liveness", "phi_q", ne("q", k.name), f"GF(q != {k})")
    else:
        nom = nominal_keyframe(n).name
        spec.add("sys_liveness", "goal", eq("q", nom), f"GF(q = {nom})")
    return spec
