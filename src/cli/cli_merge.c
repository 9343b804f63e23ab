/* cli_merge.c - `busca merge`: shard files of one sweep -> the sweep's CSV.
 *
 * Every shard file (cli_shard.h) is read whole and checked before anything
 * is written: the same header, the same N and total, each shard once, each
 * complete (the rows of its sequence, no more, the last one ended), rows in
 * the grid's order (point and trial of realisation r), and every row of a
 * point with the same identity columns (busca_resume_is_identity_column,
 * trial aside) in every shard, so shards of two scenarios (or of one
 * scenario edited between shards) never merge. The output goes through
 * busca_atomic: the same bytes as the unsharded `busca sweep`. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_atomic.h"
#include "busca_resume.h"
#include "cli.h"
#include "cli_shard.h"

static const char *const CMD = "merge";

static void usage(void) {
  printf(
      "usage: busca merge SHARD.csv... [-o FILE] [--quiet]\n"
      "\n"
      "Merges the shard files of one sweep, written by\n"
      "  busca sweep SCENARIO --shard I/N -o part-I.csv     (I = 0 .. N-1)\n"
      "into the CSV of the whole sweep: byte for byte what `busca sweep SCENARIO`\n"
      "writes without --shard. A shard file is the sweep's CSV for the\n"
      "realisations r = I, I+N, I+2N, ... with two more columns, `shard` (\"I/N\")\n"
      "and `realisations` (the grid's total), which the merge checks and drops.\n"
      "\n"
      "Refused, naming the file, before anything is written: a file that is not a\n"
      "shard file, shards of different scenarios (another header, or a point whose\n"
      "parameters differ between shards), different N or totals, a shard given\n"
      "twice, a shard missing, a shard with missing or extra rows (one still\n"
      "running or cut off: rerun it, it resumes).\n"
      "\n"
      "options:\n"
      "  -o, --output FILE  the merged CSV, written whole or not at all (default or\n"
      "                     -: stdout)\n"
      "  -q, --quiet        no summary on stderr\n"
      "  -h, --help         this text\n");
  cli_print_exit_status(stdout);
}

/* A field of a line: [start, start + len). */
typedef struct span {
  size_t start, len;
} span;

typedef struct part {
  const char *path;
  char *data;
  size_t size;
  size_t header_len;  /* the sweep's header, without CLI_SHARD_COLUMNS */
  span *rows;         /* each row without its two shard fields */
  size_t n_rows;
  int64_t shard, shards, total; /* shards 0: no rows, unknown */
} part;

/* Splits line [s, s + len) into fields at commas outside quotes; returns
 * the count (at most max stored). */
static size_t split(const char *s, size_t len, span *out, size_t max) {
  size_t n = 0, start = 0;
  int quoted = 0;
  for (size_t k = 0; k <= len; k++) {
    if (k < len && s[k] == '"') quoted = !quoted;
    if (k == len || (!quoted && s[k] == ',')) {
      if (n < max) out[n] = (span){start, k - start};
      n++;
      start = k + 1;
    }
  }
  return n;
}

static int read_file(part *p) {
  FILE *fp = fopen(p->path, "rb");
  if (!fp) {
    cli_error(CMD, "cannot read '%s': %s", p->path, strerror(errno));
    return 0;
  }
  size_t cap = 1 << 16, n = 0;
  char *buf = malloc(cap);
  for (;;) {
    if (!buf) break;
    if (n + 1 >= cap) {
      char *b = realloc(buf, cap * 2);
      if (!b) {
        free(buf);
        buf = NULL;
        break;
      }
      buf = b;
      cap *= 2;
    }
    size_t got = fread(buf + n, 1, cap - n - 1, fp);
    n += got;
    if (got == 0) break;
  }
  int err = ferror(fp) ? errno : 0;
  fclose(fp);
  if (!buf) {
    cli_error(CMD, "cannot read '%s': out of memory", p->path);
    return 0;
  }
  if (err) {
    cli_error(CMD, "cannot read '%s': %s", p->path, strerror(err));
    free(buf);
    return 0;
  }
  buf[n] = 0;
  p->data = buf;
  p->size = n;
  return 1;
}

