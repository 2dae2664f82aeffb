"""The stroke set-up around a pivot: :class:`ResonanceOptions` (paper values by default).

Apart from :mod:`flexure.dynamics._resonance` so that the set-up can be built (the CLI's
arguments, a report's defaults) without importing the solvers and SciPy's optimisers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from flexure.dynamics._options import IntegrationOptions, check_frequency, check_positive

__all__ = ["ResonanceOptions"]


@dataclass(frozen=True)
class ResonanceOptions:
    """The stroke set-up around the pivot (paper values by default).

    Parameters
    ----------
    z_max : float, m
        Actuator displacement amplitude (paper: 0.8 mm).
    resonant_mass : float, kg
        m_r (paper: 2 mg); ignored when ``drive_frequency`` is given.
    arm : float, m
        L, radius of m_r (paper: 2.5 mm).
    wing_arm : float, m
        L_w (paper: 4.4 mm); damping b from paper eq. (2).
    drive_frequency : float or None, Hz
        None: drive at the natural frequency sqrt(k_t / I) of the given m_r
        (the paper's choice).  A number: m_r is chosen so that the small-angle
        resonance sits at this frequency, m_r = (k_t / w^2 - I_pivot) / L^2.
    target_amplitude : float or None, rad
        Also find the m_r that gives this steady-state amplitude at the drive
        frequency (default 60 deg; None to skip).
    include_pivot_inertia : bool
        Add the pivot's own rotary inertia (from the FE mass) to m_r L^2.
    integration : IntegrationOptions
        Tolerances of the steady-state (shooting) solves.
    """

    z_max: float = 0.8e-3
    resonant_mass: float = 2e-6
    arm: float = 2.5e-3
    wing_arm: float = 4.4e-3
    drive_frequency: float | None = None
    target_amplitude: float | None = math.radians(60.0)
    include_pivot_inertia: bool = True
    integration: IntegrationOptions = field(default_factory=IntegrationOptions)

    def __post_init__(self) -> None:
        check_positive(self.z_max, "z_max", "m")
        check_positive(self.resonant_mass, "resonant_mass", "kg")
        check_positive(self.arm, "arm", "m")
        check_positive(self.wing_arm, "wing_arm", "m")
        if self.drive_frequency is not None:
            check_frequency(self.drive_frequency, "drive_frequency")
        if self.target_amplitude is not None:
            check_positive(self.target_amplitude, "target_amplitude", "rad")
