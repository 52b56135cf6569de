"""The walking env's optimum (docs/walk.md), certified by the LP oracle over the period.

For each beta: ``walk_optimum`` (the closed form ``(3 beta - 1)/4`` at period ``3 - beta``
in the default geometry) next to the oracle's best regular creeping gait
(``best_creeping_gait`` with its duality certificate) at periods T on a grid up to and
beyond ``3 - beta``, in the env's units (``T * margin``).

Run: ``python results/walk/optimum.py > results/walk/optimum.json``.
"""

from __future__ import annotations

import json

import numpy as np

from creep_env.envs.walk import walk_optimum
from creep_env.geometry import LegGeometry
from creep_env.oracle import best_creeping_gait


def main() -> None:
    geo = LegGeometry.default(4)
    out = []
    for beta in (0.8, 0.85, 0.9, 0.95, 0.99):
        best = walk_optimum(beta, geo)
        assert best is not None
        margin, t_max = best
        swing = 1.0 - beta
        rows = []
        for period in [*np.linspace(4 * swing, t_max, 6)[1:], t_max + 0.01]:
            b = 1.0 - swing / period
            res = best_creeping_gait(4, b, geo.scaled(1.0 / period))
            rows.append(
                {
                    "period": float(period),
                    "duty_factor": b,
                    "status": res.status,
                    "sequence": res.sequence if res.status == "optimal" else None,
                    "absolute_margin": None if res.margin is None else res.margin * period,
                    "bound": period / 4 - swing,
                    "certificate_ok": res.certificate_ok(),
                }
            )
        out.append({"beta": beta, "optimum": margin, "period": t_max, "oracle": rows})
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