/* Reads and checks one shard file on its own. */
static int load_part(part *p) {
  if (!read_file(p)) return 0;
  const char *d = p->data;
  const char *nl = memchr(d, '\n', p->size);
  size_t suffix = strlen(CLI_SHARD_COLUMNS);
  if (!nl) {
    cli_error(CMD, "%s: %s", p->path, p->size ? "no complete header line" : "empty file");
    return 0;
  }
  size_t hl = (size_t)(nl - d);
  if (hl < suffix || memcmp(d + hl - suffix, CLI_SHARD_COLUMNS, suffix)) {
    cli_error(CMD,
              "%s: not a shard file (its header does not end in shard,realisations: "
              "write shards with busca sweep SCENARIO --shard I/N)",
              p->path);
    return 0;
  }
  p->header_len = hl - suffix;
  size_t cap = 0;
  size_t pos = hl + 1;
  int line = 1;
  while (pos < p->size) {
    line++;
    const char *s = d + pos;
    const char *e = memchr(s, '\n', p->size - pos);
    if (!e) {
      cli_error(CMD, "%s:%d: cut-off last line (the shard did not finish: rerun it, it resumes)",
                p->path, line);
      return 0;
    }
    size_t len = (size_t)(e - s);
    /* the two shard fields: after the last two commas */
    const char *c2 = NULL, *c1 = NULL;
    for (const char *q = e; q > s; q--)
      if (q[-1] == ',') {
        if (!c2) c2 = q - 1;
        else {
          c1 = q - 1;
          break;
        }
      }
    char shard_text[64], total_text[32];
    int64_t i = 0, n = 0, total = -1;
    int ok = c1 && c2 && (size_t)(c2 - c1 - 1) < sizeof shard_text &&
             (size_t)(e - c2 - 1) < sizeof total_text;
    if (ok) {
      memcpy(shard_text, c1 + 1, (size_t)(c2 - c1 - 1));
      shard_text[c2 - c1 - 1] = 0;
      memcpy(total_text, c2 + 1, (size_t)(e - c2 - 1));
      total_text[e - c2 - 1] = 0;
      char *end;
      errno = 0;
      long long t = strtoll(total_text, &end, 10);
      ok = cli_shard_parse(shard_text, &i, &n) && !errno && end != total_text && !*end &&
           t >= 0;
      total = t;
    }
    if (!ok) {
      cli_error(CMD, "%s:%d: bad shard,realisations fields (expected I/N and a count)",
                p->path, line);
      return 0;
    }
    if (p->n_rows == 0) {
      p->shard = i;
      p->shards = n;
      p->total = total;
    } else if (i != p->shard || n != p->shards || total != p->total) {
      cli_error(CMD, "%s:%d: shard %s of %s realisations, earlier rows say %lld/%lld of %lld",
                p->path, line, shard_text, total_text, (long long)p->shard,
                (long long)p->shards, (long long)p->total);
      return 0;
    }
    if (p->n_rows == cap) {
      cap = cap ? 2 * cap : 256;
      span *r = realloc(p->rows, cap * sizeof *r);
      if (!r) {
        cli_error(CMD, "%s: out of memory", p->path);
        return 0;
      }
      p->rows = r;
    }
    p->rows[p->n_rows++] = (span){pos, (size_t)(c1 - s)};
    (void)len;
    pos = (size_t)(e - d) + 1;
  }
  return 1;
}

static int64_t sequence_length(int64_t total, int64_t shard, int64_t shards) {
  return shard >= total ? 0 : (total - shard + shards - 1) / shards;
}

/* Parses a whole non-negative decimal field; -1 if it is not one. */
static int64_t int_field(const char *s, size_t len) {
  if (len == 0 || len > 18) return -1;
  int64_t v = 0;
  for (size_t k = 0; k < len; k++) {
    if (s[k] < '0' || s[k] > '9') return -1;
    v = v * 10 + (s[k] - '0');
  }
  return v;
}

typedef struct merge {
  part *parts;
  size_t n_parts;
  part **by_shard; /* shard I -> its file */
  int64_t shards, total;
  size_t columns;
  span *names;
  size_t point_col, trial_col;
  unsigned char *identity;
} merge;

