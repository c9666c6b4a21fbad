#!/usr/bin/env bash
# Reproduces a shipped model: generates its training data, trains it, and writes
# models/NAME.h5 with its record (models/NAME.md, models/NAME.training.csv).
#   scripts/train_model.sh dam_break_s31 | sloshing_s32 | solitary_wave_s33 | three_families [--data DIR] [--jobs N]
# The data go to data/NAME (or DIR); three_families trains on the three families' datasets
# together (data/dam_break_s31, data/sloshing_s32, data/solitary_wave_s33, or DIR/<family>).
# Both steps resume where they stopped when rerun.
set -euo pipefail
cd "$(dirname "$0")/.."
name=${1:-}; shift || true
data=""; jobs=$(nproc)
while [ $# -gt 0 ]; do
  case $1 in
    --data) data=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    *) echo "error: unknown option $1" >&2; exit 2 ;;
  esac
done
# The training options of each shipped model (chosen by measured test error: README).
case $name in
  dam_break_s31) options=(--epochs 20 --frame-stride 4 --target pressure); families=("$name") ;;
  sloshing_s32) options=(--epochs 8 --frame-stride 4 --target pressure); families=("$name") ;;
  solitary_wave_s33) options=(--epochs 8 --frame-stride 4 --target pressure); families=("$name") ;;
  three_families) options=(--epochs 8 --frame-stride 4 --target pressure --pressure-scale frame); families=(dam_break_s31 sloshing_s32 solitary_wave_s33) ;;
  *) echo "error: unknown model '$name' (expected dam_break_s31, sloshing_s32, solitary_wave_s33 or three_families)" >&2; exit 2 ;;
esac
./scripts/build.sh
isph=build/isph
data_options=(); generate_lines=()
for family in "${families[@]}"; do
  if [ ${#families[@]} -eq 1 ]; then dir=${data:-data/$family}
  elif [ -n "$data" ]; then dir=$data/$family
  else dir=data/$family; fi
  "$isph" generate "sweeps/$family.toml" --out "$dir" --jobs "$jobs"
  data_options+=(--data "$dir")
  generate_lines+=("\`$isph generate sweeps/$family.toml --out $dir --jobs N\`")
done
mkdir -p models
"$isph" train "${data_options[@]}" --out "models/$name.h5" "${options[@]}" --resume
{
  echo "# Model $name"
  echo
  echo "Reproduce: \`scripts/train_model.sh $name\` (generate, then train; both resumable)."
  echo
  for line in "${generate_lines[@]}"; do
    echo "- training data: $line (the spec states dx, cases and frames)"
  done
  echo "- training: \`$isph train ${data_options[*]} --out models/$name.h5 ${options[*]}\`"
  echo "- program version: $("$isph" --version)"
  echo "- training log: \`models/$name.training.csv\` (epoch, losses, test relative L2, persistence, learning rate, seconds)"
  echo
  echo "## \`isph model info models/$name.h5\`"
  echo
  echo '```'
  "$isph" model info "models/$name.h5"
  echo '```'
} > "models/$name.md.tmp"
mv "models/$name.md.tmp" "models/$name.md"
echo "wrote models/$name.h5, models/$name.md, models/$name.training.csv"
