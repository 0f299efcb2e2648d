"""The simulation-relation monitor on synthetic step measurements."""

from __future__ import annotations

from wbl_mujoco.monitor import RelationMonitor, StepMeasurement, contact_set_matches
from wbl_mujoco.monitor.contacts import ContactState
from wbl_mujoco.phase_space.keyframes import KeyframeGrid
from wbl_mujoco.run.trace import DiscreteStep
from wbl_mujoco.spec.vocabulary import EnvAction, Keyframe, Mode, SysAction

STEP = DiscreteStep(4, EnvAction.MU, Keyframe(1, 1), SysAction.LH_AN, Mode.PIPM)


def _m(**kw) -> StepMeasurement:
    base = dict(k=4, t_start=3.0, t_end=3.8, e_sensed=EnvAction.MU, apex_velocity=0.62,
                step_length=0.58, modes=frozenset({Mode.PIPM}))
    base.update(kw)
    return StepMeasurement(**base)


def test_nominal_step_is_silent() -> None:
    assert RelationMonitor(KeyframeGrid(3)).observe(STEP, _m()) == []


def test_each_clause_can_fail() -> None:
    mon = RelationMonitor(KeyframeGrid(3))
    cases = {
        "keyframe": _m(apex_velocity=0.75),
        "sensing": _m(e_sensed=EnvAction.HU),
        "contact_set": _m(contact_mismatch=0.2, contact_seen=frozenset({"left_foot"})),
        "mode": _m(modes=frozenset({Mode.PIPM, Mode.SLM})),
        "zeno": _m(t_end=3.05),
    }
    for clause, m in cases.items():
        v = mon.observe(STEP, m)
        assert [x.clause for x in v] == [clause], clause
        assert v[0].step == 4 and v[0].monitor == "relation"
    assert mon.observe(STEP, _m(apex_velocity=None))[0].clause == "keyframe"


def test_contact_sets_of_the_actions() -> None:
    one_foot = ContactState(frozenset({("left_foot", "tread")}))
    foot_hand = ContactState(frozenset({("left_foot", "tread"), ("right_hand", "rail")}))
    two_feet = ContactState(frozenset({("left_foot", "tread"), ("right_foot", "tread")}))
    nothing = ContactState(frozenset())
    assert contact_set_matches(SysAction.LH_AN, one_foot, grasping=False)
    assert not contact_set_matches(SysAction.LH_AN, foot_hand, grasping=False)
    assert contact_set_matches(SysAction.LH_AH, foot_hand, grasping=False)
    assert contact_set_matches(SysAction.LN_AF, nothing, grasping=True)
    assert not contact_set_matches(SysAction.LN_AF, nothing, grasping=False)
    assert contact_set_matches(SysAction.LD_AF, two_feet, grasping=False)
