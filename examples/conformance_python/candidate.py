#!/usr/bin/env python3
"""An independent NumPy candidate for magbed's conformance suites (stages voidage and
fluid_forces).

    python3 candidate.py SUITE OUT [--wrong drop-voidage-factor]

For every SUITE/<case>/<stage>/input/ whose stage is implemented, writes the stage's
outputs to OUT/<case>/<stage>/<name>.npy (float64, C order); other stages are skipped
and listed.
"""

import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import forces  # noqa: E402
import voidage  # noqa: E402

WRONG = ("drop-voidage-factor",)


def load(folder, name):
    return np.load(os.path.join(folder, name + ".npy")).astype(np.float64)


def run_voidage(p, inp, wrong):
    return {"eps": voidage.voidage_field(p, load(inp, "positions"))}


def run_fluid_forces(p, inp, wrong):
    eps = load(inp, "voidage").reshape(-1)
    vec = lambda n: load(inp, n).reshape(-1, 3)  # noqa: E731
    d, l, t = forces.fluid_forces(
        p, eps, vec("fluid_velocity"), vec("fluid_vorticity"), vec("velocities"), vec("spins"),
        voidage_factor=(wrong != "drop-voidage-factor"),
    )
    return {"drag": d, "lift": l, "torque": t}


STAGES = {"voidage": run_voidage, "fluid_forces": run_fluid_forces}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("suite")
    ap.add_argument("out")
    ap.add_argument("--wrong", choices=WRONG, help="a deliberately wrong variant")
    args = ap.parse_args(argv)

    done, skipped = [], []
    for case in sorted(os.listdir(args.suite)):
        case_dir = os.path.join(args.suite, case)
        if not os.path.isdir(case_dir):
            continue
        for stage in sorted(os.listdir(case_dir)):
            inp = os.path.join(case_dir, stage, "input")
            if not os.path.isdir(inp):
                continue
            if stage not in STAGES:
                skipped.append(f"{case}/{stage}")
                continue
            with open(os.path.join(inp, "parameters.json")) as f:
                p = json.load(f)
            outputs = STAGES[stage](p, inp, args.wrong)
            out_dir = os.path.join(args.out, case, stage)
            os.makedirs(out_dir, exist_ok=True)
            for name, a in outputs.items():
                np.save(os.path.join(out_dir, name + ".npy"),
                        np.ascontiguousarray(a, dtype="<f8"))
            done.append(f"{case}/{stage}")
    for s in done:
        print(f"wrote   {s}")
    for s in skipped:
        print(f"skipped {s} (stage not implemented)")
    if args.wrong:
        print(f"wrong variant: {args.wrong}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
