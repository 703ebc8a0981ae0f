/* daveml_internal.h - what the DAVE-ML translator's files share: the translator state and its helpers. */
#ifndef AEROLIN_GEN_FRONT_DAVEML_INTERNAL_H
#define AEROLIN_GEN_FRONT_DAVEML_INTERNAL_H

#include <stddef.h>
#include <libxml/tree.h>
#include "front/daveml.h"

/* daveml.c runs the translation: it collects the variables (tables and functions: daveml_tables.c),
 * writes the text (expressions: daveml_math.c) and reads the check cases; daveml_util.c holds the
 * helpers all of them use. */

/* A growing string, NUL-terminated once anything is in it (sb_*). */
typedef struct sbuf {
    char *s;
    size_t len, cap;
} sbuf;

/* The model language's tables have 1 to 5 dimensions (GX_TABLE_MAX_DIMS). */
#define AERO_DML_MAX_DIMS 5

/* ---- what the file defines ------------------------------------------------------------------------ */
typedef struct dml_bp {
    const char *id;      /* bpID ("" for the breakpoints of an independentVarPts) */
    const char *ident;
    xmlNode *node;
    int n;
    double *v;
} dml_bp;

typedef struct dml_variant {  /* one table statement: a table with its extrapolation and interpolation */
    char *modes;              /* per argument: 'c' clamp, 'l' linear */
    int cubic;
    const char *ident;
} dml_variant;

typedef struct dml_table {
    const char *id;           /* gtID, or NULL for a table without one */
    const char *ident_base;
    xmlNode *node;
    xmlNode *data_node;
    int nbp;
    int *bps;                 /* indices into bps */
    int nval;
    double *vals;
    int nvariant;
    dml_variant *variants;
} dml_table;

typedef struct dml_arg {
    int var;
    int has_min, has_max;
    double min, max;
    int extrap_lo, extrap_hi;
    int cubic;                /* interpolate="cubicSpline" */
    xmlNode *node;
} dml_arg;

typedef struct dml_fn {
    xmlNode *node;
    int dep;                  /* the variable it defines */
    int nargs;
    dml_arg *args;
    int table, variant;
} dml_fn;

typedef struct dml_varx {     /* per variable, besides what aero_daveml_var holds */
    xmlNode *node;
    xmlNode *math;            /* the expression inside calculation/math, or NULL */
    int fn;                   /* function defining it, or -1 */
    int has_min, has_max;
    double min, max;
    const char *binding;      /* model expression it is bound to, or NULL */
} dml_varx;

typedef struct translator {
    const char *path;
    const char *prefix;
    aero_diag *d;
    int errors;

    int nvar;
    aero_daveml_var *vars;
    dml_varx *vx;
    int nbp, nbp_cap;
    dml_bp *bps;
    int ntable, ntable_cap;
    dml_table *tables;
    int nfn, nfn_cap;
    dml_fn *fns;

    /* every identifier the text defines, for collision checks */
    int nname, nname_cap;
    const char **names;
    int *name_lines;

    sbuf out;
    int nlines, lines_cap;
    int *lines;

    const char *cur_ident;    /* the variable being written (names its helper definitions) */
    int cur_line;
    int naux;

    int npool, pool_cap;
    void **pool;
    int info_only;            /* read declarations and check cases only */
    int nungridded;
    xmlNode **ungridded;      /* the ungriddedTableDefs, refused, for better messages about references */
    /* libxml2's messages (daveml.c, xml_error) */
    char xml_held[512];       /* the first error inside an entity's text, said only if nothing else is */
    char xml_last[512];       /* the last error said, and its line: repeats are dropped */
    int xml_last_line;
    int xml_said;
    void *xml_ctxt;           /* the document's parser context while it is read */
} translator;

#define GROW(arr, n, cap)                                                   \
    do {                                                                    \
        if ((n) == (cap)) {                                                 \
            (cap) = (cap) ? 2 * (cap) : 8;                                  \
            (arr) = xgrow((arr), (size_t)(cap) * sizeof *(arr));            \
        }                                                                   \
    } while (0)

/* An expression's text and how tightly it binds, so operands are parenthesised only where needed. */
enum { P_ADD = 0, P_MUL = 1, P_NEG = 2, P_POW = 3, P_ATOM = 4 };
typedef struct ex {
    const char *s; /* NULL: failed (reported) */
    int prec;
} ex;

/* daveml_util.c: allocation (out of memory aborts), growing strings, the pool (keep: freed with the
 * translator), messages at an element, XML access, numbers, names, output lines. */
void *xalloc(size_t n);
void *xgrow(void *p, size_t n);
char *xstrdup(const char *s);
void sb_puts(sbuf *b, const char *s);
void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void *keep(translator *t, void *p);
char *kstrdup(translator *t, const char *s);
char *kprintf(translator *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
int node_line(const xmlNode *n);
void dml_err(translator *t, const xmlNode *n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
void dml_warn(translator *t, const xmlNode *n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
int is_el(const xmlNode *n, const char *name);
const char *el_name(const xmlNode *n);
xmlNode *first_el(xmlNode *n);
xmlNode *next_el(xmlNode *n);
int count_el(xmlNode *parent);
char *trim_inplace(char *s);
const char *attr(translator *t, xmlNode *n, const char *name);
char *text_of(translator *t, xmlNode *n);
int has_element_child(xmlNode *n);
int parse_number(const char *s, double *v);
int parse_list(translator *t, xmlNode *n, const char *what, double **out);
int valid_ident(const char *s);
const char *make_ident(translator *t, const char *id, const char *suffix);
int name_taken(translator *t, const char *ident);
void claim_name(translator *t, const char *ident, const char *what, xmlNode *n);
int find_var(translator *t, const char *varid);
int find_bp(translator *t, const char *id);
int find_table(translator *t, const char *id);
void emit_line(translator *t, int line, const char *text);
void emit_list(translator *t, int line, const char *head, const double *v, int n, int per_line);
const char *unit_text(translator *t, const char *units);
int is_documentation(xmlNode *c);
int attr_number(translator *t, xmlNode *n, const char *name, double *v);

/* daveml_math.c */
ex number_ex(translator *t, double v);
ex translate(translator *t, xmlNode *n);

/* daveml_tables.c */
void collect_breakpoints(translator *t, xmlNode *n);
int collect_table(translator *t, xmlNode *n, const char *id, const char *ident_base);
void reject_ungridded(translator *t, xmlNode *n);
void collect_function(translator *t, xmlNode *n);
void choose_variant(translator *t, dml_fn *f);
void emit_table(translator *t, dml_table *tb, dml_variant *v);
const char *lookup_arg(translator *t, const dml_arg *a, const dml_bp *bp, char mode);

#endif /* AEROLIN_GEN_FRONT_DAVEML_INTERNAL_H */
