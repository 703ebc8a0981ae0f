/* driver.h - the generator library's entry points: the passes run in order, with the data they hand on. */
#ifndef AEROLIN_GEN_DRIVER_H
#define AEROLIN_GEN_DRIVER_H

#include <stddef.h>
#include "base/model.h"
#include "back/back.h"

/* The front half, for reports that need the derivatives but no C (explain, tests): parse ->
 * symbols -> differentiate. text NULL: read the file; else text[len] is the model and file the name
 * diagnostics give it. Returns 0 and hands back the model and its derivatives (the caller frees
 * both), or -1 after reporting the errors to d (then *m and *dv are NULL). */
int aero_derive(const char *file, const char *text, size_t len, aero_diag *d, aero_model **m,
                aero_derived **dv);

/* The whole pipeline from a file (parse, symbols, differentiate, emit). */
int aero_generate(const char *model_path, const aero_gen_options *opt,
                  aero_diag *d);
/* The same, handing the model back on success when model_out is not NULL
 * (caller frees with aero_model_free), e.g. to learn its name. */
int aero_generate_ex(const char *model_path, const aero_gen_options *opt,
                     aero_diag *d, aero_model **model_out);

/* The same from text in memory (file names it in diagnostics and the banner). */
int aero_generate_text(const char *file, const char *text, size_t len, const aero_gen_options *opt,
                       aero_diag *d, aero_model **model_out);

#endif /* AEROLIN_GEN_DRIVER_H */
