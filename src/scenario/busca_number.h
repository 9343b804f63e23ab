/* busca_number.h - the numbers a user types: on the command line, in a
 * scenario file's values and in its sweep axes.
 *
 * Accepted (spaces or tabs around the whole are ignored):
 *   a decimal as strtod reads it ("0.3", "-2", "1e-4", ".5"; no hex, no
 *     inf or nan),
 *   a power of ten "10^E" with E a decimal ("10^-1.6" = 0.0251188643150958),
 *   a fraction "A/B" of two such numbers ("1/3", "1/10^2"; B not 0).
 * The value must be finite. "10^-1.6" is pow(10, -1.6) (glibc's pow is
 * correctly rounded), "1/3" is 1.0 / 3.0, so the same text always gives the
 * same double. The C locale's '.' is the decimal point. */
#ifndef BUSCA_NUMBER_H
#define BUSCA_NUMBER_H

#ifdef __cplusplus
extern "C" {
#endif

/* Parses the whole of `text` as above: 1 and *out on success, 0 otherwise
 * (*out untouched). */
int busca_number_parse(const char *text, double *out);

/* Words for error messages: "a number (0.3, 1e-4, 10^-1.6 or 1/3)". */
#define BUSCA_NUMBER_FORMS "0.3, 1e-4, 10^-1.6 or 1/3"

#ifdef __cplusplus
}
#endif
#endif
