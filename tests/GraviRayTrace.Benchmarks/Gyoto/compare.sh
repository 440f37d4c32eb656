#!/usr/bin/env bash
# Times GYOTO 1.4.4 (Debian's gyoto-bin) and graviray on the same scene in one run: spin 0.9, r0 = 1000,
# inclination 80, disc 0..20, 256 x 256 rays over +-12 M, on one and on two threads; graviray at the render
# tolerance of such a picture and at 1e-9, one ray at a time and in packets.
# Usage: tests/GraviRayTrace.Benchmarks/Gyoto/compare.sh   (needs: apt-get install gyoto-bin)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
n=256
rays=$((n * n))

command -v gyoto >/dev/null || { echo "gyoto not found: apt-get install gyoto-bin" >&2; exit 2; }
dotnet build "$root/src/GraviRayTrace.Cli" -c Release -v q -nologo >/dev/null
graviray="$root/src/GraviRayTrace.Cli/bin/Release/net10.0/graviray.dll"

# The same pixel centres as GYOTO's screen: alpha, beta = -12 + 24 (i + 1/2) / n.
awk -v n="$n" 'BEGIN { for (j = 0; j < n; j++) for (i = 0; i < n; i++) {
  a = -12 + 24 * (i + 0.5) / n; b = -12 + 24 * (j + 0.5) / n;
  printf "{\"id\":%d,\"spin\":0.9,\"distance\":1000,\"inclination\":80,\"alpha\":%.17g,\"beta\":%.17g,\"discInner\":0,\"discOuter\":20}\n", j * n + i, a, b } }' > "$work/rays.jsonl"

seconds() { local start end; start=$(date +%s%N); "$@" >/dev/null 2>&1; end=$(date +%s%N); awk -v d="$((end - start))" 'BEGIN { printf "%.2f", d / 1e9 }'; }
row() { printf '| %-58s | %7s | %8.2f | %10.0f |\n' "$1" "$2" "$3" "$(awk -v r="$rays" -v s="$3" 'BEGIN { print r / s }')"; }

# The render tolerance of a picture with these pixels (Rendering/PictureTolerance: a tenth of a pixel's angle over the
# measured amplification 40; a pixel here is 24 M / 256 seen from r0 = 1000 M).
picture=$(awk -v n="$n" 'BEGIN { printf "%.2g", 0.1 * (24 / 1000 / n) / 40 }')
echo "machine:$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2), $(nproc) cores; $(gyoto --version 2>&1 | head -1)"
echo
echo "| program and settings                                       | threads | time (s) | rays per s |"
echo "|------------------------------------------------------------|---------|----------|------------|"
for tol in "$picture" 1e-9; do
  for packets in off auto; do
    for t in 1 2; do
      s=$(seconds dotnet "$graviray" trace --input "$work/rays.jsonl" --tolerance "$tol" --packets "$packets" --threads "$t")
      row "graviray trace --tolerance $tol --packets $packets" "$t" "$s"
    done
  done
done
for rmax in 100 1000; do
  sed "s|RMAX|$rmax|" "$here/scene-kerr09-i80.xml" > "$work/scene-$rmax.xml"
  for t in 1 2; do
    s=$(seconds gyoto -T"$t" -s "$work/scene-$rmax.xml" "!$work/gyoto-$rmax-$t.fits")
    row "GYOTO 1.4.4, its defaults, RMax $rmax" "$t" "$s"
  done
done

# Accuracy of each against graviray at tolerance 1e-12 (which agrees with ../shared/reference to ~1e-12).
dotnet "$graviray" trace --input "$work/rays.jsonl" --tolerance 1e-12 > "$work/reference.jsonl" 2>/dev/null
gyoto -T2 -s --impact-coords "$work/scene-1000.xml" "!$work/gyoto-impact.fits" >/dev/null 2>&1
echo
echo "GYOTO (defaults, RMax 1000):"
python3 "$here/gyoto_accuracy.py" "$work/gyoto-impact.fits" "$work/reference.jsonl" "$n"
for tol in "$picture" 1e-9; do
  dotnet "$graviray" trace --input "$work/rays.jsonl" --tolerance "$tol" > "$work/ours-$tol.jsonl" 2>/dev/null
  python3 - "$work/ours-$tol.jsonl" "$work/reference.jsonl" "$tol" <<'PY'
import json, sys
ours = [json.loads(l) for l in open(sys.argv[1])]
ref = [json.loads(l) for l in open(sys.argv[2])]
errors = sorted(abs(o["r"] - r["r"]) / r["r"] for o, r in zip(ours, ref) if o["outcome"] == r["outcome"] == "disc")
wrong = sum(o["outcome"] != r["outcome"] for o, r in zip(ours, ref))
print("graviray --tolerance %s: disc radius error median %.1e, 99th percentile %.1e, max %.1e; outcomes differing: %d"
      % (sys.argv[3], errors[len(errors) // 2], errors[int(len(errors) * 0.99)], errors[-1], wrong))
PY
done
