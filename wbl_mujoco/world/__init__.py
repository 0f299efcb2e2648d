"""world: scenario files -> MuJoCo scene; sensing of environment actions (DESIGN.md section 5).

Modules (imported directly; this package imports nothing so that ``world.scenario`` stays
light for the planner):

- :mod:`~wbl_mujoco.world.scenario`: ``Tread``, ``Scenario`` (data types).
- :mod:`~wbl_mujoco.world.parse`: ``load_scenario(path)``, ``parse_scenario(text, source)``.
- :mod:`~wbl_mujoco.world.steps`: ``intended_steps(scenario, grid)`` -> ``IntendedStep``s.
- :mod:`~wbl_mujoco.world.admissible`: env-clause checks through the WBL spec.
- :mod:`~wbl_mujoco.world.random_scenario`: the ``[random]`` generator.
- :mod:`~wbl_mujoco.world.scene`: ``build_scene(scenario)`` -> ``Scene`` (props in
  ``staircase``, ``handrail``, ``handle``, ``human_model``; the human's script in ``human``).
- :mod:`~wbl_mujoco.world.sensing`: ``TerrainSensor(model).sense(data)`` -> ``SensedStep``.
- :mod:`~wbl_mujoco.world.render`: offscreen picture (``wbl render``).
"""
