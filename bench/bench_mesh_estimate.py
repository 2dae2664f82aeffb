"""The mesh estimate before meshing against its upper bound (issue 13).

Run: ``python bench/bench_mesh_estimate.py``.

For the presets at their default mesh size with fillet elements of 20-1 um:
:func:`flexure.geometry.estimate_mesh` (polygon offsets of the arcs) and
:func:`flexure.geometry.mesh_bound` (the arcs' lengths only), their triangle counts, the
ratio bound / estimate, and the best time of 5 calls each (the estimate's cache cleared
before each call).
"""

from __future__ import annotations

import time

import flexure
from flexure import geometry
from flexure.design._summary import outline
from flexure.geometry import _estimate
from flexure.io._export import default_mesh_size, fillet_refinement


def _best(fun, clear=None):  # type: ignore[no-untyped-def]
    best = float("inf")
    for _ in range(5):
        if clear is not None:
            clear()
        t = time.perf_counter()
        out = fun()
        best = min(best, time.perf_counter() - t)
    return out, best


def main() -> None:
    print("design                 fillet um  estimate  bound     ratio  estimate ms  bound ms")
    for name in flexure.PRESETS:
        d = flexure.preset(name)
        sheet = outline(d)
        h = default_mesh_size(d)
        for edge in (20e-6, 10e-6, 5e-6, 2.5e-6, 1e-6):
            arc, radius = fillet_refinement(d, h, edge, True)
            kw = {"arc_edge": arc, "arc_radius_max": radius}
            est, t_est = _best(lambda s=sheet, h=h, kw=kw: geometry.estimate_mesh(s, h, **kw),
                               _estimate._estimate_mesh.cache_clear)
            bnd, t_bnd = _best(lambda s=sheet, h=h, kw=kw: geometry.mesh_bound(s, h, **kw))
            print(f"{name:22s} {edge * 1e6:9.3g}  {est.triangles:8d}  {bnd.triangles:8d}  "
                  f"{bnd.triangles / est.triangles:5.2f}  {t_est * 1e3:11.1f}  "
                  f"{t_bnd * 1e3:8.2f}")


if __name__ == "__main__":
    main()
