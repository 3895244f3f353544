#!/usr/bin/env python3
"""Checks the candidate's single-bead formulas and the sphere-box volume against
`magbed oracle eval`, printing the largest relative difference of each group.

    python3 selfcheck.py [--magbed PATH]

PATH defaults to $MAGBED, else `magbed` on the PATH.
"""

import argparse
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import forces  # noqa: E402
import spherebox  # noqa: E402

RHO, MU = 997.0, 0.000894
D_P = 2.63e-3


def oracle(magbed, calls):
    """Evaluates a list of (fn, args) by one `magbed oracle eval`; returns the "ok" objects."""
    lines = "".join(json.dumps({"fn": f, "args": a}) + "\n" for f, a in calls)
    out = subprocess.run([magbed, "oracle", "eval"], input=lines, capture_output=True,
                         text=True, check=True).stdout.splitlines()
    res = [json.loads(s) for s in out]
    for (f, a), r in zip(calls, res):
        if "ok" not in r:
            raise RuntimeError(f"{f} {a}: {r}")
    return [r["ok"] for r in res]


def rel(mine, ref, scale=None):
    mine, ref = np.asarray(mine, float), np.asarray(ref, float)
    s = np.max(np.abs(ref)) if scale is None else scale
    return float(np.max(np.abs(mine - ref)) / s) if s > 0 else float(np.max(np.abs(mine)))


def check_sphere_box(magbed):
    r = 1.0
    cases = {
        "inside (no plane)": ([0.5, 0.5, 0.5], [-2, -2, -2], [3, 3, 3]),
        "one plane": ([0.3, 0.0, 0.0], [0, -2, -2], [2, 2, 2]),
        "two planes": ([0.3, -0.45, 0.0], [0, 0, -2], [2, 2, 2]),
        "three planes": ([0.3, -0.45, 0.6], [0, 0, 0], [2, 2, 2]),
        "corner, centre outside": ([-0.4, -0.3, -0.2], [0, 0, 0], [2, 2, 2]),
        "centre on the corner": ([0, 0, 0], [0, 0, 0], [2, 2, 2]),
        "two parallel planes": ([0.1, 0.0, 0.0], [-0.35, -2, -2], [0.5, 2, 2]),
        "small box inside": ([0.0, 0.0, 0.0], [-0.2, 0.1, -0.5], [0.3, 0.4, 0.1]),
        "near tangent": ([0.0, 0.0, 0.0], [0.57, 0.57, 0.57], [2, 2, 2]),
    }
    calls = [("voidage.sphere_box_volume", {"center": c, "radius": r, "lo": lo, "hi": hi})
             for c, lo, hi in cases.values()]
    ref = [o["volume"] for o in oracle(magbed, calls)]
    ball = 4.0 / 3.0 * math.pi * r ** 3
    worst = 0.0
    for (name, (c, lo, hi)), v in zip(cases.items(), ref):
        mine = spherebox.box_volume(c, r, lo, hi)
        d = abs(mine - v) / ball
        worst = max(worst, d)
        print(f"  sphere-box {name:24s} {mine:.16e} vs {v:.16e}  diff/V_ball {d:.2e}")
    # the cells of random spheres on a grid, one oracle call per interior cell touched
    rng = np.random.default_rng(7)
    width, radius = np.array([2.0e-3, 2.5e-3, 1.5e-3]), 1.315e-3
    calls, mine = [], []
    for _ in range(6):
        c = rng.uniform(3e-3, 9e-3, 3)
        solid = np.zeros((8, 8, 8))
        spherebox.add_sphere(solid, c, radius, width)
        for idx in np.argwhere(solid != 0.0):
            lo = idx * width
            calls.append(("voidage.sphere_box_volume",
                          {"center": c.tolist(), "radius": radius, "lo": lo.tolist(),
                           "hi": (lo + width).tolist()}))
            mine.append(solid[tuple(idx)])
    ref = [o["volume"] for o in oracle(magbed, calls)]
    d = rel(mine, ref, 4.0 / 3.0 * math.pi * radius ** 3)
    print(f"  sphere-box grid cells ({len(calls)} cells of 6 spheres): max diff/V_ball {d:.2e}")
    return max(worst, d)


def random_inputs(n, seed):
    rng = np.random.default_rng(seed)
    return dict(
        eps=rng.uniform(0.45, 1.0, n),
        u=rng.normal(0, 0.05, (n, 3)),
        v=rng.normal(0, 0.02, (n, 3)),
        curl=rng.normal(0, 3.0, (n, 3)) * rng.choice([0.3, 1, 10], (n, 1)),
        omega=rng.normal(0, 20.0, (n, 3)) * rng.choice([0.01, 1, 30], (n, 1)),
    )


