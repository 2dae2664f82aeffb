"""Design files: TOML with unit strings, strict keys, exact round trips."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import flexure
from flexure import DesignError, SerpentinePivot

PAPER_FILE = """
[pivot]
type = "serpentine"
beam_length = "1 mm"
beam_width = "100 um"
thickness = "38 um"
n_beams = 8
n_branches = 2

[material]
steel = "AISI 301"
temper = "full-hard"
"""


def test_unit_strings_parse_to_si(tmp_path: Path) -> None:
    p = tmp_path / "d.toml"
    p.write_text(PAPER_FILE)
    d = flexure.load_design(p)
    assert d == flexure.bhushan_tomlin()  # 38 um parses to exactly 3.8e-5 m


@pytest.mark.parametrize("name", list(flexure.PRESETS))
def test_presets_round_trip(tmp_path: Path, name: str) -> None:
    d = flexure.preset(name)
    p = flexure.save_design(d, tmp_path / "d.toml")
    assert flexure.load_design(p) == d


def test_custom_material_round_trip(tmp_path: Path) -> None:
    m = flexure.Material("spring brass", 110e9, 0.34, 8500.0, yield_strength=450e6)
    d = SerpentinePivot(material=m)
    p = flexure.save_design(d, tmp_path / "d.toml")
    assert flexure.load_design(p) == d


lengths = st.floats(min_value=30e-6, max_value=5e-3, allow_nan=False, allow_infinity=False)


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(L=lengths, w=lengths, g=st.floats(min_value=40e-6, max_value=1e-3), n=st.integers(1, 12),
       m=st.integers(1, 2), orient=st.sampled_from(["across", "along"]))
def test_random_designs_round_trip(tmp_path: Path, L: float, w: float, g: float, n: int, m: int,
                                   orient: str) -> None:
    d = SerpentinePivot(beam_length=L, beam_width=w, gap=g, n_beams=n, n_branches=m,
                        orientation=orient, fillet_radius=min(g, w) / 3,  # type: ignore[arg-type]
                        hole_diameter=0.0)
    p = flexure.save_design(d, tmp_path / "r.toml")
    assert flexure.load_design(p) == d


@pytest.mark.parametrize("text, match", [
    ('[pivot]\ntype = "serpentine"\nbeam_lenght = "1 mm"\n', "unknown key.*beam_lenght"),
    ('[pivot]\ntype = "serpentine"\n[extra]\n', "unknown key.*extra"),
    ('[pivot]\ntype = "serpentine"\n[material]\nsteel = "AISI 301"\ncolour = "red"\n',
     "unknown key.*colour"),
    ('[pivot]\ntype = "serpentine"\nbeam_length = "1 s"\n', "pivot.beam_length.*not a length"),
    ('[pivot]\ntype = "serpentine"\nbeam_length = "1 furlongs_per_fortnight"\n', "cannot parse"),
    ('[pivot]\ntype = "serpentine"\nbeam_length = "-1 mm"\n', "beam_length = -1 mm"),
    ('[pivot]\ntype = "serpentine"\n[material]\nsteel = "AISI 301"\ntemper = "hard"\n', "temper"),
    ('[pivot]\ntype = "hexagon"\n', "pivot.type"),
    ('[pivot\ntype = "serpentine"\n', "malformed TOML"),
    ('[material]\nsteel = "AISI 301"\n', r"needs a \[pivot\]"),
])
def test_bad_design_files(tmp_path: Path, text: str, match: str) -> None:
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(DesignError, match=match):
        flexure.load_design(p)


def test_save_is_atomic_when_folder_is_unwritable(tmp_path: Path) -> None:
    with pytest.raises(OSError):
        flexure.save_design(flexure.bhushan_tomlin(), tmp_path / "missing" / "d.toml")
    assert not (tmp_path / "missing").exists()
