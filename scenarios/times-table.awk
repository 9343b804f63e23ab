# times.tsv (scenarios/run-figures.sh) -> a markdown table of the runs
# awk -F'\t' -f scenarios/times-table.awk runs/times.tsv
BEGIN { print "| CSV | window | realisations | vehicle-updates | wall | CPU (user) | threads | CPU rate |"
        print "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |" }
NR > 1 { w = ($2 == "authors" ? "1000 + 3000" : "Table 1's"); if ($1 ~ /alpha-star-authors/) w = "1000 + 3000 (its own)"
  printf "| `%s` | %s | %d | %s | %.0f s | %.0f s | %s | %.0f M/s |\n", $1, w, $3, $4, $5, $6, $7, ($6 > 0 ? $4 / $6 / 1e6 : 0) }
