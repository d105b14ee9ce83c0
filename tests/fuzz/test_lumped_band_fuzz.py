"""The lumped Jacobian's declared band at generated states (issue 25 item 3's surface, issue 23's rule).

hypothesis draws a lumped tether, its bent state and the motor torque (tests.fuzz.lumped_states); every entry of the
Jacobian outside ``LumpedPlant.bandwidths()`` must lie in an integral's row or in the layout's border columns
outside the rows of the border's own points (what CVODE's band solver drops), and the band must be narrower
than the vector. `HYPOTHESIS_PROFILE=campaign` draws many more.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given

from tether_ros.core.records.controls import Controls

from tests.fuzz.lumped_states import GeneratedTether, generated_tethers
from tests.fuzz.profiles import examples

MAX_SEGMENTS = 12


@examples(8, 500)
@given(tether=generated_tethers(MAX_SEGMENTS))
def test_the_jacobian_outside_the_declared_band_is_only_the_border_and_the_integrals_rows(
    tether: GeneratedTether,
) -> None:
    lumped, state = tether.build()
    layout = lumped.layout
    lower, upper = lumped.bandwidths()
    assert 0 < lower < layout.size
    assert 0 < upper < layout.size
    matrix = lumped.jacobian(Controls(motor_torque=tether.torque), state)(0.0, layout.pack(state))
    dense = matrix.toarray() if hasattr(matrix, "toarray") else np.asarray(matrix)
    rows, columns = np.nonzero(dense)
    outside = (rows - columns > lower) | (columns - rows > upper)
    dropped = (np.isin(columns, layout.border) & ~np.isin(rows, layout.border_neighbourhood)) | (
        rows >= layout.integral_start
    )
    strays = [(layout.names[row], layout.names[column])
              for row, column in zip(rows[outside & ~dropped], columns[outside & ~dropped], strict=True)]  # fmt: skip
    assert strays == []
