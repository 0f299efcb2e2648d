"""The discrete execution gamma = (q_k, p_k, e_k, s_k) of a run (paper Definition 3)."""

from __future__ import annotations

from dataclasses import dataclass

from wbl_mujoco.spec.vocabulary import EnvAction, Keyframe, Mode, SysAction


@dataclass(frozen=True)
class DiscreteStep:
    """Step k of the game: the environment's (e_k, q_k) and the automaton's (s_k, p_k)."""

    k: int
    e: EnvAction
    q: Keyframe
    s: SysAction
    p: Mode

    def valuation(self) -> dict[str, str]:
        """The spec's variables as the automaton and the monitors name them."""
        return {"e": self.e.value, "q": self.q.name, "s": self.s.value, "p": self.p.value}

    @staticmethod
    def from_valuation(k: int, val: dict[str, str]) -> DiscreteStep:
        return DiscreteStep(k, EnvAction(val["e"]), Keyframe.parse(str(val["q"])),
                            SysAction(val["s"]), Mode(val["p"]))
