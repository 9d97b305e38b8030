#!/usr/bin/env bash
# Generates the shipped airfoil polars in configs/airfoils/ with XFOIL 6.99 (Debian's xfoil):
#   naca0012_re886k.pol   NACA 0012, viscous, Re = 886,000 (Halfman case, model.md §5)
#   naca8318_re107k.pol   NACA 8318, viscous, Re = 107,000, trips at 10 % chord (Fejtek & Nehera)
#   naca8306_inviscid.pol NACA 8306, inviscid (Fritz & Long)
#   naca8306_re60k.pol    NACA 8306, viscous, Re = 60,000, trips at 10 % chord (the default
#                         design: c = 76 mm at about 12 m/s, flight and flapping speed
#                         together; with free transition XFOIL's laminar bubbles make the
#                         table too ragged at this Re to derive dynamic stall from)
#   naca0012_inviscid.pol NACA 0012, inviscid (Neef & Hummel)
#   thin_airfoil.dat      thin-airfoil theory, c_l = 2 pi alpha (plain columns)
# and the Reynolds-number sets of the shipped airfoils, one polar per Re of 30k, 60k, 100k,
# 200k, 300k, 500k (NACA 8306: to 200k, see below; a wing's `airfoil:` list,
# configs/README.md), transition tripped at 10 %
# chord on both sides (free transition leaves XFOIL's laminar-bubble tables too ragged below
# Re 100k to derive dynamic stall from):
#   naca0012_re<N>k.pol, naca8306_re<N>k.pol (its 60k member is the default design's polar),
#   naca8318_re<N>k.pol
# Usage: scripts/make_polars.sh [OUTPUT_DIR]   (needs xfoil and gcc; installs xfoil if root)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$here/configs/airfoils}"
mkdir -p "$out"
if ! command -v xfoil >/dev/null; then
  [ "$(id -u)" = 0 ] && DEBIAN_FRONTEND=noninteractive apt-get install -y -q xfoil >/dev/null
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# Debian's xfoil traps floating-point exceptions and dies on SIGFPE: make the gfortran
# runtime's trap setter a no-op (see docs: xfoil headless).
echo 'void _gfortran_set_fpe(int v) { (void)v; }' > "$work/nofpe.c"
gcc -shared -fPIC -o "$work/nofpe.so" "$work/nofpe.c"

# polar NAME AIRFOIL RE(0 = inviscid) TRIP(empty = free) AMIN AMAX STEP [START]
# Sweeps from START (default 0) up to AMAX, then after a fresh start from START - STEP down to
# AMIN; XFOIL keeps the converged points. A sweep that has not ended after 10 minutes (XFOIL
# can loop without converging past stall) is stopped, keeping the points written so far.
polar() {
  local name=$1 foil=$2 re=$3 trip=$4 amin=$5 amax=$6 step=$7 start=${8:-0}
  local below
  below=$(awk -v s="$start" -v d="$step" 'BEGIN { print s - d }')
  rm -f "$work/$name"
  {
    printf 'PLOP\nG F\n\n%s\nPANE\nOPER\n' "$foil"
    [ "$re" != 0 ] && printf 'VISC %s\nITER 200\n' "$re"
    [ -n "$trip" ] && printf 'VPAR\nXTR %s %s\n\n' "$trip" "$trip"
    printf 'PACC\n%s\n\nASEQ %s %s %s\nINIT\nASEQ %s %s -%s\nPACC\n\nQUIT\n' \
      "$work/$name" "$start" "$amax" "$step" "$below" "$amin" "$step"
  } > "$work/cmd.txt"
  (cd "$work" && LD_PRELOAD="$work/nofpe.so" timeout 600 xfoil < cmd.txt > "$work/$name.log" 2>&1) || true
  [ -s "$work/$name" ] || { echo "xfoil wrote no polar for $name (see log)"; cat "$work/$name.log" | tail -20; exit 1; }
  cp "$work/$name" "$out/$name"
  echo "wrote $out/$name ($(grep -cE '^ *-?[0-9]' "$work/$name") rows)"
}

polar naca0012_re886k.pol "NACA 0012" 886000 "" -20 20 0.5
polar naca8318_re107k.pol "NACA 8318" 107000 0.1 -15 20 0.5
polar naca8306_inviscid.pol "NACA 8306" 0 "" -20 20 0.5
polar naca8306_re60k.pol "NACA 8306" 60000 0.1 -20 25 0.5
polar naca0012_inviscid.pol "NACA 0012" 0 "" -20 20 0.5

# NACA 8306 stops at Re 200k: at 300k and 500k XFOIL's lower-surface boundary layer does not
# converge near the leading edge of this thin, highly cambered section (7 and 15 points of
# -4 .. -1 and -11.5 .. -4.5 deg). At 100k and above it does not converge at 0 deg from a fresh
# start either; from -4 deg it does.
for re in 30 60 100 200 300 500; do
  polar "naca0012_re${re}k.pol" "NACA 0012" "${re}000" 0.1 -20 20 0.5
  case $re in
    30|100|200) polar "naca8306_re${re}k.pol" "NACA 8306" "${re}000" 0.1 -20 25 0.5 -4 ;;
  esac
  polar "naca8318_re${re}k.pol" "NACA 8318" "${re}000" 0.1 -15 20 0.5
done

{
  echo "# Thin-airfoil theory: c_l = 2 pi alpha, c_d = 0, c_m(c/4) = 0 (Anderson, Fundamentals of Aerodynamics, sec. 4.8)."
  echo "# alpha_deg cl cd cm"
  for a in $(seq -30 5 30); do
    awk -v a="$a" 'BEGIN { printf "%g %.10f 0 0\n", a, 2 * 3.141592653589793 * (a * 3.141592653589793 / 180) }'
  done
} > "$out/thin_airfoil.dat"
echo "wrote $out/thin_airfoil.dat"
