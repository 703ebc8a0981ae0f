/* verify.h - `aerolin verify FILE.dml`: runs a DAVE-ML file's check cases through the generated C. */
#ifndef AEROLIN_GEN_VERIFY_H
#define AEROLIN_GEN_VERIFY_H

#include <stdio.h>
#include "front/daveml.h"
#include "base/model.h"

/* The prefix of every name taken from the DAVE-ML file in the verification model, and of its inputs. */
#define AERO_VERIFY_PREFIX "dml"
#define AERO_VERIFY_INPUT_PREFIX "in"

/* Builds the verification model for a DAVE-ML file: `model NAME "..."`, the file's inputs as model
 * inputs in_VARID (every variable with <isInput/>, without an initialValue, or set by a check case),
 * no states (the file is a static function), the translated definitions (prefix dml_), every DAVE-ML output and every variable a check case looks at
 * as an `output`, and one `point shotN` per staticShot (inputs a shot does not set take their
 * initialValue, else 0). On success returns 0 and sets *text (malloc'd) and fills *info (free with
 * aero_daveml_info_free); on failure reports to d and returns -1. */
int aero_verify_model_text(const char *dml_path, aero_diag *d, char **text, aero_daveml_info *info);

typedef struct aero_verify_options {
    const char *template_dir; /* NULL: cli_template_dir() (cli/paths.h) */
    const char *cc;           /* NULL: $CC, else cc */
    const char *model_out;    /* if not NULL: also write the verification model to this file */
    FILE *out;                /* the report (NULL: stdout) */
    FILE *err;                /* diagnostics (NULL: stderr) */
} aero_verify_options;

/* Generates, compiles and loads the verification model, evaluates the outputs at every check case
 * and compares each expected output (at its <tol>) and each internal value (at the largest output
 * tolerance of the shot). Prints one line per shot (name, pass/fail, worst value and its error
 * against the tolerance) and "N passed, M failed". Returns 0 if every shot passes, 1 if one fails
 * or anything goes wrong. npass/nfail (may be NULL) receive the counts. */
int aero_verify_file(const char *dml_path, const aero_verify_options *opt, int *npass, int *nfail);

/* The `aerolin verify` command: argv holds the arguments after "verify"
 * (FILE.dml [--model-out FILE] [--templates DIR]). Returns the exit status (0 all shots pass, 1 a
 * shot fails or an error, 2 usage). */
int aero_verify_main(int argc, char **argv);

extern const char aero_verify_usage[];

#endif /* AEROLIN_GEN_VERIFY_H */
