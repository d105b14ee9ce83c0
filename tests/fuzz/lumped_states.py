"""The generated lumped tethers the lumped fuzz suites draw: a reaction mode, taper, damping, segment count, the
seed of a random bent tether with taut, slack and just-taut segments (tests.core.lumped.compiled.states) and a
motor torque."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from hypothesis import strategies as st

from tether_ros.core.lumped.layout import LumpedState
from tether_ros.core.lumped.plant import LumpedPlant

from tests.core.lumped.compiled.states import DAMPING_RATIOS, REACTIONS, TAPERS, make_plant, random_state

TORQUE_NM = 5.0e4
"""The largest motor torque drawn, either way."""


class GeneratedTether(NamedTuple):
    """One drawn tether (what hypothesis prints of a failing example)."""

    reaction: str
    taper: str
    damping_ratio: float
    segments: int
    seed: int
    torque: float
    """N m."""

    def build(self) -> tuple[LumpedPlant, LumpedState]:
        """The plant and its random state."""
        lumped = make_plant(self.reaction, self.taper, self.damping_ratio, self.segments)
        state, _kinds = random_state(lumped, np.random.default_rng(self.seed))
        return lumped, state


def generated_tethers(max_segments: int) -> st.SearchStrategy[GeneratedTether]:
    """Tethers of 1 to ``max_segments`` segments, every other draw as the module's docstring says."""
    return st.builds(
        GeneratedTether, reaction=st.sampled_from(REACTIONS), taper=st.sampled_from(TAPERS),
        damping_ratio=st.sampled_from(DAMPING_RATIOS), segments=st.integers(1, max_segments),
        seed=st.integers(0, 2**32 - 1), torque=st.floats(-TORQUE_NM, TORQUE_NM, allow_nan=False),
    )  # fmt: skip
