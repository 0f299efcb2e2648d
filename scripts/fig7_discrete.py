"""Reproduce the paper's Fig. 7 at the discrete level: a scenario's environment steps fed to
the synthesized automaton (no physics).

The environment's (e_k, q_k) come from the scenario's intended steps; the automaton answers
each with (s_k, p_k); the specification monitor checks the trace. The closed loop
(`wbl run` / `wbl plot`) draws the same figure from sensed values in a log.

Usage: .venv/bin/python scripts/fig7_discrete.py [scenarios/paper_fig7.toml] [--out PNG]
"""

from __future__ import annotations

import argparse

from wbl_mujoco.monitor import SpecMonitor
from wbl_mujoco.phase_space.keyframes import KeyframeGrid
from wbl_mujoco.record.timeline import plot_timeline
from wbl_mujoco.run.trace import DiscreteStep
from wbl_mujoco.spec.wbl import wbl_spec
from wbl_mujoco.synth import Strategy, extract, solve
from wbl_mujoco.world.parse import load_scenario
from wbl_mujoco.world.steps import intended_steps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", default="scenarios/paper_fig7.toml")
    ap.add_argument("--out", default="docs/fig7_discrete.png")
    args = ap.parse_args()
    scenario = load_scenario(args.scenario)
    grid = KeyframeGrid(3)
    spec = wbl_spec(3)
    strategy = Strategy(extract(solve(spec))[0], spec)
    monitor = SpecMonitor(spec)
    trace = []
    for st in intended_steps(scenario, grid):
        out = strategy.reaction({"e": st.e.value, "q": st.q.name})
        step = DiscreteStep.from_valuation(st.k, {"e": st.e.value, "q": st.q.name, **out})
        assert not monitor.observe(st.k, step.valuation())
        trace.append(step)
    plot_timeline(trace, args.out, title=f"{scenario.name}: {len(trace)} steps through the "
                  "synthesized automaton (orange: stair crack, grey: human)")
    print(f"wrote {args.out} ({len(trace)} steps, spec monitor silent)")


if __name__ == "__main__":
    main()
