#!/usr/bin/env bash
# Each bad input gives exit code 2, a message naming the problem, and no output directory.
set -u
isph=$1; cases=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
base="$cases/dam_break_martin_moyce.toml"
failures=0
expect() {  # expect NAME PATTERN ARGS...
  local name=$1 pattern=$2; shift 2
  "$isph" run "$@" --out "$work/out_$name" > "$work/$name.log" 2>&1
  local rc=$?
  if [ $rc -ne 2 ]; then echo "FAIL $name: exit code $rc, expected 2"; failures=$((failures+1)); fi
  if ! grep -q -- "$pattern" "$work/$name.log"; then echo "FAIL $name: message lacks '$pattern':"; cat "$work/$name.log"; failures=$((failures+1)); fi
  if [ -e "$work/out_$name" ]; then echo "FAIL $name: output directory written"; failures=$((failures+1)); fi
  [ $rc -eq 2 ] && echo "ok   $name: $(head -n1 "$work/$name.log")"
}
printf '[case\nkind = "dam_break"\n' > "$work/malformed.toml"
sed 's/^tank_height/tank_hieght/' "$base" > "$work/misspelt.toml"
sed 's/^dx = .*/dx = "fine"/' "$base" > "$work/wrongtype.toml"
expect malformed "malformed TOML" "$work/malformed.toml"
expect misspelt "geometry.tank_hieght" "$work/misspelt.toml"
expect wrong_type "resolution.dx: must be a number" "$work/wrongtype.toml"
expect negative_dx "resolution.dx: must be positive" "$base" --set resolution.dx=-0.004
expect zero_dx "resolution.dx: must be positive" "$base" --set resolution.dx=0
expect column_too_wide "does not fit the tank" "$base" --set geometry.column_width=0.8
expect column_too_high "does not fit the tank" "$base" --set geometry.column_height=0.5
expect too_many_particles "max_particles" "$base" --set resolution.dx=0.00002
expect unknown_set_key "unknown key" "$base" --set solver.sheme=cq
expect missing_file "cannot open" "$work/no_such_case.toml"
expect speed_floor_above_one "solver.shifting_speed_floor: must lie in \[0, 1\]" "$base" --set solver.shifting_speed_floor=2
expect wall_term_share_above_one "solver.wall_normal_velocity: must lie in \[0, 1\]" "$base" --set solver.wall_normal_velocity=2
expect contact_ramp_too_wide "solver.wall_contact_ramp: must lie in \[0, 2\]" "$base" --set solver.wall_contact_ramp=3
expect contact_distance_below_the_put_back "solver.wall_contact_distance: must lie in \[0.25, 1\]" "$base" --set solver.wall_contact_distance=0.2
expect zero_smagorinsky "fluid.smagorinsky: must lie in (0, 1\]" "$base" --set fluid.smagorinsky=0
expect pressure_stage_below_the_midpoint "solver.pressure_stage: must lie in \[0.5, 1\]" "$base" --set solver.pressure_stage=0.3
expect relaxation_time_and_alpha_both_set "give solver.alpha or solver.density_relaxation_time, not both" "$cases/sloshing_zhang_s32.toml" --set solver.alpha=0.1 --set solver.density_relaxation_time=0.02
expect negative_relaxation_time "solver.density_relaxation_time: must be positive, or 0" "$base" --set solver.density_relaxation_time=-1
expect negative_pressure_shifting "solver.shifting_pressure_coefficient: must not be negative" "$base" --set solver.shifting_pressure_coefficient=-1
expect jitter_too_large "resolution.jitter: must lie in \[0, 0.25\]" "$base" --set resolution.jitter=0.5
expect blend_band_too_wide "solver.surface_blend: must lie in \[0, 0.1\]" "$base" --set solver.surface_blend=0.2
expect negative_jitter_seed "resolution.jitter_seed: must not be negative" "$base" --set resolution.jitter_seed=-1
expect resume_without_checkpoint "holds no run to resume" "$base" --resume
expect negative_checkpoint_wall_interval "time.checkpoint_wall_interval: must not be negative" "$base" --set time.checkpoint_wall_interval=-1
expect both_checkpoint_intervals "applies only where time.checkpoint_interval is left out" "$base" --set time.checkpoint_interval=0.1 --set time.checkpoint_wall_interval=60
expect unknown_pressure_mode "unknown pressure mode 'magic'" "$base" --set solver.pressure=magic
expect unknown_dry_walls "solver.dry_walls: unknown value 'wet'" "$base" --set solver.dry_walls=wet
expect boolean_dry_walls "solver.dry_walls: must be a string" "$base" --set solver.dry_walls=true
expect unknown_surface_pressure "solver.surface_pressure: unknown value 'half'" "$base" --set solver.surface_pressure=half
expect gnn_without_model "needs a model file" "$base" --set solver.pressure=hybrid
expect missing_model "$work/no_such_model.h5: no such file" "$base" --set solver.pressure=gnn --set solver.model="$work/no_such_model.h5"
expect negative_gnn_start "solver.gnn_start: must not be negative" "$base" --set solver.pressure=gnn --set solver.model=m.h5 --set solver.gnn_start=-1
expect truncated_without_iterations "needs solver.correction_iterations (0 reuses" "$base" --set solver.pressure=ppe_truncated
expect negative_correction "solver.correction_iterations: must not be negative" "$base" --set solver.pressure=ppe_truncated --set solver.correction_iterations=-1
expect correction_with_ppe "applies to the gnn, hybrid and ppe_truncated modes" "$base" --set solver.correction_iterations=4
expect negative_sweeps "solver.relaxation_sweeps: must not be negative" "$base" --set solver.pressure=ppe_truncated --set solver.correction_iterations=0 --set solver.relaxation_sweeps=-1
expect coarse_cell_too_small "solver.coarse_correction: must be 0 (none) or a cell size of at least 2" "$base" --set solver.pressure=ppe_truncated --set solver.correction_iterations=0 --set solver.coarse_correction=1
expect coarse_with_ppe "solver.coarse_correction.*applies to the gnn, hybrid and ppe_truncated modes" "$base" --set solver.coarse_correction=8
expect sweeps_with_ppe "solver.relaxation_sweeps.*applies to the gnn, hybrid and ppe_truncated modes" "$base" --set solver.relaxation_sweeps=2
expect unknown_gnn_precision "solver.gnn_precision: unknown precision 'fp16'" "$base" --set solver.pressure=gnn --set solver.model=m.h5 --set solver.gnn_precision=fp16
expect residuals_with_hybrid "solver.gnn_residuals: applies to pressure = \"gnn\"" "$base" --set solver.pressure=hybrid --set solver.model=m.h5 --set solver.gnn_residuals=true
slosh="$cases/sloshing_zhang_s32.toml"; wave="$cases/solitary_wave_zhang_s33.toml"; semi="$cases/dam_break_semicircle.toml"
expect zero_omega "motion.omega_ratio: must be positive" "$slosh" --set motion.omega_ratio=0
sed 's/^omega_ratio = .*/omega = -1.0/' "$slosh" > "$work/negative_omega.toml"
expect negative_omega "motion.omega: must be positive" "$work/negative_omega.toml"
expect both_omegas "not both" "$slosh" --set motion.omega=4.0
expect breaking_wave "breaks before it leaves the wavemaker" "$wave" --set wave.height=0.2
expect gauge_outside "outside the tank" "$slosh" --set time.end=1 --set resolution.dx=0.05 --set geometry.tank_length=0.4
expect obstacle_overlaps_column "overlaps the initial water column" "$semi" --set geometry.column_width=1.9
expect obstacle_outside "reaches outside the tank" "$semi" --set geometry.tank_length=2.1
expect key_of_other_kind "is not a key of a sloshing case" "$slosh" --set wave.height=0.1
expect slope_in_stroke "piston stroke" "$wave" --set geometry.slope_angle=10 --set geometry.slope_toe=0.1
if [ $failures -ne 0 ]; then echo "$failures failures"; exit 1; fi
echo "all bad inputs rejected with exit code 2"