/* Checks the files against each other; 1 when they merge. */
static int check_set(merge *m) {
  part *ref = NULL;
  for (size_t k = 0; k < m->n_parts; k++) {
    part *p = &m->parts[k];
    if (!ref) ref = p;
    if (p->header_len != ref->header_len ||
        memcmp(p->data, ref->data, p->header_len)) {
      cli_error(CMD, "%s: its header differs from %s's (shards of different scenarios or busca "
                "versions)", p->path, ref->path);
      return 0;
    }
  }
  /* N and the total from the files with rows */
  const part *with_rows = NULL;
  for (size_t k = 0; k < m->n_parts; k++) {
    part *p = &m->parts[k];
    if (!p->n_rows) continue;
    if (!with_rows) {
      with_rows = p;
      m->shards = p->shards;
      m->total = p->total;
    } else if (p->shards != m->shards) {
      cli_error(CMD, "%s: shard %lld/%lld, but %s is one of %lld shards (mixed N)", p->path,
                (long long)p->shard, (long long)p->shards, with_rows->path,
                (long long)m->shards);
      return 0;
    } else if (p->total != m->total) {
      cli_error(CMD, "%s: a sweep of %lld realisations, %s one of %lld (different scenarios)",
                p->path, (long long)p->total, with_rows->path, (long long)m->total);
      return 0;
    }
  }
  if (!with_rows) {
    cli_error(CMD, "%s: no rows in any shard file (cannot tell the shards apart)",
              m->parts[0].path);
    return 0;
  }
  m->by_shard = calloc((size_t)m->shards, sizeof *m->by_shard);
  if (!m->by_shard) {
    cli_error(CMD, "out of memory");
    return 0;
  }
  for (size_t k = 0; k < m->n_parts; k++) {
    part *p = &m->parts[k];
    if (!p->n_rows) continue; /* an empty shard (more shards than realisations) */
    if (m->by_shard[p->shard]) {
      cli_error(CMD, "%s: shard %lld/%lld again (also %s)", p->path, (long long)p->shard,
                (long long)p->shards, m->by_shard[p->shard]->path);
      return 0;
    }
    m->by_shard[p->shard] = p;
    int64_t want = sequence_length(m->total, p->shard, m->shards);
    if ((int64_t)p->n_rows != want) {
      cli_error(CMD, "%s: shard %lld/%lld has %zu rows, but %lld of the %lld realisations are "
                "its%s",
                p->path, (long long)p->shard, (long long)m->shards, p->n_rows, (long long)want,
                (long long)m->total,
                (int64_t)p->n_rows < want ? " (incomplete: rerun it, it resumes)" : "");
      return 0;
    }
  }
  for (int64_t s = 0; s < m->shards; s++) {
    if (!m->by_shard[s] && sequence_length(m->total, s, m->shards) > 0) {
      cli_error(CMD, "shard %lld/%lld is missing (%lld of its realisations); its file was not "
                "given", (long long)s, (long long)m->shards,
                (long long)sequence_length(m->total, s, m->shards));
      return 0;
    }
  }
  return 1;
}

/* Row r: its part and span. */
static const span *row_of(const merge *m, int64_t r, const part **p) {
  *p = m->by_shard[r % m->shards];
  return &(*p)->rows[r / m->shards];
}

/* Checks point, trial and the identity columns row by row, in order. */
static int check_rows(merge *m) {
  const part *h = &m->parts[0];
  size_t cols = split(h->data, h->header_len, NULL, 0);
  m->names = calloc(cols, sizeof *m->names);
  m->identity = calloc(cols, 1);
  span *f = calloc(cols, sizeof *f), *g = calloc(cols, sizeof *g);
  int ok = m->names && m->identity && f && g;
  if (!ok) cli_error(CMD, "out of memory");
  m->columns = cols;
  m->point_col = m->trial_col = (size_t)-1;
  if (ok) {
    split(h->data, h->header_len, m->names, cols);
    for (size_t c = 0; c < cols; c++) {
      char name[128];
      size_t len = m->names[c].len < sizeof name - 1 ? m->names[c].len : sizeof name - 1;
      memcpy(name, h->data + m->names[c].start, len);
      name[len] = 0;
      if (!strcmp(name, "point")) m->point_col = c;
      else if (!strcmp(name, "trial")) m->trial_col = c;
      else m->identity[c] = (unsigned char)busca_resume_is_identity_column(name);
    }
    if (m->point_col == (size_t)-1 || m->trial_col == (size_t)-1) {
      cli_error(CMD, "%s: no point and trial columns (not a busca sweep table)", h->path);
      ok = 0;
    }
  }
  /* trials per point: one more than the largest trial */
  int64_t trials = 0;
  for (int64_t r = 0; ok && r < m->total; r++) {
    const part *p;
    const span *s = row_of(m, r, &p);
    if (split(p->data + s->start, s->len, f, cols) != cols) {
      cli_error(CMD, "%s: row of realisation %lld has another number of fields than the header",
                p->path, (long long)r);
      ok = 0;
      break;
    }
    int64_t t = int_field(p->data + s->start + f[m->trial_col].start, f[m->trial_col].len);
    if (t < 0) {
      cli_error(CMD, "%s: bad trial in the row of realisation %lld", p->path, (long long)r);
      ok = 0;
    } else if (t + 1 > trials) {
      trials = t + 1;
    }
  }
  if (ok && (trials == 0 || m->total % trials)) {
    cli_error(CMD, "%s: trials 0..%lld do not divide %lld realisations", h->path,
              (long long)trials - 1, (long long)m->total);
    ok = 0;
  }
  const part *first_p = NULL;
  const span *first_s = NULL;
  for (int64_t r = 0; ok && r < m->total; r++) {
    const part *p;
    const span *s = row_of(m, r, &p);
    const char *row = p->data + s->start;
    split(row, s->len, f, cols);
    int64_t point = int_field(row + f[m->point_col].start, f[m->point_col].len);
    int64_t trial = int_field(row + f[m->trial_col].start, f[m->trial_col].len);
    if (point != r / trials || trial != r % trials) {
      cli_error(CMD,
                "%s: realisation %lld is point %lld trial %lld, expected point %lld trial %lld "
                "(shards of different scenarios)",
                p->path, (long long)r, (long long)point, (long long)trial,
                (long long)(r / trials), (long long)(r % trials));
      ok = 0;
      break;
    }
    if (trial == 0) {
      first_p = p;
      first_s = s;
      continue;
    }
    const char *frow = first_p->data + first_s->start;
    split(frow, first_s->len, g, cols);
    for (size_t c = 0; c < cols; c++) {
      if (!m->identity[c]) continue;
      if (f[c].len != g[c].len || memcmp(row + f[c].start, frow + g[c].start, f[c].len)) {
        cli_error(CMD,
                  "%s: point %lld has %.*s = '%.*s', but %.*s in %s (shards of different "
                  "scenarios)",
                  p->path, (long long)point, (int)m->names[c].len, h->data + m->names[c].start,
                  (int)f[c].len, row + f[c].start, (int)g[c].len, frow + g[c].start,
                  first_p->path);
        ok = 0;
        break;
      }
    }
  }
  free(f);
  free(g);
  return ok;
}

