# What the reference ref15 and the fast job fast15 share (sourced by both scripts).
# Their numerics: Wendland C2, shifting 2.0, walls Δx/4 below the line, no density filter.
NUMERICS=(--set 'numerics.kernel="wendland-c2"' --set numerics.shifting=2.0
          --set numerics.wall_offset=0.25 --set 'numerics.density_filter="none"')

# finished DIR: whether the run in DIR has completed (its summary.json says so)
finished() { grep -q '"status": "completed"' "$1/summary.json" 2>/dev/null; }
