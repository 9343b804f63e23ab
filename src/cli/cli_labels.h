/* cli_labels.h - how busca's result columns read in a figure: the symbol
 * of a parameter in legends ("density_requested" -> "ρ", "bus_fraction" ->
 * "f_{B}"), an axis label for a column ("flow" -> "flow q (vehicles/cell/
 * step)") and a value as a reader expects it (alpha 0.01 -> "10^{−2}",
 * model "ca" -> "CA"). Text uses the figure markup of busca_plot.h. Unknown
 * columns read as themselves. */
#ifndef BUSCA_CLI_LABELS_H
#define BUSCA_CLI_LABELS_H

#include <stddef.h>

/* Legend symbol of a column: NULL for an unknown column, "" for a column
 * whose values speak for themselves (model, car_following, update). */
const char *cli_label_symbol(const char *column);

/* Axis label of a column; NULL for an unknown column. */
const char *cli_label_axis(const char *column);

/* The value of `column` as a legend shows it, into buf. */
void cli_label_value(const char *column, const char *value, char *buf, size_t size);

#endif
