"""``flexure init``, ``flexure show`` and ``flexure export``."""

from __future__ import annotations

import argparse
from pathlib import Path

import flexure
from flexure.cli._common import add_design_arguments, design_from_args, dump_json
from flexure.cli._progress import add_quiet_argument, progress_for

__all__ = ["ARGUMENTS"]

EXPORT_FORMATS = ("dxf", "svg", "stl", "mesh", "png")


def _init_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", metavar="FILE", help="design file to create")
    p.add_argument("--preset", default="bhushan-tomlin", metavar="NAME",
                   help=f"starting design ({', '.join(flexure.PRESETS)})")
    p.add_argument("--force", action="store_true", help="overwrite an existing file")
    p.set_defaults(func=_init)


def _show_arguments(p: argparse.ArgumentParser) -> None:
    add_design_arguments(p)
    p.add_argument("--json", action="store_true",
                   help="print JSON to stdout: the design (as in its file), the material and "
                        "the derived numbers (SI, units in the keys)")
    p.set_defaults(func=_show)


def _export_arguments(p: argparse.ArgumentParser) -> None:
    add_design_arguments(p)
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created)")
    for fmt in EXPORT_FORMATS:
        p.add_argument(f"--{fmt}", action="store_true", help=f"write the {fmt.upper()} output")
    p.add_argument("--kerf", metavar="LENGTH", help="laser kerf to compensate, e.g. '20 um'")
    p.add_argument("--mesh-size", metavar="LENGTH", default=None,
                   help="FE mesh size (default: a quarter of the beam width)")
    p.add_argument("--fillet-mesh-size", metavar="LENGTH", default=None,
                   help="FE mesh size at the fillets, graded to --mesh-size away from them "
                        "(default: uniform mesh)")
    p.add_argument("--layers", type=int, default=2, metavar="N",
                   help="3D mesh: element layers through the thickness, 1-16 (default 2)")
    p.add_argument("--layer-grading", type=float, default=1.0, metavar="RATIO",
                   help="3D mesh: thickest / thinnest layer, 1-100, thinnest at both "
                        "surfaces; needs --layers >= 3 (default 1: uniform)")
    add_quiet_argument(p)
    p.set_defaults(func=_export)


def _init(args: argparse.Namespace) -> int:
    design = flexure.preset(args.preset)
    path = Path(args.file)
    if path.exists() and not args.force:
        raise flexure.DesignError(f"{path} exists; use --force to overwrite it")
    flexure.save_design(design, path)
    print(f"wrote {path} (preset {args.preset}); edit it, then: flexure show {path}")
    return 0


def _show(args: argparse.Namespace) -> int:
    design = design_from_args(args)
    summary = flexure.summarize(design)
    if args.json:
        print(dump_json({"design": flexure.design_to_dict(design),
                         "material": design.material.as_dict(),
                         "derived": summary.as_dict()}))
        return 0
    tables = flexure.design_to_dict(design)
    print(f"{design.kind} pivot")
    for key, value in tables["pivot"].items():
        if key != "type":
            print(f"  {key:22s} {value}")
    print("material")
    m = design.material
    print(f"  {m.name}" + (f", {m.temper}" if m.temper else ""))
    print(f"  E = {m.youngs_modulus / 1e9:.4g} GPa, nu = {m.poissons_ratio:.3g}, "
          f"G = {m.shear_modulus / 1e9:.4g} GPa, rho = {m.density:.5g} kg/m^3")
    for label, value in (("yield", m.yield_strength), ("ultimate", m.ultimate_strength),
                         ("fatigue", m.fatigue_strength),
                         ("compressive yield", m.compressive_yield_strength)):
        print(f"  {label:22s} {'unknown' if value is None else f'{value / 1e6:.4g} MPa'}")
    print("derived")
    for label, text in summary.lines():
        print(f"  {label:22s} {text}")
    return 0


def _export(args: argparse.Namespace) -> int:
    design = design_from_args(args)
    if args.kerf is not None:
        import dataclasses

        design = dataclasses.replace(
            design, kerf=flexure.parse_quantity(args.kerf, "length", field="--kerf"))
    chosen = [f for f in EXPORT_FORMATS if getattr(args, f)] or list(EXPORT_FORMATS)
    mesh_size = (None if args.mesh_size is None
                 else flexure.parse_quantity(args.mesh_size, "length", field="--mesh-size"))
    fillet = (None if args.fillet_mesh_size is None
              else flexure.parse_quantity(args.fillet_mesh_size, "length",
                                          field="--fillet-mesh-size"))
    with progress_for(args) as progress:
        if progress is not None:
            progress(f"exporting {', '.join(chosen)}", 0, None)
        written = flexure.export(design, args.out, formats=chosen, mesh_size=mesh_size,
                                 layers=args.layers, layer_grading=args.layer_grading,
                                 fillet_mesh_size=fillet, refine_fillets=fillet is not None)
    for path in written:
        print(path)
    return 0


#: Sub-command -> the function adding its options and handler to its parser (see cli._app).
ARGUMENTS = {"init": _init_arguments, "show": _show_arguments, "export": _export_arguments}
