# Paired difference between two values of one column (A, then B) over the same
# trials: mean of (y_B - y_A) per group, with its 95 % interval (1.96 s.e. of the
# paired differences; busca's trial k of a point shares its random stream
# (seed, k) across the grid, so trial k of both variants starts alike).
# awk -F, -v by=alpha,density_requested,capacity -v col=full_bus -v a=ignore -v b=brake -v y=t_cap \
#     [-v where=transient=9000] -f paired-diff.awk FILE.csv
NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; nb = split(by, B, ","); if (where != "") { split(where, W, "=") }; next }
where != "" && $c[W[1]] != W[2] { next }
$c[y] == "" { next }
{ k = ""; for (j = 1; j <= nb; j++) k = k (j > 1 ? "," : "") $c[B[j]]
  t = k SUBSEP $c["trial"]
  if ($c[col] == a) va[t] = $c[y]; else if ($c[col] == b) vb[t] = $c[y]
  keys[k] = 1; tr[t] = k }
END { print by ",n," y "_" a "," y "_" b ",diff,diff_lo,diff_hi,rel_diff"
  for (t in tr) if ((t in va) && (t in vb)) { k = tr[t]; d = vb[t] - va[t]; n[k]++; s[k] += d; ss[k] += d * d; sa[k] += va[t]; sb[k] += vb[t] }
  for (k in n) { m = s[k] / n[k]; sd = n[k] > 1 ? sqrt((ss[k] - n[k] * m * m) / (n[k] - 1)) : 0; h = 1.96 * sd / sqrt(n[k])
    printf "%s,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.4g\n", k, n[k], sa[k] / n[k], sb[k] / n[k], m, m - h, m + h, m / (sa[k] / n[k]) | "sort" } }
