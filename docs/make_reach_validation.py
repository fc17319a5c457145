"""Writes ``out/validation/reach7/objects.yaml``: validation objects at the edges of the
arm's reach, placed as ``examples/reach/objects.yaml`` places its (test) objects.

The objects are the generated validation sets' (``out/validation/upright7``, tall bodies,
and ``out/validation/handled7``, handled and lidded ones; make them first, see
``docs/results.md``), every fourth of each, so that nothing here is chosen on the reach
set the issue measures. The same three kinds of place (``examples/reach/objects.yaml``
says why each is hard): ``limit`` near the reach limit, ``behind`` at the table centre
turned so that a handle points away from the base, ``near`` close to the base.

    python docs/make_reach_validation.py
    partgrasp evaluate --objects out/validation/reach7/objects.yaml --robot arm ...
"""

from __future__ import annotations

import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "out" / "validation" / "reach7" / "objects.yaml"
SETS = {"upright7": ("limit", "near"), "handled7": ("behind", "near")}
#: x, y (m) and yaw (deg) in W of each kind of place, in turn (the evaluation adds its
#: +-4 cm and +-15 deg).
PLACES = {"limit": [(0.0, 0.16, 0), (0.10, 0.14, 0), (-0.10, 0.15, 0), (0.05, 0.17, 0)],
          "behind": [(0.0, 0.0, 90), (0.0, -0.05, 90), (0.0, 0.05, 90), (0.05, 0.0, 90)],
          "near": [(0.0, -0.20, 0), (-0.08, -0.20, 0), (0.08, -0.18, 0), (0.05, -0.19, 0)]}


def main() -> int:
    objects, used = [], {k: 0 for k in PLACES}
    for name, kinds in SETS.items():
        path = ROOT / "out" / "validation" / name / "objects.yaml"
        if not path.is_file():
            print(f"{path}: not found (make the validation set first: docs/results.md)",
                  file=sys.stderr)
            return 2
        for i, o in enumerate(yaml.safe_load(path.read_text())["objects"][::4]):
            kind = kinds[i % len(kinds)]
            x, y, yaw = PLACES[kind][used[kind] % len(PLACES[kind])]
            used[kind] += 1
            objects.append({"name": f"{o['name']}_{kind}", "model": f"../{name}/{o['model']}",
                            "rest_rpy_deg": o.get("rest_rpy_deg", [0, 0, 0]), "group": kind,
                            "place": [x, y, yaw]})
    OUT.parent.mkdir(parents=True, exist_ok=True)
    head = ("# Validation objects at the edges of the arm's reach "
            "(docs/make_reach_validation.py). Model paths are relative to this file.\n")
    OUT.write_text(head + yaml.safe_dump({"objects": objects}, sort_keys=False))
    print(f"{OUT}: {len(objects)} objects "
          f"({', '.join(f'{k} {n}' for k, n in used.items())})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
