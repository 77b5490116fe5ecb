#!/usr/bin/env bash
# Issue 5's targets for a Table 2 case, checked on the driver's summary.json: omega within 5 % of
# the linear two-phase theory at the bed's measured height and voidage (SPEC §12.3: "expect
# agreement within about 5 %") and of the paper's CFD-DEM omega; the speed of sound within 3 % of
# eq. 2 at the bed's voidage, from omega and the fitted tau (analysis::speed_from_damped_frequency:
# drag damping puts the damped omega below u_s k, by ~5 % at omega tau ~ 3, so the paper's
# 2 omega h / pi is printed beside it but not held to 3 %); the impedance P0/Up0 within 15 % of
# rho_m u_s (SPEC §12.3).
# Usage: scripts/check_sound_wave_case.sh CASE DRIVER OUT_DIR [driver options...]
#          runs `DRIVER --case CASE --out OUT_DIR [options]` first (restarting from
#          OUT_DIR/settled_state.bin when it exists), then checks OUT_DIR/summary.json;
#        scripts/check_sound_wave_case.sh CASE --summary SUMMARY.json   checks an existing run.
# Cases 1-4 need 1-5 h on 2 cores (docs/sound-wave-bed.md); ctest runs case 1 under the label
# "long" (ctest -L long -R case1), which the default test run leaves out.
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: $0 CASE DRIVER OUT_DIR [options] | $0 CASE --summary FILE" >&2; exit 2; }
case_name=$1
if [ "$2" = "--summary" ]; then
  summary=$3
else
  driver=$2 out=$3
  shift 3
  restart=()
  [ -s "$out/settled_state.bin" ] && restart=(--restart "$out/settled_state.bin")
  "$driver" --case "$case_name" --out "$out" "${restart[@]}" "$@"
  summary=$out/summary.json
fi
py=$(command -v python3 || true)
[ -n "$py" ] || { echo "check_sound_wave_case.sh: needs python3 (json only)" >&2; exit 2; }
"$py" - "$case_name" "$summary" <<'EOF'
import json, sys
case, path = sys.argv[1], sys.argv[2]
s = json.load(open(path))
paper_omega = {"1": 640.5, "2": 339.6, "3": 222.4, "4": 167.1}  # Table 3 (SPEC §12.3)
omega = s["omega_rad_s"]
theory = s["linear_theory"]["omega_rad_s"]
us = s["speed_of_sound_m_s"]
eq2 = us["theory_eq2"]
checks = [
    ("omega vs linear theory", omega, theory, 0.05),
    ("u_s from omega and tau vs eq. 2", us["from_omega_and_tau_measured_height"], eq2, 0.03),
    ("impedance P0/Up0 over rho_m u_s", s["impedance_ratio"], 1.0, 0.15),
]
if case in paper_omega:
    checks.insert(1, ("omega vs the paper's CFD-DEM", omega, paper_omega[case], 0.05))
print(f"case {case}: {s['particles']} particles, h {s['bed_height_measured_m']:.4f} m, eps {s['voidage']:.4f}, "
      f"tau {s['tau_s'] * 1e3:.2f} ms (theory {s['linear_theory']['damping_time_s'] * 1e3:.2f}), "
      f"dp/W {s['fluidized']['pressure_drop_over_weight']:.3f}, {s['wall_seconds']:.0f} s wall")
print(f"  reported, not held: u_s = 2 omega h / pi {us['from_omega_measured_height']:.2f} m/s "
      f"({us['from_omega_measured_height'] / eq2 - 1:+.1%} vs eq. 2 {eq2:.2f})")
failed = 0
for name, value, target, tol in checks:
    dev = value / target - 1
    ok = abs(dev) <= tol
    failed += not ok
    print(f"  {'ok  ' if ok else 'FAIL'} {name}: {value:.4g} vs {target:.4g} ({dev:+.1%}, allowed {tol:.0%})")
sys.exit(1 if failed else 0)
EOF
