"""The kink impedances of P1 on any design, a ballastless one included."""

import numpy as np
import pytest


def test_kink_impedance_on_a_design_without_ballast():
    from tracktransition.dynamics.impact import kink_impedance
    from tracktransition.errors import InputError
    from tracktransition.inputs import design_from_dict, load_vehicle, read_source

    table, origin = read_source("designs", "ideal-transition")
    table["sections"] = [table["sections"][1]]  # the ballastless section alone
    d = design_from_dict(table, origin)
    k = kink_impedance(d, load_vehicle("P"))
    assert k.track_stiffness > 0 and np.isfinite(k.beta)
    with pytest.raises(InputError, match="seat: index 9999"):
        kink_impedance(d, load_vehicle("P"), seat=9999)
