# Sourced by claims.sh and figures.sh (not run on its own).
# stage_results SRC DST: makes DST a flat directory of result CSVs, the layout the two
# scripts read (DST/NAME.csv for the CA, DST/sumo/NAME.csv, DST/platoon/NAME.csv), from
# either a run directory of that layout (run-figures.sh's) or the repo's
# scenarios/results/ (ca/NAME.csv.gz, sumo/NAME.csv.gz, sumo/platoon/NAME.csv.gz).
# Plain CSVs are linked, .gz ones decompressed; the first of a name found wins
# (SRC/NAME before SRC/ca/NAME). Prints DST.
stage_results() {
  _src=$1; _dst=$2
  mkdir -p "$_dst/sumo" "$_dst/platoon"
  for _sub in "" ca/ sumo/ sumo/platoon/ platoon/; do
    case $_sub in "" | ca/) _to= ;; sumo/) _to=sumo/ ;; *) _to=platoon/ ;; esac
    for _p in "$_src/$_sub"*.csv "$_src/$_sub"*.csv.gz; do
      [ -f "$_p" ] || continue
      _n=$(basename "$_p" .gz)
      [ -e "$_dst/$_to$_n" ] && continue
      case $_p in
        *.gz) gzip -dc "$_p" >"$_dst/$_to$_n" ;;
        /*) ln -s "$_p" "$_dst/$_to$_n" ;;
        *) ln -s "$PWD/$_p" "$_dst/$_to$_n" ;;
      esac
    done
  done
  echo "$_dst"
}
