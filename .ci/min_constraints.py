"""Print a pip constraints file that pins every dependency at its declared lower bound.

Reads ``pyproject.toml`` (``[project].dependencies`` and the optional groups
named on the command line), turns each ``name>=X`` into ``name==X`` and keeps
its environment marker.  Extras (``dask[distributed]``) are dropped: a
constraints file may not carry them, and the extra's own packages are then
resolved to releases compatible with the pinned one.  A requirement without a
``>=`` bound is an error: every dependency must declare its tested minimum.

Usage: ``python .ci/min_constraints.py [group ...] > constraints.txt``;
``python .ci/min_constraints.py --check constraints.txt`` then confirms that each
pinned distribution (whose marker applies) is installed at exactly its pin.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

_REQ = re.compile(
    r"^\s*(?P<name>[A-Za-z0-9][A-Za-z0-9._-]*)\s*(?:\[[^\]]*\])?\s*"
    r"(?P<spec>[^;]*?)\s*(?:;\s*(?P<marker>.+))?$"
)


def pins(requirements: list[str]) -> list[str]:
    """``name==lower_bound[; marker]`` for each requirement string."""
    out = []
    for req in requirements:
        m = _REQ.match(req)
        if m is None:
            raise SystemExit(f"cannot parse requirement {req!r}")
        lower = [s.strip()[2:].strip() for s in m["spec"].split(",") if s.strip().startswith(">=")]
        if len(lower) != 1:
            raise SystemExit(f"requirement {req!r} must have exactly one '>=' lower bound")
        line = f"{m['name']}=={lower[0]}"
        if m["marker"]:
            line += f"; {m['marker'].strip()}"
        out.append(line)
    return out


def check(constraints: Path) -> int:
    """Exit status 1 unless every applicable pin is the installed version."""
    from importlib import metadata

    from packaging.requirements import Requirement

    bad = []
    for line in constraints.read_text("utf-8").splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        req = Requirement(line)
        if req.marker is not None and not req.marker.evaluate():
            continue
        try:
            have = metadata.version(req.name)
        except metadata.PackageNotFoundError:
            have = "not installed"
        ok = have != "not installed" and req.specifier.contains(have, prereleases=True)
        print(f"{req.name} {have}" + ("" if ok else f"  (pinned {req.specifier})"))
        if not ok:
            bad.append(req.name)
    if bad:
        print(f"not at the declared minimum: {', '.join(bad)}", file=sys.stderr)
        return 1
    return 0


def main(argv: list[str]) -> int:
    if argv[:1] == ["--check"] and len(argv) == 2:
        return check(Path(argv[1]))
    project = tomllib.loads(
        (Path(__file__).resolve().parent.parent / "pyproject.toml").read_text("utf-8")
    )["project"]
    reqs = list(project["dependencies"])
    groups = project.get("optional-dependencies", {})
    for group in argv:
        if group not in groups:
            raise SystemExit(f"no optional-dependencies group {group!r} in pyproject.toml")
        reqs += [r for r in groups[group] if not r.startswith(project["name"])]
    print("# pip constraints: each dependency at its declared lower bound (.ci/min_constraints.py)")
    print("\n".join(pins(reqs)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
