/* daveml.h - DAVE-ML (AIAA S-119) import: translates a .dml file into aerolin model-language text. */
#ifndef AEROLIN_GEN_DAVEML_H
#define AEROLIN_GEN_DAVEML_H

#include "base/model.h"

/* What a DAVE-ML variableDef is, as far as a model that includes the file cares. */
typedef enum aero_daveml_role {
    AERO_DML_INPUT = 0,  /* no calculation and not a function output: bindable. It is an input when it
                          * has <isInput/>, or has no initialValue; one with an initialValue and no
                          * <isInput/> is a constant the including model may still override. */
    AERO_DML_COMPUTED    /* defined by a calculation or as the dependentVarRef of a function */
} aero_daveml_role;

typedef struct aero_daveml_var {
    char *varid;         /* as written in the file */
    char *ident;         /* the model-language name: PREFIX_varID (sanitised) */
    char *name;          /* the name attribute ("" if none): check cases refer to signals by it */
    char *units;         /* "" if none */
    aero_daveml_role role;
    int is_input;        /* <isInput/> given */
    int is_output;       /* <isOutput/> given */
    int has_initial;
    double initial;      /* initialValue, if has_initial */
    int line;            /* of the variableDef */
} aero_daveml_var;

typedef struct aero_daveml_signal {
    int var;             /* index in aero_daveml_info.vars */
    double value;
    int has_tol;
    double tol;          /* absolute tolerance (from <tol>, or the shot's default) */
    int line;            /* of the <signal> */
} aero_daveml_signal;

typedef struct aero_daveml_shot {
    char *name;
    int line;            /* of the <staticShot> */
    int nin, nout, ninternal;
    aero_daveml_signal *in;       /* checkInputs */
    aero_daveml_signal *out;      /* checkOutputs (with tolerances) */
    aero_daveml_signal *internal; /* internalValues (tolerance: has_tol 0, caller chooses) */
} aero_daveml_shot;

typedef struct aero_daveml_info {
    char *model_name;    /* fileHeader name attribute or the file's base name ("" if neither) */
    char *description;   /* the fileHeader description on one line (long ones cut), "" if none */
    int nvar;
    aero_daveml_var *vars;   /* in file order */
    int nshot;
    aero_daveml_shot *shots;
} aero_daveml_info;

/* Translates the DAVE-ML file at path into model-language text.
 *
 * Every name from the file becomes PREFIX_ID (characters other than letters, digits and '_' become
 * '_'; two IDs that end up the same are an error): variables PREFIX_varID (defined with `let`, after
 * the variables they use), breakpoint sets PREFIX_bpID, tables PREFIX_gtID (a table written inside a
 * function: PREFIX_varID_table, its independentVarPts breakpoints PREFIX_varID_bpK, where varID is the
 * function's dependent variable; a table used with another extrapolation pattern too: a second table
 * statement PREFIX_gtID_v2, ...). A piecewise condition that needs a long branch twice gets a helper
 * `let PREFIX_varID_partN`. prefix must be an identifier. The text contains only `let`, `breakpoints`
 * and `table` statements (no `output`s, no `inputs`): the including model decides what to export.
 *
 * Semantics: minValue/maxValue saturate (min(max(x, lo), hi)); an independentVarRef's min/max limit
 * the lookup argument; extrapolate="neither" clamps, "both" extrapolates linearly, "min"/"max" extrapolate
 * linearly on that side and hold the end breakpoint's value on the other; relations and logic used as
 * numbers are 1 or 0; <quotient/> is MathML's integer part of a/b; <log/> without <logbase> is base 10.
 * Refused with an error naming the element and its line: ungridded tables, interpolate other than
 * linear/cubicSpline (cubicSpline maps to the model's cubic tables, with a warning), piecewise without
 * otherwise, and any element aerolin does not know.
 *
 * bindings: bind_names[k] is the varID of a DAVE-ML variable without a calculation (role
 * AERO_DML_INPUT), bind_exprs[k] a model-language expression (text) it is set to; binding an unknown or
 * computed variable is an error. Unbound input variables keep their initialValue (an error if they
 * have none). bind_loc (may be NULL) is where the bindings were written, for those errors.
 *
 * On success returns 0 and sets *text (malloc'd, NUL-terminated, lines separated by '\n', the last one
 * terminated too), *nlines and *lines (malloc'd, for each output line the 1-based line in the .dml
 * file it came from; 0 for a line made from a binding). Errors name the .dml file and the line of the
 * offending element (libxml2 gives no columns); as many as can be found are reported to d, nothing is
 * returned and -1 is the result. info (may be NULL) receives what the file declares; free it with
 * aero_daveml_info_free (also after a failure: then it is zeroed). */
int aero_daveml_translate(const char *path, const char *prefix, int nbind,
                          const char *const *bind_names, const char *const *bind_exprs,
                          const aero_loc *bind_loc, aero_diag *d, char **text, int **lines,
                          int *nlines, aero_daveml_info *info);

/* As aero_daveml_translate (without info), on the file's bytes already read: data, len (path only
 * names the file in messages). The importer reads a file once, for its hash and its translation. */
int aero_daveml_translate_data(const char *path, const char *data, size_t len, const char *prefix,
                               int nbind, const char *const *bind_names,
                               const char *const *bind_exprs, const aero_loc *bind_loc,
                               aero_diag *d, char **text, int **lines, int *nlines);

/* Reads only what the file declares and its check cases (no text is made, so inputs need no
 * bindings, and expressions are not looked at). Returns 0, or reports errors to d and returns -1
 * (info is then zeroed); warnings are left to aero_daveml_translate. */
int aero_daveml_read_info(const char *path, aero_diag *d, aero_daveml_info *info);

void aero_daveml_info_free(aero_daveml_info *info); /* NULL-safe; frees the members, not info */

/* The shortest decimal text that reads back as exactly v (plain notation unless v is very large or
 * small), as the translated model text and the verification model write numbers. */
void aero_number_text(double v, char buf[40]);

#endif /* AEROLIN_GEN_DAVEML_H */
