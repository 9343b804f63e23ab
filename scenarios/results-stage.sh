# Sourced by claims.sh, figures.sh and sumo-figures.sh (not run on its own).
# stage_results SRC DST: makes DST a flat directory of result CSVs, the layout the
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

# fine_merge D M OUT: alpha*(rho) rows of SUMO model M for CLAIMS.md rows 6-9 and
# sumo-figures.sh, from the fine pass D/sumo/sumo-alpha-star-fine-M.csv and the reruns with
# more trials D/sumo/sumo-alpha-star-fineN-M-R.csv (busca sweep
# scenarios/sumo-alpha-star-fine-M-R.xml --trials N; N = 40 or 24, one density R each): for
# each density, the rows of the file that has the most rows there (the most trials: the
# alpha points are the same). Columns by name, in the fine pass's order (without one, the
# first rerun's in name order); increasing density. Writes OUT (removes it when there is
# no file).
fine_merge() {
  _d=$1; _m=$2; _out=$3
  set --
  for _p in "$_d/sumo/sumo-alpha-star-fine-$_m.csv" "$_d/sumo/sumo-alpha-star-fine"[0-9]*"-$_m-"*.csv; do
    if [ -f "$_p" ]; then set -- "$@" "$_p"; fi
  done
  [ $# -gt 0 ] || { rm -f "$_out"; return 0; }
  awk -F, '
    FNR == 1 { nf++; for (i = 1; i <= NF; i++) h[nf, $i] = i
      if (nf == 1) { nh = NF; for (i = 1; i <= NF; i++) H[i] = $i; print }
      next }
    { r = $h[nf, "density_requested"] + 0
      line = ""; for (i = 1; i <= nh; i++) line = line (i > 1 ? "," : "") ((nf, H[i]) in h ? $h[nf, H[i]] : "")
      n++; L[n] = line; R[n] = r; F[n] = nf; c[nf, r]++
      if (c[nf, r] > best[r]) { best[r] = c[nf, r]; bf[r] = nf } }
    END { for (i = 1; i <= n; i++) if (!(R[i] in seen)) { seen[R[i]] = 1; U[++nu] = R[i] }
      for (i = 2; i <= nu; i++) for (j = i; j > 1 && U[j] < U[j - 1]; j--) { t = U[j]; U[j] = U[j - 1]; U[j - 1] = t }
      for (k = 1; k <= nu; k++) for (i = 1; i <= n; i++)
        if (R[i] == U[k] && F[i] == bf[R[i]]) print L[i] }' "$@" >"$_out"
}
