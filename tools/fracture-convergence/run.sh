#!/usr/bin/env bash
# The r-z quick jet scene (scenes/co2-rz-quick.toml) run to END_US (default 200 us) at three
# spacings, in four variants of the rock: the regularised rock (rock.fracture = "crack-band", the
# default: crack band and Weibull flaws), the seed's plain HJC (rock.fracture = "hjc"), and the
# crack band with the kernel-gradient correction of the strain rate or with Monaghan's artificial
# stress (epsilon 0.3). Measures at the end: failed count and volume, fractured length, pit depth,
# and their change between the two finest spacings. Writes reports/rz-fracture-convergence/
# summary.csv and summary.md. Usage, from the repository root after `cargo build --release`:
#   [END_US=200] bash tools/fracture-convergence/run.sh [SPACINGS_MM...]   (default 1.0 0.5 0.25)
set -euo pipefail
bin=target/release/rockjet
scene=scenes/co2-rz-quick.toml
out=reports/rz-fracture-convergence
end_us=${END_US:-200}
read -r -a spacings <<<"${*:-1.0 0.5 0.25}"
variants=(crack-band hjc crack-band+gradient-correction crack-band+artificial-stress)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
csv="$out/summary.csv"
echo "variant,spacing_mm,wall_s,steps_per_s,time_us,failed_count,failed_volume_m3,fractured_length_mm,pit_depth_mm" >"$csv"
for variant in "${variants[@]}"; do
  fracture=${variant%%+*}
  case $variant in
    *+gradient-correction) numerics="gradient_correction = true" ;;
    *+artificial-stress) numerics="artificial_stress_epsilon = 0.3" ;;
    *) numerics="" ;;
  esac
  for dx in "${spacings[@]}"; do
    file="$work/$variant-$dx.toml"
    sed -e "s/^spacing_mm = .*/spacing_mm = $dx/" \
        -e "s/^end_time_us = .*/end_time_us = $end_us/" \
        -e "s/^\[rock\]$/[rock]\nfracture = \"$fracture\"/" "$scene" >"$file"
    printf '\n[numerics]\n%s\n' "$numerics" >>"$file"
    start=$(date +%s.%N)
    "$bin" run "$file" --out "$work/$variant-$dx" >/dev/null 2>"$work/$variant-$dx.log" ||
      { echo "run $variant at $dx mm failed:"; tail -n 3 "$work/$variant-$dx.log"; }
    wall=$(echo "$(date +%s.%N) - $start" | bc)
    rate=$(grep -o '[0-9.e+]* steps/s' "$work/$variant-$dx.log" | tail -n 1 | cut -d' ' -f1)
    # time_s,failed_count,failed_volume_m3,fractured_length_m,debris_count,pit_depth_m,...
    tail -n 1 "$work/$variant-$dx/time_series.csv" |
      awk -F, -v v="$variant" -v dx="$dx" -v w="$wall" -v r="${rate:-NaN}" \
        '{printf "%s,%s,%.1f,%s,%.1f,%d,%.6e,%.3f,%.3f\n", v, dx, w, r, $1*1e6, $2, $3, $4*1e3, $6*1e3}' >>"$csv"
  done
done
{
  echo "# r-z quick jet scene to $end_us us: fracture measures against the spacing"
  echo
  echo "Written by \`tools/fracture-convergence/run.sh\` ($(date -u +%Y-%m-%d), $(nproc) cores)."
  echo "Scene \`$scene\` (seed Table 1 jet EOS, 330 K, 60 MPa) with \`end_time_us = $end_us\` and"
  echo "the rock variant per row; measures at the end. The failed volume is the failed rings' own"
  echo "volume (time_series.csv's failed_volume_m3)."
  echo
  echo "| variant | spacing [mm] | wall [s] | failed count | failed volume [m^3] | fractured length [mm] | pit depth [mm] |"
  echo "|---|---|---|---|---|---|---|"
  tail -n +2 "$csv" | awk -F, '{printf "| %s | %s | %s | %s | %s | %s | %s |\n", $1, $2, $3, $6, $7, $8, $9}'
  echo
  echo "Change between the two finest spacings (finer over coarser, less 1):"
  echo
  for variant in "${variants[@]}"; do
    tail -n +2 "$csv" | awk -F, -v f="$variant" '$1 == f {v[n] = $7; l[n] = $8; d[n] = $9; n++}
      END {
        printf "- %s: failed volume %s, fractured length %s, pit depth %s\n", f,
          (v[n-2] > 0 ? sprintf("%+.0f %%", 100 * (v[n-1] / v[n-2] - 1)) : "n/a (none failed)"),
          (l[n-2] > 0 ? sprintf("%+.0f %%", 100 * (l[n-1] / l[n-2] - 1)) : "n/a"),
          (d[n-2] > 0 ? sprintf("%+.0f %%", 100 * (d[n-1] / d[n-2] - 1)) : "n/a (no pit)")
      }'
  done
} >"$out/summary.md"
cat "$out/summary.md"