static int write_merged(const merge *m, const char *out) {
  busca_diag d;
  busca_diag_clear(&d);
  busca_atomic *a = busca_atomic_open(out ? out : "-", &d);
  if (!a) {
    cli_error(CMD, "%s", d.message);
    return 0;
  }
  FILE *fp = busca_atomic_file(a);
  const part *h = &m->parts[0];
  fwrite(h->data, 1, h->header_len, fp);
  fputc('\n', fp);
  for (int64_t r = 0; r < m->total; r++) {
    const part *p;
    const span *s = row_of(m, r, &p);
    fwrite(p->data + s->start, 1, s->len, fp);
    fputc('\n', fp);
  }
  if (busca_atomic_commit(a, &d) != BUSCA_OK) {
    cli_error(CMD, "%s", d.message);
    return 0;
  }
  return 1;
}

int cli_merge_main(int argc, char **argv) {
  const char *out = NULL;
  int quiet = 0, only_positional = 0;
  merge m;
  memset(&m, 0, sizeof m);
  m.parts = calloc((size_t)(argc > 1 ? argc : 1), sizeof *m.parts);
  if (!m.parts) {
    cli_error(CMD, "out of memory");
    return 1;
  }
  int rc = 2;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    int bad = 0;
    const char *v;
    if (only_positional || a[0] != '-' || !a[1]) {
      m.parts[m.n_parts++].path = a;
    } else if (!strcmp(a, "--")) {
      only_positional = 1;
    } else if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
      usage();
      free(m.parts);
      return fflush(stdout) == 0 ? 0 : 1;
    } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
      quiet = 1;
    } else if ((v = cli_option(CMD, argc, argv, &i, "--output", &bad)) ||
               (!bad && (v = cli_option(CMD, argc, argv, &i, "-o", &bad)))) {
      out = strcmp(v, "-") ? v : NULL;
    } else {
      if (!bad) cli_unknown_option(CMD, a);
      goto done;
    }
  }
  if (m.n_parts == 0) {
    cli_error(CMD, "no shard files given (see busca merge --help)");
    goto done;
  }
  rc = 1;
  if (out) {
    busca_diag d;
    busca_diag_clear(&d);
    if (busca_atomic_check(out, &d) != BUSCA_OK) {
      cli_error(CMD, "%s", d.message);
      goto done;
    }
  }
  for (size_t k = 0; k < m.n_parts; k++)
    if (!load_part(&m.parts[k])) goto done;
  if (!check_set(&m) || !check_rows(&m) || !write_merged(&m, out)) goto done;
  if (!quiet)
    cli_error(CMD, "%lld realisation%s from %lld shard%s%s%s", (long long)m.total,
              m.total == 1 ? "" : "s", (long long)m.shards, m.shards == 1 ? "" : "s", out ? " written to " : "", out ? out : "");
  rc = 0;
done:
  for (size_t k = 0; k < m.n_parts; k++) {
    free(m.parts[k].data);
    free(m.parts[k].rows);
  }
  free(m.parts);
  free(m.by_shard);
  free(m.names);
  free(m.identity);
  return rc;
}
