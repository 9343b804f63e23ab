# Where one curve joins a reference curve: y(x) of the rows with COL = B against
# the rows with COL = A (the reference), over the same trials, for x >= xmin.
#   x_equal   the first x where mean_B - mean_A changes sign (B reaches A),
#             interpolated linearly between the grid points;
#   x_within  the smallest grid x from which |mean_B / mean_A - 1| <= tol at
#             every larger x (tol default 0.01);
# each with a 95 % paired bootstrap interval: a replicate draws whole trials with
# replacement, the same draw for A and B at every x (busca's trial k shares its
# random stream (seed, k) across a sweep), and applies the rule again. The
# replicates use a Park-Miller generator seeded by `seed`, so the result does not
# depend on the awk. Empty fields: not found (in the data or in < 2.5 % of the
# replicates for an interval end).
# awk -F, -v x=density_requested -v y=speed_bus -v col=alpha -v a=0.01 -v b=0.1 \
#     [-v xmin=0.5] [-v tol=0.01] [-v where=bus_fraction=0.5] [-v boot=1000] [-v seed=1] \
#     -f joins.awk FILE.csv
NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i
  if (!(x in c) || !(y in c) || !(col in c) || !("trial" in c)) { print "joins.awk: a column is missing" > "/dev/stderr"; bad = 1; exit 1 }
  nw = 0; if (where != "") nw = split(where, W, "=")
  if (tol == "") tol = 0.01; if (boot == "") boot = 1000; if (seed == "") seed = 1; next }
nw && $c[W[1]] != W[2] { next }
$c[y] == "" || (xmin != "" && $c[x] + 0 < xmin + 0) { next }
$c[col] == a || $c[col] == b { s = ($c[col] == a) ? 0 : 1; t = $c["trial"]; xv = $c[x] + 0
  if (!(xv in isx)) { isx[xv] = 1; nx++; X[nx] = xv }
  if (!(t in ist)) { ist[t] = 1; nt++; Tr[nt] = t }
  v[s, xv, t] = $c[y]; has[s, xv, t] = 1 }
function rnd() { st = (st * 16807) % 2147483647; return st / 2147483647 }
# rule(w): the two x of the curves whose trial weights are w[1..nt]
function rule(w,   i, j, k, sa, sb, na, nb, d, pd, r) {
  re = ""; rw = ""
  for (i = 1; i <= nx; i++) { sa = sb = na = nb = 0
    for (k = 1; k <= nt; k++) if (w[k]) { t = Tr[k]
      if (has[0, X[i], t]) { sa += w[k] * v[0, X[i], t]; na += w[k] }
      if (has[1, X[i], t]) { sb += w[k] * v[1, X[i], t]; nb += w[k] } }
    ma[i] = na ? sa / na : ""; mb[i] = nb ? sb / nb : "" }
  for (i = 2; i <= nx && re == ""; i++) if (ma[i-1] != "" && mb[i-1] != "" && ma[i] != "" && mb[i] != "") {
    pd = mb[i-1] - ma[i-1]; d = mb[i] - ma[i]
    if (pd == 0) re = X[i-1]; else if ((pd < 0) != (d < 0) || d == 0) re = X[i-1] + (X[i] - X[i-1]) * pd / (pd - d) }
  for (i = nx; i >= 1; i--) { if (ma[i] == "" || mb[i] == "" || ma[i] == 0) break
    r = mb[i] / ma[i] - 1; if (r > tol + 0 || r < -tol) break; rw = X[i] } }
function q(arr, n, p,   h) { if (n < 1) return ""; h = int(p * (n - 1) + 0.5) + 1; return arr[h] }
function sortn(arr, n,   i, j, tmp) { for (i = 2; i <= n; i++) { tmp = arr[i]; for (j = i - 1; j >= 1 && arr[j] > tmp; j--) arr[j+1] = arr[j]; arr[j+1] = tmp } }
END { if (bad) exit 1
  # grid in ascending x
  for (i = 2; i <= nx; i++) { tmp = X[i]; for (j = i - 1; j >= 1 && X[j] > tmp; j--) X[j+1] = X[j]; X[j+1] = tmp }
  for (k = 1; k <= nt; k++) w[k] = 1
  rule(w); e0 = re; w0 = rw
  st = seed % 2147483647; if (st <= 0) st = 1
  ne = nw2 = 0
  for (r = 1; r <= boot; r++) { for (k = 1; k <= nt; k++) w[k] = 0
    for (k = 1; k <= nt; k++) { j = int(rnd() * nt) + 1; if (j > nt) j = nt; w[j]++ }
    rule(w); if (re != "") E[++ne] = re; if (rw != "") Wt[++nw2] = rw }
  sortn(E, ne); sortn(Wt, nw2)
  lo = ne >= 0.975 * boot ? q(E, ne, 0.025) : ""; hi = ne >= 0.975 * boot ? q(E, ne, 0.975) : ""
  wlo = nw2 >= 0.975 * boot ? q(Wt, nw2, 0.025) : ""; whi = nw2 >= 0.975 * boot ? q(Wt, nw2, 0.975) : ""
  print "y,a,b,tol,trials,points,x_equal,x_equal_lo,x_equal_hi,x_within,x_within_lo,x_within_hi"
  printf "%s,%s,%s,%s,%d,%d,%s,%s,%s,%s,%s,%s\n", y, a, b, tol, nt, nx,
    (e0 == "" ? "" : sprintf("%.4g", e0)), (lo == "" ? "" : sprintf("%.4g", lo)), (hi == "" ? "" : sprintf("%.4g", hi)),
    w0, wlo, whi }
