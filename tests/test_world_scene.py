"""Scene composition: every scenario compiles around the untouched robot, with named props."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from wbl_mujoco.robot.model import humanoid_xml
from wbl_mujoco.world.handle import HANDLE_HEIGHT
from wbl_mujoco.world.handrail import RAIL_HEIGHT, RAIL_RADIUS, RAIL_Y
from wbl_mujoco.world.human_model import HUMAN_CONAFFINITY, cmu_xml_path
from wbl_mujoco.world.parse import load_scenario, parse_scenario
from wbl_mujoco.world.scene import HOME_KEY, ROBOT_PREFIX, build_scene
from wbl_mujoco.world.staircase import base_height

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted((ROOT / "scenarios").glob("*.toml"))


@pytest.fixture(scope="module")
def fig6():
    return build_scene(load_scenario(ROOT / "scenarios/paper_fig6.toml"))


def _names(model: mujoco.MjModel, obj: mujoco.mjtObj, n: int) -> set[str]:
    return {mujoco.mj_id2name(model, obj, i) for i in range(n)}


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_every_shipped_scenario_compiles(path: Path) -> None:
    sc = load_scenario(path)
    scene = build_scene(sc)
    m = scene.model
    geoms = _names(m, mujoco.mjtObj.mjOBJ_GEOM, m.ngeom)
    for t in sc.treads:
        assert (f"gap_floor_{t.index}" if t.crack else f"tread_{t.index}") in geoms
    assert m.nmocap == sum(t.human_s is not None for t in sc.treads)
    assert len(scene.handles) == sum(t.crack for t in sc.treads)


def test_physics_options(fig6) -> None:
    o = fig6.model.opt
    assert o.timestep == 0.001
    assert o.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert o.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert o.impratio == pytest.approx(10.0)
    assert np.allclose(o.gravity, [0, 0, -9.81])


def test_robot_is_attached_unchanged(fig6) -> None:
    alone = mujoco.MjModel.from_xml_path(str(humanoid_xml()))
    m = fig6.model
    pelvis = m.body(ROBOT_PREFIX + "pelvis").id
    assert m.body_subtreemass[pelvis] == pytest.approx(alone.body_subtreemass[1])
    assert m.nq == alone.nq and m.nv == alone.nv and m.nu == alone.nu  # humans add no dofs
    for j in range(alone.njnt):
        name = ROBOT_PREFIX + alone.joint(j).name
        np.testing.assert_allclose(m.joint(name).range, alone.joint(j).range)
    for a in range(alone.nu):
        np.testing.assert_allclose(m.actuator(ROBOT_PREFIX + alone.actuator(a).name).ctrlrange,
                                   alone.actuator(a).ctrlrange)
    np.testing.assert_allclose(m.key(HOME_KEY).qpos, alone.key("home").qpos)


def test_home_stands_on_tread_0_only(fig6) -> None:
    m = fig6.model
    d = mujoco.MjData(m)
    fig6.reset(d)
    touched = {m.geom(c.geom2).name if m.geom(c.geom1).name.startswith(ROBOT_PREFIX)
               else m.geom(c.geom1).name for c in d.contact[: d.ncon]}
    assert touched == {"tread_0"}
    for s in ("left_sole", "right_sole"):
        assert abs(d.site(ROBOT_PREFIX + s).xpos[2]) < 1e-6


def test_crack_is_a_hole_with_a_handle_above(fig6) -> None:
    sc = fig6.scenario
    m = fig6.model
    d = mujoco.MjData(m)
    fig6.reset(d)
    for h in fig6.handles:
        t, before = sc.treads[h.tread], sc.treads[h.tread - 1]
        low = min(before.height, sc.treads[h.tread + 1].height)  # crack 2 lands 0.05 m lower
        site = d.site(h.body).xpos
        np.testing.assert_allclose(site, [t.x_center, 0.0, low + HANDLE_HEIGHT])
        # a vertical ray at the gap centre from tread level passes the hole down to the pit
        gid = np.zeros(1, np.int32)
        dist = mujoco.mj_ray(m, d, np.array([t.x_center, 0.3, before.height + 0.5]),
                             np.array([0, 0, -1.0]), None, 1, -1, gid)
        assert m.geom(int(gid[0])).name.startswith(("gap_floor_", "debris_"))
        assert before.height + 0.5 - dist < base_height(sc) + 0.2
        for side in ("left", "right"):
            eq = m.equality(f"grasp_{h.tread}_{side}")
            assert not m.eq_active0[eq.id]
            assert m.eq_objtype[eq.id] == mujoco.mjtObj.mjOBJ_SITE
            assert m.site(int(m.eq_obj1id[eq.id])).name == f"{ROBOT_PREFIX}{side}_grasp"
            assert m.site(int(m.eq_obj2id[eq.id])).name == h.body


def test_handrails_follow_the_stair(fig6) -> None:
    m = fig6.model
    d = mujoco.MjData(m)
    fig6.reset(d)
    for t in fig6.scenario.treads:
        if t.crack:
            assert f"rail_right_{t.index}" not in _names(m, mujoco.mjtObj.mjOBJ_GEOM, m.ngeom)
            continue
        rail = d.geom(f"rail_right_{t.index}")
        np.testing.assert_allclose(rail.xpos, [t.x_center, -RAIL_Y,
                                                 t.height + RAIL_HEIGHT - RAIL_RADIUS],
                                   atol=1e-9)


def test_human_is_kinematic_and_touches_only_the_robot(fig6) -> None:
    m = fig6.model
    (h,) = fig6.humans
    body = m.body(h.body)
    assert body.mocapid[0] >= 0 and m.body_jntnum[body.id] == 0
    human_geoms = [g for g in range(m.ngeom) if m.body_rootid[m.geom_bodyid[g]] == body.id]
    assert len(human_geoms) > 30  # the CMU body, not a stand-in
    assert all(m.geom(g).name.startswith(f"{h.body}/") for g in human_geoms)
    robot_root = m.body(ROBOT_PREFIX + "pelvis").id
    for g in human_geoms:
        assert m.geom_contype[g] == 0 and m.geom_conaffinity[g] == HUMAN_CONAFFINITY
    for g in range(m.ngeom):
        if m.body_rootid[m.geom_bodyid[g]] == robot_root and m.geom_contype[g]:
            assert m.geom_contype[g] & HUMAN_CONAFFINITY  # every colliding robot geom can
    d = mujoco.MjData(m)
    fig6.reset(d)
    np.testing.assert_allclose(d.mocap_pos[fig6.mocap_id(h)], h.park_pos)
    assert h.park_pos[1] > 0.6  # waiting out of the corridor


def test_human_comes_from_the_installed_dm_control() -> None:
    import dm_control

    path = cmu_xml_path()
    assert path.is_file()
    assert Path(dm_control.__file__).parent in path.parents
    for folder in ("models", "wbl_mujoco", "scenarios"):  # not copied into the project
        assert not list((ROOT / folder).rglob("humanoid_CMU*.xml"))


def test_human_stands_on_its_tread_at_its_height(fig6) -> None:
    m = fig6.model
    (h,) = fig6.humans
    d = mujoco.MjData(m)
    fig6.reset(d)
    d.mocap_pos[fig6.mocap_id(h)] = h.stand_pos
    mujoco.mj_forward(m, d)
    root = m.body(h.body).id
    geoms = [g for g in range(m.ngeom) if m.body_rootid[m.geom_bodyid[g]] == root]
    lo = min(d.geom_xpos[g][2] - m.geom_rbound[g] for g in geoms)
    hi = max(d.geom_xpos[g][2] + m.geom_rbound[g] for g in geoms)
    assert lo == pytest.approx(h.stand_pos[2], abs=0.03)
    assert 1.6 < hi - lo < 1.95


def test_scene_does_not_depend_on_robot_file_edits(tmp_path) -> None:
    before = humanoid_xml().read_bytes()
    build_scene(parse_scenario("[[tread]]\n[[tread]]\ncrack = false\n", "s.toml"))
    assert humanoid_xml().read_bytes() == before


def test_robot_and_human_make_contact(fig6) -> None:
    m = fig6.model
    (h,) = fig6.humans
    d = mujoco.MjData(m)
    fig6.reset(d)
    d.mocap_pos[fig6.mocap_id(h)] = h.stand_pos
    d.qpos[0], d.qpos[2] = h.stand_pos[0] - 0.1, d.qpos[2] + h.stand_pos[2] + 0.01
    mujoco.mj_forward(m, d)
    root = m.body(h.body).id
    pairs = [(m.body_rootid[m.geom_bodyid[c.geom1]], m.body_rootid[m.geom_bodyid[c.geom2]])
             for c in d.contact[: d.ncon]]
    robot = m.body(ROBOT_PREFIX + "pelvis").id
    assert any(set(p) == {root, robot} for p in pairs)
    assert not any(root in p and 0 in p for p in pairs)  # never with the stairs


def test_xml_round_trip(fig6) -> None:
    """The composed spec written as MJCF recompiles to the same world (keyframe included)."""
    m = fig6.model
    m2 = mujoco.MjModel.from_xml_string(fig6.spec.to_xml())
    assert (m2.nbody, m2.ngeom, m2.nsite, m2.neq, m2.nmocap, m2.nq, m2.nu) == (
        m.nbody, m.ngeom, m.nsite, m.neq, m.nmocap, m.nq, m.nu)
    np.testing.assert_allclose(m2.body_mass, m.body_mass, rtol=1e-5)  # MJCF prints ~7 digits
    np.testing.assert_allclose(m2.geom_pos, m.geom_pos, atol=1e-4)  # 6 digits
    np.testing.assert_allclose(m2.geom_size, m.geom_size, atol=1e-4)
    np.testing.assert_allclose(m2.key_mpos, m.key_mpos, atol=1e-5)
    np.testing.assert_allclose(m2.key_qpos, m.key_qpos, atol=1e-5)
