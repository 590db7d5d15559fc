#!/usr/bin/env bash
# tools/sonine_disks.py: Boltzmann's eta and kappa of hard disks, Sonine order by order.
# - Order 1 must be the closed forms eta0 = (1/(2 sigma)) sqrt(m T/pi) and
#   kappa0 = (2/sigma) sqrt(T/(pi m)) (D. M. Gass, J. Chem. Phys. 54, 1898 (1971)): the script
#   computes them from its bracket integrals, so this checks the collision kernel, the
#   quadrature and every constant.
# - Each order can only raise the coefficient (the variational principle of Chapman-Enskog).
# - The same brackets by Monte Carlo (--monte-carlo, 2e7 pairs) in 3D give Chapman &
#   Cowling's second approximations for hard spheres, 1 + 3/202 (eta) and 1 + 1/44 (kappa),
#   and in 2D order 2 of the quadrature. Tolerance 2e-3: six times the scatter of 8 seeds at
#   2e7 pairs (2.6e-4 for eta, 3.5e-4 for kappa, 2026-12-17); the corrections are 0.015-0.027.
# - tools/md_transport.py's converged factors (SONINE) lie above order 4 and within 3e-4 of it
#   (order 8 is 6e-5 and 1.5e-4 above order 4).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
/usr/bin/python3 "$root/tools/sonine_disks.py" --orders 4 --json "$out/s.json" > "$out/log" ||
  { echo "FAIL: sonine_disks.py: $(cat "$out/log")"; exit 1; }
/usr/bin/python3 - "$out/s.json" "$root/tools" <<'PY'
import json, sys
rows = json.load(open(sys.argv[1]))
sys.path.insert(0, sys.argv[2])
from md_transport import SONINE
for key, name in (("eta_over_eta0", "eta"), ("kappa_over_kappa0", "kappa")):
    v = [r[key] for r in rows]
    assert abs(v[0] - 1.0) < 1e-12, (name, "order 1", v[0])
    assert all(b > a for a, b in zip(v, v[1:])), (name, "not increasing", v)
    assert 1.01 < v[1] < 1.04, (name, "order 2", v[1])
    assert v[-1] < SONINE[name] < v[-1] + 3e-4, (name, v[-1], SONINE[name])
print("ok:", rows)
PY
/usr/bin/python3 "$root/tools/sonine_disks.py" --monte-carlo 2e7 --json "$out/mc.json" > "$out/mclog" ||
  { echo "FAIL: sonine_disks.py --monte-carlo: $(cat "$out/mclog")"; exit 1; }
/usr/bin/python3 - "$out/mc.json" "$out/s.json" <<'PY'
import json, sys
mc, rows = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
checks = [("3D eta", mc["3"]["eta"], 1 + 3 / 202), ("3D kappa", mc["3"]["kappa"], 1 + 1 / 44),
          ("2D eta", mc["2"]["eta"], rows[1]["eta_over_eta0"]),
          ("2D kappa", mc["2"]["kappa"], rows[1]["kappa_over_kappa0"])]
for name, got, want in checks:
    assert abs(got - want) < 2e-3, (name, got, want)
print("ok:", checks)
PY
