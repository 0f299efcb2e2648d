"""GR(1) synthesis on BDDs: solve, extract a Mealy strategy, diagnose, export, run."""

from wbl_mujoco.synth.automaton import Automaton, State
from wbl_mujoco.synth.diagnosis import diagnose
from wbl_mujoco.synth.gr1 import Solution, solve
from wbl_mujoco.synth.runtime import Strategy
from wbl_mujoco.synth.strategy import ExtractionStats, extract

__all__ = [
    "Automaton",
    "ExtractionStats",
    "Solution",
    "State",
    "Strategy",
    "diagnose",
    "extract",
    "solve",
]
