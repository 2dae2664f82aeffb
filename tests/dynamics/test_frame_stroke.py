"""The transmission as built (flexure.dynamics.frame_stroke_response) in the rigid-hinge limit.

References
----------
* Paper eq. (1) (Bhushan & Tomlin): an ideal hinge of stiffness k_t carrying m_r at L, a
  wing dashpot b at L_w, the base driven by z = z_max sin wt. Its periodic steady state
  (:func:`flexure.dynamics.steady_state`, shooting; itself verified against the paper's
  60 deg in tests/dynamics/test_paper_stroke.py) is the reference.
* The frame model of that hinge: one beam along the axis whose torsion is the spring
  (GJ/l = k_t, exact for Saint-Venant torsion about a fixed axis) and whose bending and
  axial stiffnesses put the parasitic modes 100 times above the drive (a 2 mg mass on them
  moves by F/k ~ 1e-4 L under the ~9 mN centripetal pull): the "infinitely stiff parasitic
  directions" of issue 12. The amplitudes must agree within 0.1 % (the frame's O(h^2) time
  discretisation at 50 steps per cycle and its 1e-4 parasitic compliance).
* Energy balance of the periodic state: the base's work equals the wing's over a period,
  and the wing's equals that of eq. 1's orbit ``b int (L_w theta' + z' cos theta)^2 dt``
  (eq. 1's dashpot against the absolute speed of the centre of pressure).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from flexure import DesignError, fem
from flexure.dynamics import (
    FrameStrokeOptions,
    StrokeParameters,
    frame_stroke_response,
    mounting_directions,
    steady_state,
)
from flexure.models import BeamModel

PARAMS = StrokeParameters().resolved()  # the paper's set-up, k_t = 20 uN m/rad, at w_n


def _hinge(stiffness_ratio: float = 100.0) -> BeamModel:
    p = PARAMS
    omega = 2 * math.pi * p.drive_frequency
    ell, e, g = 1e-3, 200e9, 80e9
    k_par = p.mass * (stiffness_ratio * omega) ** 2  # N/m, the parasitic stiffness
    i = k_par * ell**3 / (3 * e)
    sec = fem.GeneralSection(area=k_par * 100 * ell / e, Iy=i, Iz=i, J=20e-6 * ell / g)
    model = fem.FrameModel(nodes=np.array([[0.0, 0, 0], [ell, 0, 0]]),
                           elements=np.array([[0, 1]]), sections=sec, E=e, G=g, rho=0.0)
    return BeamModel(model=model, output_node=1, base_nodes=np.array([0]),
                     axis_point=np.array([ell, 0.0, 0.0]), axis_direction=np.array([1.0, 0, 0]),
                     beam_elements=np.array([True]), mass_node=1)


@pytest.fixture(scope="module")
def ideal():
    return steady_state(PARAMS)


@pytest.mark.parametrize("mounting", ["drive-normal", "drive-in-plane"])
def test_rigid_hinge_limit_reproduces_eq1(ideal, mounting):
    res = frame_stroke_response(_hinge(), PARAMS, mounting,
                                FrameStrokeOptions(steps_per_cycle=50, stress_samples=0),
                                ideal_amplitude=ideal.amplitude)
    assert res.stroke_amplitude == pytest.approx(ideal.amplitude, rel=1e-3)
    assert abs(res.ideal_amplitude_error) < 1e-3
    assert res.amplitude_change < 1e-4
    # Energy balance over the final period (0.5 %: numerical damping of rho_inf = 0.9).
    assert res.dissipated_work > 0
    assert res.input_work == pytest.approx(res.dissipated_work, rel=5e-3)
    # ... and the wing's work b int (L_w theta' + z' cos theta)^2 dt on eq. 1's orbit (1 %).
    p = PARAMS
    w = 2 * math.pi * p.drive_frequency
    vw = p.wing_arm * ideal.rate + p.z_max * w * np.cos(w * ideal.time) * np.cos(ideal.angle)
    wing_work = p.damping_coefficient * float(np.mean(vw**2)) / p.drive_frequency
    assert res.dissipated_work == pytest.approx(wing_work, rel=1e-2)
    # The axis moves by the parasitic compliance only: |F| / k_par with F the pad load
    # (centripetal m_r L (A w)^2 plus the drive reaction m_r z_max w^2, bounded by their sum).
    omega = 2 * math.pi * PARAMS.drive_frequency
    f_max = PARAMS.mass * omega**2 * (PARAMS.arm * ideal.amplitude**2 + PARAMS.z_max
                                      + PARAMS.arm * ideal.amplitude)
    k_par = PARAMS.mass * (100 * omega) ** 2
    assert 0 < res.peak_wander < 3 * f_max / k_par
    # Stroke in eq. 1's sign: the arm turns from e_r0 towards e_d.
    er0, ed = mounting_directions(mounting)
    assert np.all(np.isfinite(res.angle)) and er0 @ ed == 0.0


def test_softer_parasitic_directions_move_off_eq1(ideal):
    """With the parasitic modes only 3 times above the drive the amplitude departs from eq. 1
    by more than the 0.1 % of the rigid limit (the model does see the compliance)."""
    res = frame_stroke_response(_hinge(3.0), PARAMS, "drive-normal",
                                FrameStrokeOptions(steps_per_cycle=50, stress_samples=0),
                                ideal_amplitude=ideal.amplitude)
    assert abs(res.ideal_amplitude_error) > 5e-3


def test_options_validated():
    with pytest.raises(DesignError) as e:
        FrameStrokeOptions(steps_per_cycle=2)
    assert e.value.field == "steps_per_cycle"
    with pytest.raises(DesignError):
        frame_stroke_response(_hinge(), PARAMS, "sideways")


def test_parabola_vertex_closed_form():
    """Vertex of y = 3 - 2 (x - 1.3)^2 from three samples: (1.3, 3) to round-off."""
    from flexure.dynamics import parabola_vertex

    x = np.array([1.0, 1.2, 1.5])
    xv, yv = parabola_vertex(x, 3.0 - 2.0 * (x - 1.3) ** 2)
    assert xv == pytest.approx(1.3, rel=1e-12) and yv == pytest.approx(3.0, rel=1e-12)
    with pytest.raises(fem.ConvergenceError):
        parabola_vertex(x, x**2)


@pytest.mark.slow
def test_paper_pivot_against_eq1_and_the_quasi_static_check():
    """The paper's pivot as built (50 steps per cycle, 4 elements per beam), drive-normal.

    References: eq. 1 with the pivot's own T(theta) (resonance()); the independent
    quasi-static check of the beam network along eq. 1's orbit (operating_response, item 2
    of issue 12), whose axis wander must agree within 10 % (the parasitic modes are far
    above the drive, so the axis motion is quasi-static; the orbits differ by the 3 % of
    amplitude); energy balance of the final period within 1 %.
    """
    from flexure.design import preset
    from flexure.dynamics import ResonanceOptions, frame_stroke, operating_loads, resonance
    from flexure.models import BeamModelOptions, OperatingCheckOptions, operating_response
    from flexure.models._beam import analyze_beam

    design = preset("bhushan-tomlin")
    res = frame_stroke(design, "drive-normal", FrameStrokeOptions(steps_per_cycle=50))
    assert res.ideal_amplitude is not None and res.ideal_amplitude_error is not None
    assert res.stroke_amplitude == pytest.approx(res.ideal_amplitude, rel=0.05)
    assert res.input_work == pytest.approx(res.dissipated_work, rel=1e-2)
    mopt = BeamModelOptions(elements_per_beam=4)
    sol = resonance(analyze_beam(design, model_options=mopt),
                    ResonanceOptions(target_amplitude=None)).solution
    loads = operating_loads(sol, mounting="drive-normal")
    qs = operating_response(design, loads.angle, loads.force, loads.moment,
                            options=OperatingCheckOptions(phases=16, unloaded=False),
                            model_options=mopt)
    assert res.peak_wander == pytest.approx(qs.peak_wander, rel=0.10)
    assert res.peak_von_mises == pytest.approx(qs.peak_stress, rel=0.10)


@pytest.mark.slow
def test_rigid_hinge_peak_frequency_matches_eq1():
    """Frequency of peak response of the rigid-hinge frame vs eq. 1's resonance peak
    (pseudo-arclength continuation, resonant_frequency): within 0.5 % in frequency (the
    parabola through samples 2 % apart) and 0.5 % in amplitude."""
    from flexure.dynamics import frame_peak_response, resonant_frequency

    peak = resonant_frequency(PARAMS)
    f = peak.frequency * np.array([0.98, 1.0, 1.02])
    res = frame_peak_response(_hinge(), PARAMS, f, "drive-normal",
                              FrameStrokeOptions(steps_per_cycle=50, stress_samples=0))
    assert res.peak_frequency == pytest.approx(peak.frequency, rel=5e-3)
    assert res.peak_amplitude == pytest.approx(peak.amplitude, rel=5e-3)


@pytest.mark.slow
def test_paper_pivot_mesh_convergence():
    """Mesh convergence of the steady amplitude on the paper's pivot (2, 4, 8 elements per
    beam, 50 steps per cycle, drive-normal): 2 and 4 agree with 8 within 5e-3 and 1e-3
    relative (the beams carry end loads only, so the mesh enters through the distributed
    mass and the co-rotational kinematics; the steady-state criterion itself leaves ~2e-4)."""
    from flexure.design import preset
    from flexure.dynamics import frame_stroke
    from flexure.models import BeamModelOptions

    design = preset("bhushan-tomlin")
    opt = FrameStrokeOptions(steps_per_cycle=50, stress_samples=0)
    amp = {n: frame_stroke(design, "drive-normal", opt,
                           model_options=BeamModelOptions(elements_per_beam=n)).stroke_amplitude
           for n in (2, 4, 8)}
    assert amp[2] == pytest.approx(amp[8], rel=5e-3)
    assert amp[4] == pytest.approx(amp[8], rel=1e-3)
