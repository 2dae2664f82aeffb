"""The bad command lines a new user types: each is one line on stderr and exit 2 (issue 15).

A corpus of 178 command lines in the classes the issue names, each run in a fresh
folder holding the input files below:

* encodings and file kinds: binary, UTF-16, Latin-1 and NUL bytes as TOML or CSV,
  empty files, a folder or a missing file where a file is expected;
* design-file values of every wrong TOML type (arrays, tables, booleans, strings
  for integers, floats for integers), malformed quantities (a doubled sign, a sum,
  a bare unit, a decimal comma, NaN, infinity) and unknown keys, types and tempers;
* numbers at their edges: 0, negative, NaN, infinity and huge, for every kind of
  quantity option of every command;
* resources: meshes that would not fit in memory (``--mesh-size 1nm``), ``--max-dof``;
* bad URLs and paths: Dask scheduler addresses, ``--out`` unwritable, a file, or under
  a file, ``--cache`` a file;
* unknown commands, options and choices.

Each must exit 2 with exactly one line on stderr that names what is wrong (one of
the words of the command line), no traceback, nothing on stdout, and no file or
folder left behind (the ``--out`` folder is checked before any work starts).
Interrupted runs (Ctrl-C: exit 130, one line, nothing half-written, resumable) are
in tests/test_cli_sweep.py::test_ctrl_c_exits_130_with_one_line_and_resumes and
tests/test_cli_progress.py::test_ctrl_c_in_a_single_process_solve (they need a
process to signal).
"""

from __future__ import annotations

import os
import re
import shlex
from pathlib import Path

import pytest

from flexure.cli import main

FILES = {
    "binary.toml": b"\xff\xfe\x00garbage\x00",
    "utf16.toml": '[pivot]\ntype = "serpentine"\n'.encode("utf-16"),
    "latin1.toml": '[pivot]\ntype = "serpentine"\n# caf\xe9\n'.encode("latin-1"),
    "nul.toml": b'[pivot]\ntype = "serpentine"\x00\n',
    "empty.toml": b"",
    "not_toml.toml": b"this is not = = toml [\n",
    "list_length.toml": b'[pivot]\ntype = "serpentine"\nbeam_length = []\n',
    "table_length.toml": b'[pivot]\ntype = "serpentine"\nbeam_length = {a = 1}\n',
    "list_type.toml": b"[pivot]\ntype = []\n",
    "double_sign.toml": b'[pivot]\ntype = "serpentine"\nbeam_length = "--1 mm"\n',
    "sum.toml": b'[pivot]\ntype = "serpentine"\nbeam_length = "1 mm + 2 mm"\n',
    "bare_unit.toml": b'[pivot]\ntype = "serpentine"\nbeam_length = "mm"\n',
    "neg_length.toml": b'[pivot]\ntype = "serpentine"\nbeam_length = "-1 mm"\n',
    "nan_length.toml": b'[pivot]\ntype = "serpentine"\nbeam_length = "nan mm"\n',
    "inf_length.toml": b'[pivot]\ntype = "serpentine"\nbeam_length = "inf mm"\n',
    "huge_length.toml": b'[pivot]\ntype = "serpentine"\nbeam_length = "1e300 mm"\n',
    "zero_thickness.toml": b'[pivot]\ntype = "serpentine"\nthickness = "0 um"\n',
    "n_beams_zero.toml": b'[pivot]\ntype = "serpentine"\nn_beams = 0\n',
    "n_beams_float.toml": b'[pivot]\ntype = "serpentine"\nn_beams = 1.5\n',
    "n_beams_string.toml": b'[pivot]\ntype = "serpentine"\nn_beams = "8"\n',
    "n_beams_bool.toml": b'[pivot]\ntype = "serpentine"\nn_beams = true\n',
    "n_beams_huge.toml": b'[pivot]\ntype = "serpentine"\nn_beams = 100000000000\n',
    "unknown_key.toml": b'[pivot]\ntype = "serpentine"\nbeam_lenght = "1 mm"\n',
    "unknown_table.toml": b'[pivot]\ntype = "serpentine"\n[extra]\na = 1\n',
    "bad_type.toml": b'[pivot]\ntype = "bogus"\n',
    "wrong_dim.toml": b'[pivot]\ntype = "serpentine"\nbeam_length = "1 kg"\n',
    "comma_decimal.toml": b'[pivot]\ntype = "serpentine"\nbeam_length = "1,5 mm"\n',
    "bad_temper.toml": (b'[pivot]\ntype = "serpentine"\n'
                        b'[material]\nsteel = "AISI 301"\ntemper = "bogus"\n'),
    "bad_steel.toml": b'[pivot]\ntype = "serpentine"\n[material]\nsteel = "unobtainium"\n',
    "words.csv": b"angle,torque\nx,y\n",
    "utf16.csv": "angle_rad,torque_Nm\n0,0\n1,1e-5\n".encode("utf-16"),
    "empty.csv": b"",
    "header.csv": b"angle_rad,torque_Nm\n",
    "nan.csv": b"angle_rad,torque_Nm\n0,0\nnan,1e-5\n1,2e-5\n",
    "afile": b"a file, not a folder\n",
}

