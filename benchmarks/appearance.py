"""Appearance costs on the default face: baking (once per face) and the per-frame wrinkle weights.

Run: .venv/bin/python benchmarks/appearance.py   (prints figures; no pass/fail)
"""

from __future__ import annotations

import os
import time

import numpy as np

from facs_engine.appearance import WrinkleDriver, bake_color_map, bake_wrinkles, pack_atlas
from facs_engine.library import Library
from facs_engine.rig import Rig
from facs_engine.uv import skin_side, skin_uv, uv_domain


def best(fn, repeat: int = 3) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    lib = Library.load()
    rig = Rig(lib.face("default"), lib.action_units())
    app, mesh = rig.face.appearance, rig.mesh
    domain = uv_domain(mesh)
    t_uv = best(lambda: (skin_uv(mesh), skin_side(mesh)))
    t_color = best(lambda: bake_color_map(app, domain))
    t_wr = best(lambda: bake_wrinkles(app, domain), repeat=2)
    maps = bake_wrinkles(app, domain)
    t_atlas = best(lambda: pack_atlas(maps))
    atlas = pack_atlas(maps)
    driver = WrinkleDriver.compile(app, rig.action_units)
    frame = {"AU6": 0.8, "AU12": 1.0, "L14": 0.4}
    n = 2000
    t = time.perf_counter()
    for _ in range(n):
        driver.weights(frame)
    t_w = (time.perf_counter() - t) / n
    print(f"skin_uv + skin_side         {t_uv * 1e3:8.2f} ms")
    print(f"colour map bake            {t_color * 1e3:8.1f} ms  ({bake_color_map(app, domain).shape[1]}x{bake_color_map(app, domain).shape[0]})")
    print(f"wrinkle bake ({len(maps.tiles)} regions)  {t_wr * 1e3:8.1f} ms")
    print(f"atlas pack                 {t_atlas * 1e3:8.1f} ms  ({atlas.texels.shape[1]}x{atlas.texels.shape[0]} RGBA32F, "
          f"{atlas.texels.nbytes / 2**20:.1f} MiB)")
    print(f"per-frame weights          {t_w * 1e6:8.1f} us  ({len(driver.channels)} weights, {np.count_nonzero(driver.weights(frame))} non-zero)")


if __name__ == "__main__":
    main()