def check_forces(magbed):
    x = random_inputs(40, 3)
    n = len(x["eps"])
    out = {}

    # drag, with and without the factor
    for factor in (1.0, 0.83):
        calls = [("drag.force", {"eps": x["eps"][i], "rho_f": RHO, "mu_f": MU, "d_p": D_P,
                                 "u": x["u"][i].tolist(), "v": x["v"][i].tolist(),
                                 "correction": factor}) for i in range(n)]
        ref = np.array([o["force"] for o in oracle(magbed, calls)])
        mine = forces.drag(x["eps"], x["u"], x["v"], RHO, MU, D_P, factor)
        out[f"drag (factor {factor})"] = max(rel(mine[i], ref[i]) for i in range(n))

    # Saffman and Mei's factor, and their product where Lambda is in range
    calls = [("lift.saffman", {"d_p": D_P, "mu_f": MU, "rho_f": RHO, "u": x["u"][i].tolist(),
                               "v": x["v"][i].tolist(), "curl_u": x["curl"][i].tolist()})
             for i in range(n)]
    ref_s = np.array([o["force"] for o in oracle(magbed, calls)])
    mine_s = forces.saffman(x["u"], x["v"], x["curl"], RHO, MU, D_P)
    out["Saffman F_SL,0"] = max(rel(mine_s[i], ref_s[i]) for i in range(n))
    lam = forces.shear_parameter(x["curl"], x["u"], x["v"], D_P)
    omega_r = forces.relative_spin(x["omega"], x["curl"])
    re_w = forces.rotation_reynolds(np.linalg.norm(omega_r, axis=1), RHO, MU, D_P)
    inside = np.flatnonzero((lam > 0.005) & (lam < 0.4))
    calls = [("lift.mei_factor", {"lambda": lam[i], "re_omega": re_w[i]}) for i in inside]
    ref_f = np.array([o["factor"] for o in oracle(magbed, calls)])
    n_hi = int(np.sum(re_w[inside] > 40.0))
    out[f"Mei factor ({len(inside) - n_hi} Re_w<=40, {n_hi} >40)"] = rel(forces.mei_factor(lam[inside], re_w[inside]),
                                                      ref_f) if len(inside) else 0.0
    mine_sm = forces.saffman_mei(x["u"], x["v"], x["curl"], x["omega"], RHO, MU, D_P)
    ref_sm = np.zeros_like(mine_sm)
    ref_sm[inside] = ref_s[inside] * ref_f[:, None]
    out["Saffman-Mei (0 outside range)"] = max(
        rel(mine_sm[i], ref_sm[i]) if np.any(ref_sm[i]) else float(np.max(np.abs(mine_sm[i])))
        for i in range(n))

    # Magnus
    calls = [("lift.magnus", {"rho_f": RHO, "d_p": D_P, "u": x["u"][i].tolist(),
                              "v": x["v"][i].tolist(), "omega_r": omega_r[i].tolist()})
             for i in range(n)]
    ref = np.array([o["force"] for o in oracle(magbed, calls)])
    mine = forces.magnus(x["u"], x["v"], omega_r, RHO, D_P)
    out["Magnus"] = max(rel(mine[i], ref[i]) for i in range(n))

    # torque, the law picked by Re_omega (Dennis past 1000 is not served by the oracle)
    served = np.flatnonzero(re_w <= 1000.0)
    calls = [("torque.viscous", {"model": "low-re" if re_w[i] < 20 else "dennis", "mu_f": MU,
                                 "rho_f": RHO, "d_p": D_P, "omega_r": omega_r[i].tolist()})
             for i in served]
    ref = np.array([o["torque"] for o in oracle(magbed, calls)])
    mine = forces.viscous_torque(omega_r, RHO, MU, D_P)[served]
    n_low = int(np.sum(re_w[served] < 20))
    out[f"torque ({n_low} low-re, {len(served) - n_low} Dennis)"] = max(
        rel(mine[k], ref[k]) for k in range(len(served)))
    for k, d in out.items():
        print(f"  {k:36s} max rel diff {d:.2e}")
    return max(out.values())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--magbed", default=os.environ.get("MAGBED") or shutil.which("magbed"))
    a = ap.parse_args()
    if not a.magbed:
        sys.exit("no magbed binary: pass --magbed PATH or set MAGBED")
    v = check_sphere_box(a.magbed)
    f = check_forces(a.magbed)
    print(f"max: sphere-box {v:.2e} (relative to the ball), forces {f:.2e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