CORPUS = [
    'show binary.toml',
    'show utf16.toml',
    'show latin1.toml',
    'show nul.toml',
    'show empty.toml',
    'show adir',
    'show missing.toml',
    'show list_length.toml',
    'show table_length.toml',
    'show list_type.toml',
    'show double_sign.toml',
    'show sum.toml',
    'show bare_unit.toml',
    'show neg_length.toml',
    'show nan_length.toml',
    'show inf_length.toml',
    'show huge_length.toml',
    'show zero_thickness.toml',
    'show n_beams_zero.toml',
    'show n_beams_float.toml',
    'show n_beams_string.toml',
    'show n_beams_bool.toml',
    'show n_beams_huge.toml',
    'show unknown_key.toml',
    'show unknown_table.toml',
    'show bad_type.toml',
    'show wrong_dim.toml',
    'show comma_decimal.toml',
    'show bad_temper.toml',
    'show bad_steel.toml',
    'show not_toml.toml',
    'show --preset nope',
    'show binary.toml --preset bhushan-tomlin',
    'stroke --pivot binary.toml',
    'stroke --pivot missing.toml',
    'stroke --pivot adir',
    'stroke --torque-curve words.csv',
    'stroke --torque-curve binary.toml',
    'stroke --torque-curve utf16.csv',
    'stroke --torque-curve empty.csv',
    'stroke --torque-curve header.csv',
    'stroke --torque-curve nan.csv',
    'stroke --torque-curve missing.csv',
    'stroke --z-max "-1 mm"',
    'stroke --z-max "nan mm"',
    'stroke --z-max "inf mm"',
    'stroke --mass "0 mg"',
    'stroke --mass "-2 mg"',
    'stroke --mass "2 mm"',
    'stroke --arm "0 mm"',
    'stroke --stiffness "0 uN*m/rad"',
    'stroke --stiffness "-20 uN*m/rad"',
    'stroke --stiffness "20 uN"',
    'stroke --frequency "0 Hz"',
    'stroke --frequency "nan Hz"',
    'stroke --frequency "1e300 Hz"',
    'stroke --rtol 0',
    'stroke --rtol -1',
    'stroke --atol nan',
    'stroke --damping "-1 N*m*s"',
    'stroke --pivot-preset nope',
    'pitch --mass "0 mg"',
    'pitch --frequency "-5 Hz"',
    'pitch --damping-ratio -1',
    'pitch --wing-arm "nan mm"',
    'report --angle 0deg',
    'report --jobs 0',
    'report --angle=-10deg',
    'report --angle "nan deg"',
    'report --angle "inf deg"',
    'report --angle 1000deg',
    'report --angle "60 mm"',
    'report --steps 0',
    'report --steps -1',
    'report --steps 1000000000',
    'report --steps x',
    'report --elements-per-beam 0',
    'report --elements-per-beam 1000000',
    'report --mass "0 mg"',
    'report --mass "-1 mg"',
    'report --arm "nan mm"',
    'report --z-max "0 mm"',
    'report --wing-arm "-4 mm"',
    'report --drive-frequency 0Hz',
    'report --drive-frequency "inf Hz"',
    'report --mesh-size "0 m" --model plate',
    'report --mesh-size "-1 um" --model plate',
    'report --mesh-size "nan um" --model plate',
    'report --mesh-size "inf um" --model plate',
    'report --mesh-size 1nm --model plate',
    'report --mesh-size 1nm --model solid',
    'report --fillet-mesh-size 1nm --model plate',
    'report --fillet-mesh-size "5 kg" --model plate',
    'report --model solid --layers 0',
    'report --model solid --layers 17',
    'report --model solid --layers x',
    'report --model solid --layers 4 --layer-grading 0.5',
    'report --model solid --layers 4 --layer-grading nan',
    'report --model solid --layers 8 --layer-grading 1000',
    'report --model solid --layers 2 --layer-grading 3',
    'report --model solid --layer-grading 3',
    'report --model plate --layers 4',
    'report --layer-grading 2',
    'report --model solid --stress-study --max-dof 100000',
    'report --model solid --stress-study --layers 3',
    'report --model plate --stress-study',
    'report --fillet-model shell',
    "synthesize --stiffness '20uN*m/rad' --fillet-model solid --verify beam",
    'report --fillet-model solid --model plate --max-dof 1000',
    'report --max-dof 0 --model plate',
    'report --max-dof -5 --model plate',
    'report --max-dof x --model plate',
    'report --max-dof 1000 --model plate',
    'report --tolerance kerf',
    'report --tolerance "kerf=5 kg"',
    'report --tolerance "bogus=1um"',
    'report --temper bogus',
    'report --model nope',
    'report --out /proc/nope',
    'report --out afile',
    'report --out afile/sub',
    'report binary.toml',
    'report --bogus-option',
    'export --out o --mesh-size 1nm --mesh',
    'export --out o --mesh-size "0 m" --mesh',
    'export --out o --layers 0 --mesh',
    'export --out o --layers 3 --layer-grading 0.9 --mesh',
    'export --out o --layers 6 --layer-grading inf',
    'export --out o --layer-grading 2 --dxf',
    'export --out o --fillet-mesh-size "0 um" --mesh',
    'export --out o --fillet-mesh-size "-5 um" --mesh',
    'export --out o --kerf "-1 um"',
    'export --out o --kerf "nan um"',
    'export --out o --kerf "1 m"',
    'export --out /proc/nope',
    'export --out afile',
    'export',
    'sweep --vary beam_length --out s',
    'sweep --vary "bogus=1mm,2mm" --out s',
    'sweep --vary "beam_length=1mm:2mm:0" --out s',
    'sweep --vary "beam_length=" --out s',
    'sweep --vary "beam_length=1kg,2kg" --out s',
    'sweep --vary "beam_length=1mm,2mm" --jobs 0 --out s',
    'sweep --vary "beam_length=1mm,2mm" --jobs -1 --out s',
    'sweep --vary "beam_length=1mm,2mm" --samples 0 --sample lhs --out s',
    'sweep --vary "beam_length=1mm,2mm" --sample bogus --out s',
    'sweep --vary "beam_length=1mm,2mm" --scheduler "not a url" --out s',
    'sweep --vary "beam_length=1mm,2mm" --scheduler "tcp://" --out s',
    'sweep --vary "beam_length=1mm,2mm" --scheduler "tcp://host:notaport" --out s',
    'sweep --vary "beam_length=1mm,2mm" --out /proc/nope',
    'sweep --vary "beam_length=1mm,2mm" --out afile',
    'sweep --vary "beam_length=1mm,2mm" --cache afile --out s',
    'sweep --vary "beam_length=1mm,2mm" --angle 0deg --out s',
    'sweep --vary "beam_length=1mm,2mm" --steps 0 --out s',
    'sweep --vary "beam_length=1mm:2mm:1000000000" --out s',
    ('sweep --vary beam_length=1mm:2mm:1000 --vary beam_width=50um:100um:1000 '
     '--vary n_beams=4:12:9 --out s'),
    'sweep --vary "beam_length=1mm,2mm" --sample lhs --samples 1000000000000 --out s',
    'synthesize --stiffness "0 uN*m/rad"',
    'synthesize --stiffness "-20 uN*m/rad"',
    'synthesize --stiffness "nan uN*m/rad"',
    'synthesize --stiffness "20 mm"',
    'synthesize --stiffness "20uN*m/rad" --angle 0deg',
    'synthesize --stiffness "20uN*m/rad" --max-beams 0',
    'synthesize --stiffness "20uN*m/rad" --max-beams -3',
    'synthesize --stiffness "20uN*m/rad" --thickness "0 um"',
    'synthesize --stiffness "20uN*m/rad" --families bogus',
    'synthesize --stiffness "20uN*m/rad" --footprint "5mm"',
    'synthesize --stiffness "20uN*m/rad" --n-best 0',
    'synthesize --stiffness "20uN*m/rad" --jobs 0',
    'synthesize --stiffness "20uN*m/rad" --fillets=-5um',
    'synthesize --stiffness "20uN*m/rad" --fillets 0um',
    'synthesize --stiffness "20uN*m/rad" --max-stress "0 GPa"',
    'synthesize --stiffness "20uN*m/rad" --max-stress 0.8GPa',
    'synthesize --stiffness "20uN*m/rad" --safety 1 --strength yield',
    'synthesize --stiffness "20uN*m/rad" --temper 1/2-hard',
    'synthesize --stiffness "20uN*m/rad" --z-max 0mm',
    'synthesize --stiffness "20uN*m/rad" --mass "5 m"',
    'synthesize --stiffness "20uN*m/rad" --max-drift 0um',
    'synthesize --stiffness "20uN*m/rad" --max-drift "-5 um"',
    'synthesize --stiffness "20uN*m/rad" --max-drift "5 kg"',
    'synthesize --stiffness "20uN*m/rad" --max-drift nan',
    'synthesize --stiffness "20uN*m/rad" --out /proc/nope',
    'synthesize --stiffness "20uN*m/rad" --out afile',
    'synthesize --stiffness "20uN*m/rad" --template binary.toml',
    'synthesize',
    'init adir',
    'init afile',
    'init new.toml --preset nope',
    'stroke --model reduced',
    'stroke --model frame --pivot-preset bhushan-tomlin --frequency resonance',
    'stroke --model reduced --pivot-preset bhushan-tomlin --damping "1e-3 N*s/m"',
    'stroke --model sideways --pivot-preset bhushan-tomlin',
    'stroke --model reduced --pivot-preset bhushan-tomlin --mounting sideways',
    'tune --bogus',
    'nope',
    '--bogus',
]


def _listing(root: Path) -> set[str]:
    return {str(p.relative_to(root)) for p in root.rglob("*")}


def _words(args: list[str]) -> set[str]:
    """What an error line may name: option names (with - or _), values, file names."""
    out = set()
    for a in args:
        for part in re.split(r"[=,\s]+", a.lstrip("-")):
            if len(part) >= 3:
                out |= {part, part.replace("-", "_")}
    return out


def test_the_corpus_is_large_and_distinct() -> None:
    assert len(CORPUS) >= 100
    assert len(set(CORPUS)) == len(CORPUS)


@pytest.mark.parametrize("line", CORPUS)
def test_bad_command_line(line: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                          capsys: pytest.CaptureFixture[str]) -> None:
    for name, data in FILES.items():
        (tmp_path / name).write_bytes(data)
    (tmp_path / "adir").mkdir()
    before = _listing(tmp_path)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("COLUMNS", "100")
    args = shlex.split(line)
    code = main(args)
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert code == 2, err
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith("flexure"), err
    assert out == ""
    low = lines[0].lower()
    assert any(w.lower() in low for w in _words(args)), (lines[0], sorted(_words(args)))
    assert _listing(tmp_path) == before
    assert os.getcwd() == str(tmp_path)
