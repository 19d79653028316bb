#!/bin/bash
# gbm2d against a peer engine, measured in the same run on the same machine (issue 32: per-step
# targets are ratios, not absolute rates). The peer is LAMMPS `bond_style bpm/rotational`
# (breakable bonds with normal, shear and bending springs) on the shared 10,000-disc bonded
# specimen of the peer-bench decks (20,098 bonds, 500 untimed and 4,000 timed pre-peak steps);
# gbm2d runs its own 10,000-ball bonded GBM bench (`gbm2d bench --balls 10000`). Both are timed
# at 1 and 2 threads (MPI ranks for LAMMPS), alternating, and the script prints both rates in
# M contact-steps/s and their ratio. The specimens are the same size and bond count, not the
# same bonds: gbm2d's carries flat joints and smooth joints, the peer's one bond law.
#
# usage: benches/peer.sh [DECKS_DIR]      (default: ../shared/peer-bench; needs python3-venv)
# env:   LMP_VENV (default $HOME/.cache/gbm2d-lammps: created with the PyPI wheels `lammps`,
#        `mpich`, `numpy`, `scipy` on first use), GBM2D (default the release binary under
#        $CARGO_TARGET_DIR), THREADS (default "1 2"). Run it alone on the machine.
set -euo pipefail
decks=$(realpath "${1:-../shared/peer-bench}")
venv=${LMP_VENV:-$HOME/.cache/gbm2d-lammps}
gbm2d=${GBM2D:-${CARGO_TARGET_DIR:-$HOME/.cache/gbm2d-target}/release/gbm2d}
[ -x "$gbm2d" ] || { echo "no gbm2d binary at $gbm2d: cargo build --release" >&2; exit 2; }
[ -f "$decks/in.ucs2d_bpm.lmp" ] || { echo "no peer decks in $decks" >&2; exit 2; }
if [ ! -x "$venv/bin/lmp" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q lammps mpich numpy scipy
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cache="${GBM2D_BENCH_CACHE:-$HOME/.cache/gbm2d-peer-bench}"
(cd "$work" && "$venv/bin/python" "$decks/mk_lammps_data.py" "$decks/pack2d_10000.txt" ucs2d_10000 >/dev/null)
bonds=$(awk '/ bonds$/ {print $1; exit}' "$work/ucs2d_10000_bpm.data")
steps=4000
echo "threads,gbm2d_M_contact_steps_per_s,lammps_bpm_M_contact_steps_per_s,ratio"
for n in ${THREADS:-1 2}; do
  LD_LIBRARY_PATH="$venv/lib" "$venv/bin/mpirun" -np "$n" "$venv/bin/lmp" -log none \
    -var data "$work/ucs2d_10000_bpm.data" -var nwarm 500 -var nsteps "$steps" \
    -in "$decks/in.ucs2d_bpm.lmp" > "$work/lmp_$n.log"
  loop=$(awk '/^Loop time of/ {t = $4} END {print t}' "$work/lmp_$n.log")
  peer=$(awk -v b="$bonds" -v s="$steps" -v t="$loop" 'BEGIN {printf "%.2f", b * s / t * 1e-6}')
  ours=$("$gbm2d" --jobs "$n" --quiet --cache-dir "$cache" bench --balls 10000 --json |
    "$venv/bin/python" -c 'import json, sys; print("%.2f" % (json.load(sys.stdin)["contact_steps_per_s"] * 1e-6))')
  awk -v n="$n" -v a="$ours" -v b="$peer" 'BEGIN {printf "%s,%s,%s,%.2f\n", n, a, b, a / b}'
done
